//! Scenario TOML: round trips, templates, atomic writes and bad input.

use skfacl_pursuit_game::{
    BehaviourSpec, DEFAULT_DT, DEFAULT_HORIZON, DvReading, Error, HeadingChange, MAX_EPISODE_STEPS,
    ModelError, PursuitGame, RandomEvaderParams, Scenario, SmartEvaderParams, TurnRule,
    ValidScenario,
};

use crate::strategies::rich;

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
    let minimal = case1_with("", "", "45.0");
    assert_eq!(
        Scenario::from_toml_str(&minimal).unwrap(),
        Scenario::case1()
    );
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
        let msg = crate::chain(&e);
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
    // Parsing takes any values; the check names the bad one.
    let checked = |text: &str| Scenario::from_toml_str(text).and_then(|s| s.check());
    assert_eq!(
        Scenario::from_toml_str(&case1_with("dt = 0.0", "", "45.0"))
            .unwrap()
            .dt,
        0.0
    );
    let e = checked(&case1_with("", "", "-3.0")).unwrap_err();
    assert_eq!(e.to_string(), "pursuers[1].speed = -3: must be positive");
    let e = checked(&case1_with("dt = 0.0", "", "45.0")).unwrap_err();
    assert!(
        matches!(e, Error::NotPositive { ref field, .. } if field == "dt"),
        "{e}"
    );
    let e = checked(&case1_with("horizon = 0.5", "", "45.0")).unwrap_err();
    assert!(matches!(e, Error::HorizonShorterThanStep { .. }), "{e}");
    let e = checked(&case1_with("dt = nan", "", "45.0")).unwrap_err();
    assert!(
        matches!(e, Error::NotFinite { ref field, .. } if field == "dt"),
        "{e}"
    );
    let e = checked(&case1_with("[delta_v]\nfraction = 1.5", "", "45.0")).unwrap_err();
    assert_eq!(e.to_string(), "delta_v.fraction = 1.5: must lie in [0, 1)");
    let e = checked(&case1_with(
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
        checked(no_pursuers),
        Err(Error::TomlParse(_)) | Err(Error::NoPursuers)
    ));
    let no_pursuers =
        "pursuers = []\n[evader]\nposition = [0.0, 0.0]\nheading = 0.0\nspeed = 1.0\n";
    assert!(matches!(checked(no_pursuers), Err(Error::NoPursuers)));
    let e = Scenario::from_toml_str("[evader]\nposition = [0.0]\nheading = 0.0\nspeed = 1.0\n")
        .unwrap_err();
    assert!(matches!(e, Error::TomlParse(_)), "{e}");
}

/// Case 1 with `assignment` added to `table` (`""`, `[evader]` or `[[pursuers]]`,
/// the first pursuer).
fn case1_plus(table: &str, assignment: &str) -> String {
    let (top, evader, pursuer) = match table {
        "" => (assignment, "", ""),
        "[evader]" => ("", assignment, ""),
        "[[pursuers]]" => ("", "", assignment),
        other => panic!("unexpected table {other}"),
    };
    format!(
        "{top}\n[evader]\nposition = [-500.0, -500.0]\nheading = 0.25\nspeed = 50.0\n{evader}\n\
         [[pursuers]]\nposition = [2500.0, -1500.0]\nheading = 0.0\nspeed = 45.0\n{pursuer}\n\
         [[pursuers]]\nposition = [3200.0, 2500.0]\nheading = 3.0\nspeed = 45.0\n"
    )
}

/// `text` without the table `name` and its subtables (`[name]`, `[name.x]`,
/// `[[name.x]]`), up to the next other table.
fn without_table(text: &str, name: &str) -> String {
    let mut out = String::new();
    let mut skipping = false;
    for line in text.lines() {
        if line.starts_with('[') {
            let header = line.trim_matches(|c| c == '[' || c == ']');
            skipping = header == name || header.starts_with(&format!("{name}."));
        }
        if !skipping {
            out.push_str(line);
            out.push('\n');
        }
    }
    out
}

fn scripted() -> Scenario {
    Scenario::case1().with_evader_behaviour(BehaviourSpec::Scripted {
        changes: vec![
            HeadingChange {
                time: 5.0,
                heading: 0.5,
            },
            HeadingChange {
                time: 9.0,
                heading: -0.5,
            },
        ],
    })
}

fn flee() -> Scenario {
    Scenario::case1().with_evader_behaviour(BehaviourSpec::Smart(SmartEvaderParams {
        turn: TurnRule::Flee,
        max_turns: 1,
        ..SmartEvaderParams::case3()
    }))
}

/// Scenarios with every behaviour and turn, and with every optional key set.
fn every_behaviour() -> [Scenario; 5] {
    [
        Scenario::case1(),
        Scenario::case3(),
        scripted(),
        flee(),
        rich(),
    ]
}

#[test]
fn every_commented_out_key_of_a_template_parses_and_shows_its_default() {
    let mut behaviours = Vec::new();
    let mut turns = Vec::new();
    for s in every_behaviour() {
        let text = s.to_toml().unwrap();
        let mut keys = Vec::new();
        for (n, line) in text.lines().enumerate() {
            let Some(code) = line.strip_prefix("# ") else {
                continue;
            };
            let Some((key, _)) = code.split_once(" = ") else {
                continue;
            };
            if !key.chars().all(|c| c.is_ascii_lowercase() || c == '_') {
                continue;
            }
            keys.push(key.to_owned());
            // Uncommented in place; an alternative replaces the table it stands for.
            let mut edited: Vec<String> = text.lines().map(str::to_owned).collect();
            edited[n] = code.to_owned();
            let edited = edited.join("\n");
            let edited = match key {
                "behaviour" => without_table(&edited, "evader.behaviour"),
                "turn" => without_table(&edited, "evader.behaviour.turn"),
                _ => edited,
            };
            let parsed = Scenario::from_toml_str(&edited)
                .unwrap_or_else(|e| panic!("`{code}` does not parse: {e}\n{edited}"));
            parsed
                .check()
                .unwrap_or_else(|e| panic!("`{code}` is not valid: {e}"));
            match key {
                "capture_distance" => assert_eq!(parsed.capture_distance, Some(10.0)),
                "start_noise" => {
                    let noise = parsed.start_noise.expect("set");
                    assert!(noise.position > 0.0 && noise.heading > 0.0, "{noise:?}");
                }
                "model_error" => {
                    assert_eq!(parsed.pursuers[0].model_error, Some(ModelError::default()));
                }
                "behaviour" => behaviours.push(parsed.evader.behaviour.clone()),
                "turn" => match parsed.evader.behaviour {
                    BehaviourSpec::Smart(p) => turns.push(p.turn),
                    other => panic!("turn without a smart evader: {other:?}"),
                },
                other => panic!("unexpected commented-out key {other}"),
            }
        }
        // What a scenario leaves unset is offered.
        for (unset, key) in [
            (s.capture_distance.is_none(), "capture_distance"),
            (s.start_noise.is_none(), "start_noise"),
            (
                s.pursuers.iter().all(|p| p.model_error.is_none()),
                "model_error",
            ),
        ] {
            assert_eq!(keys.contains(&key.to_owned()), unset, "{key} in\n{text}");
        }
        assert_eq!(
            keys.iter().filter(|k| *k == "behaviour").count(),
            3,
            "{text}"
        );
    }
    // Every behaviour is offered, the smart one with its defaults (Case 3's).
    assert!(
        behaviours.contains(&BehaviourSpec::Straight),
        "{behaviours:?}"
    );
    assert!(
        behaviours
            .iter()
            .any(|b| matches!(b, BehaviourSpec::Scripted { changes } if !changes.is_empty())),
        "{behaviours:?}"
    );
    assert!(
        behaviours.contains(&BehaviourSpec::Smart(SmartEvaderParams::default())),
        "{behaviours:?}"
    );
    assert!(
        behaviours.contains(&BehaviourSpec::Random(RandomEvaderParams::default())),
        "{behaviours:?}"
    );
    assert!(turns.contains(&TurnRule::Flee), "{turns:?}");
    assert!(
        turns.contains(&SmartEvaderParams::case3().turn),
        "{turns:?}"
    );
}

/// The comment lines just above the first line of `text` that starts with `key = `.
fn comment_above(text: &str, key: &str) -> String {
    let lines: Vec<&str> = text.lines().collect();
    let at = lines
        .iter()
        .position(|l| l.starts_with(&format!("{key} = ")))
        .unwrap_or_else(|| panic!("no {key} in\n{text}"));
    let start = lines[..at]
        .iter()
        .rposition(|l| !l.starts_with('#'))
        .map_or(0, |i| i + 1);
    lines[start..at]
        .iter()
        .map(|l| l.trim_start_matches('#').trim())
        .collect::<Vec<_>>()
        .join(" ")
}

#[test]
fn a_template_explains_every_key_with_its_default() {
    let case3 = Scenario::case3().to_toml().unwrap();
    let smart = SmartEvaderParams::case3();
    for (key, needle) in [
        ("dt", format!("default {DEFAULT_DT:.1}")),
        ("horizon", format!("default {DEFAULT_HORIZON:.1}")),
        (
            "horizon",
            format!("at most {:.0e} steps", MAX_EPISODE_STEPS as f64),
        ),
        ("capture_check", "default \"sampled\"".to_owned()),
        (
            "trigger_distance",
            format!("default {:.1}", smart.trigger_distance),
        ),
        ("max_turns", format!("default {}", smart.max_turns)),
        ("cooldown", format!("default {:.1}", smart.cooldown)),
    ] {
        let doc = comment_above(&case3, key);
        assert!(doc.contains(&needle), "{key}: {doc:?} lacks {needle:?}");
    }
    // Every field of every behaviour, of the speed errors and of the start noise is
    // named, whichever behaviour the scenario has.
    for text in [Scenario::case1().to_toml().unwrap(), case3] {
        for field in [
            "changes",
            "time",
            "heading",
            "trigger_distance",
            "max_turns",
            "cooldown",
            "turn",
            "swerve",
            "flee",
            "angle",
            "actuation",
            "own_estimate",
            "evader_estimate",
            "factor",
            "offset",
            "reading",
            "fraction",
            "estimate_own",
            "estimate_evader",
            "sampled",
            "continuous",
            "capture_distance",
            "start_noise",
            "position",
            "speed",
        ] {
            assert!(text.contains(field), "{field} missing from\n{text}");
        }
    }
}

#[test]
fn no_comment_repeats_a_line_of_the_file() {
    // Editing the first occurrence of `dt = 1.0` edits dt, not a comment.
    for s in every_behaviour() {
        let text = s.to_toml().unwrap();
        let (comments, code): (Vec<&str>, Vec<&str>) =
            text.lines().partition(|l| l.starts_with('#'));
        for line in code.iter().filter(|l| l.contains(" = ")) {
            for c in &comments {
                assert!(!c.contains(line), "{line:?} repeated in {c:?}");
            }
        }
    }
}

#[test]
fn every_template_round_trips_whatever_the_behaviour() {
    for s in [
        Scenario::case3(),
        flee(),
        scripted(),
        Scenario::case2().with_speed_error(DvReading::EstimateOwn, 0.1),
        rich(),
    ] {
        let text = s.to_toml().unwrap();
        let back = Scenario::from_toml_str(&text).unwrap();
        assert_eq!(back, s, "{text}");
        // Writing the parsed scenario again gives the same text.
        assert_eq!(back.to_toml().unwrap(), text);
    }
}

#[test]
fn smart_evader_fields_default_to_case_3() {
    let all = Scenario::from_toml_str(&case1_plus("[evader]", "behaviour = { kind = \"smart\" }"))
        .unwrap();
    assert_eq!(all.evader.behaviour, Scenario::case3().evader.behaviour);
    let some = Scenario::from_toml_str(&case1_plus(
        "[evader]",
        "behaviour = { kind = \"smart\", max_turns = 5, turn = { kind = \"flee\" } }",
    ))
    .unwrap();
    assert_eq!(
        some.evader.behaviour,
        BehaviourSpec::Smart(SmartEvaderParams {
            max_turns: 5,
            turn: TurnRule::Flee,
            ..SmartEvaderParams::case3()
        })
    );
}

#[test]
fn positions_of_the_wrong_length_say_so() {
    for (value, expected) in [
        (
            "[1.0, 2.0, 3.0]",
            "position: expected 2 numbers [x, y], got 3",
        ),
        ("[1.0]", "position: expected 2 numbers [x, y], got 1"),
        ("[]", "position: expected 2 numbers [x, y], got 0"),
        ("[1.0, \"a\"]", "expected a number in position [x, y]"),
        (
            "{ x = 1.0, y = 2.0 }",
            "expected a position as 2 numbers [x, y]",
        ),
        ("7.0", "expected a position as 2 numbers [x, y]"),
    ] {
        for table in ["[evader]", "[[pursuers]]"] {
            let text = case1_plus("", "").replacen(
                if table == "[evader]" {
                    "position = [-500.0, -500.0]"
                } else {
                    "position = [3200.0, 2500.0]"
                },
                &format!("position = {value}"),
                1,
            );
            let e = Scenario::from_toml_str(&text).unwrap_err();
            assert!(matches!(e, Error::TomlParse(_)), "{e}");
            let msg = crate::chain(&e);
            assert!(msg.contains(expected), "{value} in {table}: {msg}");
            // The snippet names the line and keeps it on its own line.
            assert!(msg.contains(&format!("position = {value}")), "{msg}");
            assert!(msg.lines().count() >= 4, "{msg}");
            assert!(!msg.contains("matrix array"), "{msg}");
        }
    }
    // Integers are numbers too.
    let text = case1_plus("", "").replacen("[-500.0, -500.0]", "[-500, -500]", 1);
    assert_eq!(Scenario::from_toml_str(&text).unwrap(), Scenario::case1());
}

#[test]
fn readings_take_either_spelling_and_are_written_with_underscores() {
    for (spelling, reading) in [
        ("estimate_own", DvReading::EstimateOwn),
        ("estimate-own", DvReading::EstimateOwn),
        ("estimate_evader", DvReading::EstimateEvader),
        ("estimate-evader", DvReading::EstimateEvader),
        ("actuation", DvReading::Actuation),
    ] {
        let text = case1_plus(
            "",
            &format!("delta_v = {{ reading = \"{spelling}\", fraction = 0.3 }}"),
        );
        let s = Scenario::from_toml_str(&text).unwrap();
        assert_eq!(s.delta_v.reading, reading, "{spelling}");
        let written = s.to_toml().unwrap();
        let canonical = spelling.replace('-', "_");
        assert!(
            written.contains(&format!("reading = \"{canonical}\"")),
            "{written}"
        );
    }
    let e = Scenario::from_toml_str(&case1_plus("", "delta_v = { reading = \"estimate own\" }"))
        .unwrap_err();
    assert!(crate::chain(&e).contains("estimate own"), "{e}");
}

#[test]
fn check_gives_a_valid_scenario_once() {
    let valid = rich().check().unwrap();
    assert_eq!(valid.scenario(), &rich());
    assert_eq!(valid.num_steps(), 300);
    assert_eq!(
        valid.pursuer_speeds(),
        rich().pursuer_speeds().unwrap().as_slice()
    );
    assert_eq!(valid.clone().into_inner(), rich());
    // A game from a valid scenario and from the plain one are the same game.
    let from_valid = PursuitGame::new(valid.clone()).unwrap();
    let from_plain = PursuitGame::new(rich()).unwrap();
    assert_eq!(from_valid.scenario(), from_plain.scenario());
    assert_eq!(from_valid.observation(), from_plain.observation());
    // Serialised as the scenario; checked again when read back.
    let text = toml::to_string(&valid).unwrap();
    assert_eq!(text, toml::to_string(&rich()).unwrap());
    let back: ValidScenario = toml::from_str(&text).unwrap();
    assert_eq!(back, valid);
    let bad = toml::to_string(&Scenario::case1().with_dt(-1.0)).unwrap();
    let e = toml::from_str::<ValidScenario>(&bad).unwrap_err();
    assert!(e.to_string().contains("dt = -1: must be positive"), "{e}");
    // The game refuses an invalid scenario with the same error as check.
    let e = PursuitGame::new(Scenario::case1().with_dt(-1.0)).unwrap_err();
    assert_eq!(e.to_string(), "dt = -1: must be positive");
}

#[test]
fn episodes_beyond_the_step_limit_are_refused_by_the_check() {
    let limit = MAX_EPISODE_STEPS as f64;
    // Exactly at the limit is fine; one step more is not.
    let at = Scenario::case1().with_dt(1.0).with_horizon(limit);
    assert_eq!(at.check().unwrap().num_steps(), MAX_EPISODE_STEPS);
    let beyond = Scenario::case1().with_dt(1.0).with_horizon(limit + 1.0);
    let e = beyond.check().unwrap_err();
    assert!(
        matches!(e, Error::TooManySteps { horizon, dt, steps, limit: l }
            if horizon == limit + 1.0 && dt == 1.0 && steps == limit + 1.0 && l == MAX_EPISODE_STEPS),
        "{e:?}"
    );
    assert_eq!(
        Scenario::case1()
            .with_dt(1e-9)
            .check()
            .unwrap_err()
            .to_string(),
        "horizon = 200 s at dt = 0.000000001 s is 2.0e11 steps per episode (horizon / dt); \
         the limit is 1e7"
    );
    // From a file too, and a game is never built from it.
    let text = case1_plus("", "horizon = 1e12");
    let s = Scenario::from_toml_str(&text).unwrap();
    assert!(matches!(s.check(), Err(Error::TooManySteps { .. })));
    assert!(matches!(
        PursuitGame::new(s),
        Err(Error::TooManySteps { .. })
    ));
}
