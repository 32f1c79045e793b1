//! Policy files: round trip, version, format and grid checks, atomic writes.

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use skfacl_facl::{
    Error, Facl, FaclParams, Learner, POLICY_FORMAT, POLICY_VERSION, PolicyFile, Transition,
};
use skfacl_fuzzy::{Partition, RuleGrid};

use crate::strategies::{assert_short_actor, bits};

/// A paper-grid learner with non-trivial consequents.
fn trained() -> Facl {
    let params = FaclParams::default()
        .with_critic_rate(0.2)
        .with_actor_rate(0.1)
        .with_sigma(0.3)
        .check()
        .unwrap();
    let mut facl = Facl::new(Facl::paper_grid(), params);
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    let mut s = [9.0, 0.7, -0.3];
    for t in 0..2_000 {
        let action = facl.act(&s, &mut rng).unwrap();
        let x = t as f64 * 0.013;
        let next = [10.0 * x.sin(), x.cos(), (3.0 * x).sin()];
        let reward = -(action.explored - 0.1 * next[1]).powi(2);
        facl.learn(&Transition::new(&s, action, reward, &next, false))
            .unwrap();
        s = next;
    }
    facl
}

/// A temporary folder holding [`trained`]'s policy file, and the file's path (the
/// folder lives as long as the guard).
fn saved_policy() -> (tempfile::TempDir, std::path::PathBuf) {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("p.json");
    trained().save(&path).unwrap();
    (dir, path)
}

fn edit(path: &std::path::Path, f: impl FnOnce(&mut serde_json::Value)) {
    let mut value: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
    f(&mut value);
    std::fs::write(path, serde_json::to_string(&value).unwrap()).unwrap();
}

#[test]
fn round_trip_is_bit_identical() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("policy.json");
    let mut facl = trained();
    facl.save(&path).unwrap();

    let mut loaded = Facl::load(&path, None).unwrap();
    assert_eq!(bits(loaded.actor()), bits(facl.actor()));
    assert_eq!(bits(loaded.critic()), bits(facl.critic()));
    assert_eq!(loaded.params(), facl.params());
    // The grid comes back whole, uniform fast path included.
    assert_eq!(loaded.fis(), &Facl::paper_grid());
    for i in 0..50 {
        let x = i as f64 * 0.31;
        let s = [12.0 * x.sin(), 1.1 * x.cos(), (2.0 * x).sin()];
        assert_eq!(
            loaded.greedy(&s).unwrap().to_bits(),
            facl.greedy(&s).unwrap().to_bits()
        );
        assert_eq!(
            loaded.value(&s).unwrap().to_bits(),
            facl.value(&s).unwrap().to_bits()
        );
    }

    let expecting = Facl::load_expecting(&path, &Facl::paper_grid(), None).unwrap();
    assert_eq!(bits(expecting.actor()), bits(facl.actor()));

    let text = std::fs::read_to_string(&path).unwrap();
    let json: serde_json::Value = serde_json::from_str(&text).unwrap();
    assert_eq!(json["format"], POLICY_FORMAT);
    assert_eq!(json["version"], POLICY_VERSION);
    assert_eq!(json["grid"]["inputs"][0]["labels"][0], "negative far");
    assert_eq!(json["actor"].as_array().unwrap().len(), 27);
    assert_eq!(json["params"]["critic_rate"], 0.2);
}

#[test]
fn params_can_be_overridden_on_load() {
    let (_dir, path) = saved_policy();
    let eval = FaclParams::default().with_sigma(0.0).check().unwrap();
    let loaded = Facl::load(&path, Some(eval)).unwrap();
    assert_eq!(loaded.params(), &eval);
}

#[test]
fn a_newer_version_is_refused_by_number() {
    let (_dir, path) = saved_policy();
    edit(&path, |v| {
        v["version"] = serde_json::json!(POLICY_VERSION + 1);
        // A future version may change the shape: the version error must win.
        v["actor"] = serde_json::json!({ "per_agent": [] });
    });
    match Facl::load(&path, None) {
        Err(Error::PolicyVersion {
            found, supported, ..
        }) => assert_eq!((found, supported), (POLICY_VERSION + 1, POLICY_VERSION)),
        other => panic!("{other:?}"),
    }
}

#[test]
fn a_foreign_format_tag_is_refused() {
    let (_dir, path) = saved_policy();
    edit(&path, |v| v["format"] = serde_json::json!("something-else"));
    match Facl::load(&path, None) {
        Err(Error::PolicyFormat { found, .. }) => assert_eq!(found, "something-else"),
        other => panic!("{other:?}"),
    }
}

#[test]
fn a_different_grid_is_refused_and_says_where() {
    let (_dir, path) = saved_policy();

    let five_sets = RuleGrid::uniform(&[(-10.0, 10.0), (-1.0, 1.0), (-1.0, 1.0)], 5).unwrap();
    match Facl::load_expecting(&path, &five_sets, None) {
        Err(Error::GridMismatch { field, .. }) => assert_eq!(field, "inputs[0].peaks"),
        other => panic!("{other:?}"),
    }
    let two_inputs = RuleGrid::uniform(&[(-10.0, 10.0), (-1.0, 1.0)], 3).unwrap();
    match Facl::load_expecting(&path, &two_inputs, None) {
        Err(Error::GridMismatch {
            field,
            expected,
            found,
            ..
        }) => assert_eq!(
            (field.as_str(), expected.as_str(), found.as_str()),
            ("inputs.len()", "2", "3")
        ),
        other => panic!("{other:?}"),
    }
    let mut inputs = Facl::paper_grid().inputs().to_vec();
    inputs[2] = Partition::uniform(-1.0, 1.0, 3)
        .unwrap()
        .with_labels(["left", "straight", "right"])
        .unwrap()
        .named("angle rate");
    let relabelled = RuleGrid::new(inputs).unwrap();
    let err = Facl::load_expecting(&path, &relabelled, None).unwrap_err();
    assert!(matches!(&err, Error::GridMismatch { field, .. } if field == "inputs[2].labels"));
    assert!(err.to_string().contains("straight"), "{err}");
}

#[test]
fn broken_files_give_typed_errors() {
    let dir = tempfile::tempdir().unwrap();
    let missing = dir.path().join("missing.json");
    assert!(matches!(Facl::load(&missing, None), Err(Error::Io { .. })));

    let path = dir.path().join("p.json");
    std::fs::write(&path, "{ not json").unwrap();
    assert!(matches!(Facl::load(&path, None), Err(Error::Json { .. })));

    trained().save(&path).unwrap();
    edit(&path, |v| {
        v["actor"].as_array_mut().unwrap().pop();
    });
    assert_short_actor(Facl::load(&path, None));

    trained().save(&path).unwrap();
    edit(&path, |v| v["params"]["gamma"] = serde_json::json!(1.5));
    let err = Facl::load(&path, None).unwrap_err();
    assert!(matches!(err, Error::Json { .. }));
    // The message names the file; its source, the field.
    let cause = std::error::Error::source(&err).map(ToString::to_string);
    assert!(cause.is_some_and(|c| c.contains("gamma")), "{err}");

    trained().save(&path).unwrap();
    edit(&path, |v| {
        v["grid"]["inputs"][1]["peaks"] = serde_json::json!([1.0, 0.0, -1.0])
    });
    assert!(matches!(Facl::load(&path, None), Err(Error::Json { .. })));
}

#[test]
fn writes_replace_the_file_and_leave_no_temporary_behind() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("policy.json");
    std::fs::write(&path, "old contents").unwrap();
    let facl = trained();
    facl.save(&path).unwrap();
    facl.save(&path).unwrap();
    let names: Vec<_> = std::fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(names, vec![std::ffi::OsString::from("policy.json")]);
    assert_eq!(PolicyFile::read(&path).unwrap(), PolicyFile::of(&facl));

    // A folder that does not exist is an I/O error, and nothing is created.
    let nowhere = dir.path().join("no/such/dir/policy.json");
    assert!(matches!(facl.save(&nowhere), Err(Error::Io { .. })));
}
