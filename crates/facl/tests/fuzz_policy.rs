//! Fuzzing FACL policy JSON: valid files (written by `Facl::save`) are mutated byte
//! by byte, line by line and value by value. `PolicyFile::read`, `Facl::load` and
//! `Facl::load_expecting` must give a typed error with a message, or a learner whose
//! actor and critic give finite outputs on finite states and that saves and reloads
//! bit for bit; never a panic. A failing save leaves nothing behind.

use std::path::Path;

use crate::json_edit::{Edit, REPLACEMENTS, apply_edit, edit};
use crate::strategies::consequent_bits;
use crate::text_mutation::{Mutation, apply, assert_failing_saves_leave_nothing, mutation};
use proptest::prelude::*;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use skfacl_facl::{
    Error, Facl, FaclParams, FuzzyInference, Learner, PolicyFile, RuleGrid, Transition,
};
use skfacl_fuzzy::Partition;

/// The valid files the mutations start from: a trained paper-grid learner, a fresh
/// one, and one on an irregular two-input grid.
fn seeds() -> Vec<String> {
    let params = FaclParams::default()
        .with_critic_rate(0.2)
        .with_actor_rate(0.1)
        .with_sigma(0.3)
        .check()
        .expect("valid params");
    let mut trained = Facl::new(Facl::paper_grid(), params);
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    let mut s = [9.0, 0.7, -0.3];
    for t in 0..200 {
        let action = trained.act(&s, &mut rng).expect("finite state");
        let x = f64::from(t) * 0.013;
        let next = [10.0 * x.sin(), x.cos(), (3.0 * x).sin()];
        let reward = -(action.explored - 0.1 * next[1]).powi(2);
        trained
            .learn(&Transition::new(&s, action, reward, &next, false))
            .expect("finite transition");
        s = next;
    }
    let irregular = RuleGrid::new(vec![
        Partition::from_peaks(vec![-2.0, 0.5, 3.0])
            .expect("increasing")
            .named("x"),
        Partition::uniform(0.0, 1.0, 2).expect("valid").named("y"),
    ])
    .expect("valid grid");
    let mut irregular = Facl::new(irregular, params);
    irregular
        .set_actor(&[0.1, -0.2, 0.3, -0.4, 0.5, -0.6])
        .expect("six rules");
    let dir = tempfile::tempdir().expect("temp dir");
    [trained, Facl::paper(), irregular]
        .iter()
        .map(|facl| {
            let path = dir.path().join("policy.json");
            facl.save(&path).expect("save");
            std::fs::read_to_string(&path).expect("read back")
        })
        .collect()
}

/// Lines inserted at a random place: unknown and duplicate fields, stray brackets.
const INSERTIONS: &[&str] = &[
    "\"extra\": 1,",
    "\"format\": \"skfacl-facl-policy\",",
    "\"version\": 2,",
    "\"actor\": [],",
    "\"sigma\": -1,",
    "{",
    "]",
    ",",
];

/// States to act on: every input at its first peak, its last peak, between them,
/// and far outside its universe.
fn states(grid: &RuleGrid) -> Vec<Vec<f64>> {
    let inputs = grid.inputs();
    let at =
        |f: &dyn Fn(&[f64]) -> f64| -> Vec<f64> { inputs.iter().map(|p| f(p.peaks())).collect() };
    vec![
        at(&|p| p[0]),
        at(&|p| p[p.len() - 1]),
        at(&|p| 0.5 * p[0] + 0.5 * p[p.len() - 1]),
        at(&|p| p[0] - 1e6),
        at(&|p| p[p.len() - 1] + 1e6),
    ]
}

/// A loaded learner is usable: finite greedy action and value on finite states, an
/// explored action or a typed error, a wrong-sized state refused, and a save and
/// reload that keeps every bit.
fn check_usable(mut facl: Facl, dir: &Path) -> Result<(), TestCaseError> {
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    for state in states(facl.fis()) {
        let greedy = facl.greedy(&state);
        prop_assert!(
            matches!(greedy, Ok(a) if a.is_finite()),
            "greedy({state:?}) = {greedy:?}"
        );
        let value = facl.value(&state);
        prop_assert!(
            matches!(value, Ok(v) if v.is_finite()),
            "value({state:?}) = {value:?}"
        );
        match facl.act(&state, &mut rng) {
            Ok(a) => prop_assert!(a.explored.is_finite() && a.greedy.is_finite(), "{a:?}"),
            Err(e) => prop_assert!(!e.to_string().is_empty()),
        }
    }
    let wrong = vec![0.0; facl.fis().num_inputs() + 1];
    prop_assert!(facl.greedy(&wrong).is_err());
    let again = dir.join("again.json");
    let saved = facl.save(&again);
    prop_assert!(saved.is_ok(), "{saved:?}");
    let back = Facl::load(&again, None);
    prop_assert!(back.is_ok(), "{back:?}");
    let back = back.map_err(|e| TestCaseError::fail(e.to_string()))?;
    prop_assert_eq!(consequent_bits(&back), consequent_bits(&facl));
    prop_assert_eq!(back.params(), facl.params());
    prop_assert_eq!(back.fis(), facl.fis());
    Ok(())
}

fn check_error(e: &Error) -> Result<(), TestCaseError> {
    let msg = e.to_string();
    prop_assert!(!msg.is_empty(), "empty message for {e:?}");
    Ok(())
}

/// The contract for one file, through every reader (in a fresh temporary folder).
fn check_file(bytes: &[u8]) -> Result<(), TestCaseError> {
    let temp = tempfile::tempdir().expect("temp dir");
    let dir = temp.path();
    let path = dir.join("fuzzed.json");
    std::fs::write(&path, bytes).expect("temp file");
    match PolicyFile::read(&path) {
        Err(e) => {
            check_error(&e)?;
            // Every reader refuses what the file reader refuses.
            prop_assert!(Facl::load(&path, None).is_err());
        }
        Ok(file) => {
            let direct = file.clone().into_facl(None);
            let loaded = Facl::load(&path, None);
            prop_assert_eq!(direct.is_ok(), loaded.is_ok());
            match loaded {
                Err(e) => check_error(&e)?,
                Ok(facl) => check_usable(facl, dir)?,
            }
        }
    }
    match Facl::load_expecting(&path, &Facl::paper_grid(), None) {
        Err(e) => check_error(&e)?,
        Ok(facl) => {
            prop_assert_eq!(facl.fis(), &Facl::paper_grid());
            check_usable(facl, dir)?;
        }
    }
    Ok(())
}

/// One to three text mutations of a policy file.
fn text_mutations() -> impl Strategy<Value = Vec<Mutation>> {
    prop::collection::vec(mutation(REPLACEMENTS, INSERTIONS), 1..=3)
}

/// One or two structural edits of a policy file.
fn json_edits() -> impl Strategy<Value = Vec<Edit>> {
    prop::collection::vec(edit(), 1..=2)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(1024))]

    #[test]
    fn mutated_policy_text_never_panics(seed in 0usize..3, mutations in text_mutations()) {
        let seed = SEEDS.with(|s| s[seed].clone()).into_bytes();
        check_file(&mutations.iter().fold(seed, |bytes, m| apply(&bytes, m)))?;
    }

    #[test]
    fn edited_policy_values_never_panic(seed in 0usize..3, edits in json_edits()) {
        let seed = SEEDS.with(|s| s[seed].clone());
        check_file(edits.iter().fold(seed, |text, e| apply_edit(&text, e)).as_bytes())?;
    }
}

thread_local! {
    /// The seed files, built once per test thread (training takes a moment).
    static SEEDS: Vec<String> = seeds();
}

#[test]
fn failing_saves_leave_no_file_behind() {
    let dir = tempfile::tempdir().expect("temp dir");
    let facl = Facl::paper();
    // Both writers try every target; each must fail and leave nothing behind.
    assert_failing_saves_leave_nothing(
        dir.path(),
        "p.json",
        |path| {
            let written = PolicyFile::of(&facl).write(path);
            facl.save(path).and(written)
        },
        |e| matches!(e, Error::Io { .. }),
    );
}
