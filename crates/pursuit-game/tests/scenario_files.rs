//! Scenario TOML: round trips, templates, atomic writes and bad input.

use skfacl_pursuit_game::{
    BehaviourSpec, CaptureCheck, DvReading, Error, HeadingChange, ModelError, Scenario,
    SpeedDistortion, StartNoise,
};

fn rich() -> Scenario {
    let mut s = Scenario::case3()
        .with_capture_distance(Some(12.5))
        .with_start_noise(Some(StartNoise {
            position: 30.0,
            heading: 0.05,
        }))
        .with_speed_error(DvReading::EstimateEvader, 0.2)
        .with_dt(0.5)
        .with_horizon(150.0);
    s.capture_check = CaptureCheck::Continuous;
    s.pursuers[1].model_error = Some(ModelError {
        actuation: SpeedDistortion {
            factor: 0.8,
            offset: -1.0,
        },
        own_estimate: SpeedDistortion::IDENTITY,
        evader_estimate: SpeedDistortion {
            factor: 1.0,
            offset: 3.0,
        },
    });
    s
}

#[test]
fn toml_round_trips() {
    let scripted = Scenario::case1().with_evader_behaviour(BehaviourSpec::Scripted {
        changes: vec![HeadingChange {
            time: 5.0,
            heading: 0.5,
        }],
    });
    for s in [
        Scenario::case1(),
        Scenario::case2(),
        Scenario::case3(),
        rich(),
        scripted,
    ] {
        let text = s.to_toml().unwrap();
        assert_eq!(Scenario::from_toml_str(&text).unwrap(), s, "{text}");
    }
}

#[test]
fn save_and_load_atomically() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("case.toml");
    rich().save(&path).unwrap();
    assert_eq!(Scenario::load(&path).unwrap(), rich());
    // Overwrite in place; no temporary file is left behind.
    Scenario::case1().save(&path).unwrap();
    assert_eq!(Scenario::load(&path).unwrap(), Scenario::case1());
    let names: Vec<_> = std::fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(names, vec![std::ffi::OsString::from("case.toml")]);
    // An invalid scenario is not written, and the old file survives.
    let mut bad = Scenario::case1();
    bad.dt = -1.0;
    assert!(matches!(bad.save(&path), Err(Error::NotPositive { .. })));
    assert_eq!(Scenario::load(&path).unwrap(), Scenario::case1());
    // Writing into a missing directory fails with the path named.
    let missing = dir.path().join("nope").join("x.toml");
    let e = Scenario::case1().save(&missing).unwrap_err();
    assert!(matches!(e, Error::Io { .. }), "{e}");
    let e = Scenario::load(&missing).unwrap_err();
    assert!(e.to_string().contains("x.toml"), "{e}");
}

#[test]
fn template_documents_and_minimal_file_uses_defaults() {
    let text = Scenario::case2().to_toml().unwrap();
    for key in [
        "dt = 1.0",
        "horizon = 200.0",
        "reading = \"actuation\"",
        "fraction = 0.3",
        "[[pursuers]]",
        "# capture_distance",
    ] {
        assert!(text.contains(key), "missing {key} in\n{text}");
    }
    let minimal = r#"
        [evader]
        position = [-500.0, -500.0]
        heading = 0.25
        speed = 50.0

        [[pursuers]]
        position = [2500.0, -1500.0]
        heading = 0.0
        speed = 45.0

        [[pursuers]]
        position = [3200.0, 2500.0]
        heading = 3.0
        speed = 45.0
    "#;
    assert_eq!(Scenario::from_toml_str(minimal).unwrap(), Scenario::case1());
}

fn case1_with(extra_top: &str, evader_extra: &str, p1_speed: &str) -> String {
    format!(
        r#"{extra_top}
        [evader]
        position = [-500.0, -500.0]
        heading = 0.25
        speed = 50.0
        {evader_extra}

        [[pursuers]]
        position = [2500.0, -1500.0]
        heading = 0.0
        speed = 45.0

        [[pursuers]]
        position = [3200.0, 2500.0]
        heading = 3.0
        speed = {p1_speed}
        "#
    )
}

#[test]
fn unknown_keys_are_rejected() {
    for text in [
        case1_with("colour = \"red\"", "", "45.0"),
        case1_with("", "wings = 2", "45.0"),
        case1_with("[delta_v]\nfraction = 0.3\nsign = 1", "", "45.0"),
        case1_with(
            "",
            "behaviour = { kind = \"straight\", wobble = 1.0 }",
            "45.0",
        ),
        case1_with("", "behaviour = { kind = \"teleport\" }", "45.0"),
        case1_with(
            "",
            "behaviour = { kind = \"smart\", trigger_distance = 1.0, max_turns = 2, cooldown = 1.0, turn = { kind = \"flee\" }, extra = 1 }",
            "45.0",
        ),
        case1_with(
            "",
            "behaviour = { kind = \"smart\", trigger_distance = 1.0, max_turns = 2, cooldown = 1.0, turn = { kind = \"flee\", angle = 1.0 } }",
            "45.0",
        ),
        case1_with(
            "[start_noise]\nposition = 1.0\nheading = 0.0\nseed = 3",
            "",
            "45.0",
        ),
    ] {
        let e = Scenario::from_toml_str(&text).unwrap_err();
        assert!(matches!(e, Error::TomlParse(_)), "{e}");
        let msg = e.to_string();
        assert!(
            [
                "colour", "wings", "sign", "wobble", "teleport", "extra", "angle", "seed"
            ]
            .iter()
            .any(|k| msg.contains(k)),
            "the message should name the key: {msg}"
        );
    }
}

#[test]
fn invalid_values_name_the_field() {
    let e = Scenario::from_toml_str(&case1_with("", "", "-3.0")).unwrap_err();
    assert_eq!(e.to_string(), "pursuers[1].speed = -3: must be positive");
    let e = Scenario::from_toml_str(&case1_with("dt = 0.0", "", "45.0")).unwrap_err();
    assert!(
        matches!(e, Error::NotPositive { ref field, .. } if field == "dt"),
        "{e}"
    );
    let e = Scenario::from_toml_str(&case1_with("horizon = 0.5", "", "45.0")).unwrap_err();
    assert!(matches!(e, Error::HorizonShorterThanStep { .. }), "{e}");
    let e = Scenario::from_toml_str(&case1_with("dt = nan", "", "45.0")).unwrap_err();
    assert!(
        matches!(e, Error::NotFinite { ref field, .. } if field == "dt"),
        "{e}"
    );
    let e =
        Scenario::from_toml_str(&case1_with("[delta_v]\nfraction = 1.5", "", "45.0")).unwrap_err();
    assert_eq!(e.to_string(), "delta_v.fraction = 1.5: must lie in [0, 1)");
    let e = Scenario::from_toml_str(&case1_with(
        "",
        "behaviour = { kind = \"scripted\", changes = [{ time = 5.0, heading = 1.0 }, { time = 4.0, heading = 0.0 }] }",
        "45.0",
    ))
    .unwrap_err();
    assert_eq!(
        e.to_string(),
        "evader.behaviour.changes[1].time = 4: must be greater than the previous time 5"
    );
    let no_pursuers =
        "[evader]\nposition = [0.0, 0.0]\nheading = 0.0\nspeed = 1.0\npursuers = []\n";
    assert!(matches!(
        Scenario::from_toml_str(no_pursuers),
        Err(Error::TomlParse(_)) | Err(Error::NoPursuers)
    ));
    let no_pursuers =
        "pursuers = []\n[evader]\nposition = [0.0, 0.0]\nheading = 0.0\nspeed = 1.0\n";
    assert!(matches!(
        Scenario::from_toml_str(no_pursuers),
        Err(Error::NoPursuers)
    ));
    let e = Scenario::from_toml_str("[evader]\nposition = [0.0]\nheading = 0.0\nspeed = 1.0\n")
        .unwrap_err();
    assert!(matches!(e, Error::TomlParse(_)), "{e}");
}
