//! Fuzzing scenario TOML: valid files (presets and a rich scenario, written by the
//! library) are mutated byte by byte, line by line and value by value. Loading must
//! give a typed error with a message, or a scenario that validates, round-trips and
//! runs a few steps; never a panic. A failing save leaves nothing behind.

use crate::strategies::rich;
use crate::text_mutation::{
    Mutation, apply, assert_failing_saves_leave_nothing, entries, mutation,
};
use crate::tree_edit::{self, Edit, Step, Tree, edit};
use proptest::prelude::*;
use skfacl_pursuit_game::{
    BehaviourSpec, Environment, Error, HeadingChange, PursuitGame, Scenario, ValidScenario,
};

/// Steps run on a loaded scenario: enough to exercise the dynamics and the evader
/// behaviour, independent of the (possibly absurd) horizon.
const STEPS: usize = 5;

/// Every valid file the mutations start from, as the library writes it.
fn seeds() -> Vec<String> {
    let scripted = Scenario::case1().with_evader_behaviour(BehaviourSpec::Scripted {
        changes: vec![
            HeadingChange {
                time: 2.0,
                heading: 0.5,
            },
            HeadingChange {
                time: 4.0,
                heading: -1.0,
            },
        ],
    });
    [
        Scenario::case1(),
        Scenario::case2(),
        Scenario::case3(),
        rich(),
        scripted,
    ]
    .iter()
    .map(|s| s.to_toml().expect("a valid scenario serialises"))
    .collect()
}

/// Replacement texts for a number that only TOML spells so (beside the shared
/// `text_mutation::NUMBER_SPELLINGS`): signed NaN and infinity, an `i64` limit and
/// an inline table.
const REPLACEMENTS: &[&str] = &["-nan", "+inf", "9223372036854775807", "{ a = 1 }"];

/// Lines inserted at a random place: unknown keys, stray headers, duplicates.
const INSERTIONS: &[&str] = &[
    "colour = \"red\"",
    "dt = 2.0",
    "[evader]",
    "[[pursuers]]",
    "[extra]",
    "pursuers = 3",
    "evader = []",
    "behaviour = { kind = \"teleport\" }",
    "= 1",
    "[",
    "\"\"\"",
];

#[derive(Debug, Clone, Copy)]
enum ValueKind {
    Nan,
    Inf,
    NegInf,
    Huge,
    NegHuge,
    Zero,
    Negative,
    MaxInt,
    Text,
    EmptyArray,
    EmptyTable,
    Bool,
}

/// A structural mutation of the parsed document (see `tree_edit.rs`): one value
/// replaced, removed or duplicated, or an unknown key added.
fn toml_edit() -> impl Strategy<Value = Edit<ValueKind>> {
    edit(prop::sample::select(vec![
        ValueKind::Nan,
        ValueKind::Inf,
        ValueKind::NegInf,
        ValueKind::Huge,
        ValueKind::NegHuge,
        ValueKind::Zero,
        ValueKind::Negative,
        ValueKind::MaxInt,
        ValueKind::Text,
        ValueKind::EmptyArray,
        ValueKind::EmptyTable,
        ValueKind::Bool,
    ]))
}

fn make(kind: ValueKind) -> toml::Value {
    use toml::Value;
    match kind {
        ValueKind::Nan => Value::Float(f64::NAN),
        ValueKind::Inf => Value::Float(f64::INFINITY),
        ValueKind::NegInf => Value::Float(f64::NEG_INFINITY),
        ValueKind::Huge => Value::Float(1e308),
        ValueKind::NegHuge => Value::Float(-1e308),
        ValueKind::Zero => Value::Float(0.0),
        ValueKind::Negative => Value::Float(-1.0),
        ValueKind::MaxInt => Value::Integer(i64::MAX),
        ValueKind::Text => Value::String("x".into()),
        ValueKind::EmptyArray => Value::Array(Vec::new()),
        ValueKind::EmptyTable => Value::Table(toml::Table::new()),
        ValueKind::Bool => Value::Boolean(true),
    }
}

impl_tree!(toml::Value, Table);

/// Applies `edit` to the document; returns the edited text and the name of the key
/// it touched (the last key on the path), if any.
fn apply_edit(text: &str, edit: &Edit<ValueKind>) -> (String, Option<String>) {
    let mut root = toml::Value::Table(toml::from_str(text).expect("a seed file parses"));
    let touched = tree_edit::apply(&mut root, edit, |value, &kind| *value = make(kind));
    (
        toml::to_string(&root).unwrap_or_else(|e| format!("unserialisable edit: {e}")),
        touched,
    )
}

fn field(e: &Error) -> Option<&str> {
    match e {
        Error::NotFinite { field, .. }
        | Error::NotPositive { field, .. }
        | Error::Negative { field, .. }
        | Error::OutOfRange { field, .. }
        | Error::NotIncreasing { field, .. } => Some(field),
        _ => None,
    }
}

/// The contract: a typed error with a message (a validation error names its field),
/// or a checked scenario that round-trips through TOML and runs a few steps.
fn check(loaded: Result<ValidScenario, Error>) -> Result<(), TestCaseError> {
    let scenario = match loaded {
        Err(e) => {
            prop_assert!(!e.to_string().is_empty(), "empty message for {e:?}");
            if let Some(f) = field(&e) {
                prop_assert!(!f.is_empty(), "no field named: {e:?}");
                prop_assert!(e.to_string().contains(f), "{e}");
            }
            return Ok(());
        }
        Ok(s) => s,
    };
    let text = scenario.to_toml();
    prop_assert!(text.is_ok(), "{:?}", text);
    let back = Scenario::from_toml_str(&text.unwrap_or_default());
    prop_assert_eq!(back.as_ref().ok(), Some(scenario.scenario()), "{:?}", back);
    let game = PursuitGame::new(scenario.clone());
    prop_assert!(
        game.is_ok(),
        "a validated scenario must build: {:?}",
        game.err()
    );
    let Ok(mut game) = game else { return Ok(()) };
    for seed in [0, 1] {
        // A noisy start may be a capture: a typed error, not a panic.
        if game.reset(seed).is_err() {
            continue;
        }
        let mut headings = vec![0.0; game.num_actions()];
        for _ in 0..STEPS {
            let obs = game.observation();
            for (h, p) in headings.iter_mut().zip(&obs.pursuers) {
                let los = obs.evader.position - p.position;
                *h = los.y.atan2(los.x);
                if !h.is_finite() {
                    *h = 0.0;
                }
            }
            match game.step(&headings) {
                Ok(step) if step.done() => break,
                Ok(_) => {}
                Err(e) => {
                    prop_assert!(!e.to_string().is_empty());
                    break;
                }
            }
        }
    }
    Ok(())
}

/// Loads `bytes` both from a file in a fresh temporary folder (invalid UTF-8
/// included) and, when it is text, from a string.
fn load_both(bytes: &[u8]) -> Result<(), TestCaseError> {
    let dir = tempfile::tempdir().expect("temp dir");
    let path = dir.path().join("fuzzed.toml");
    std::fs::write(&path, bytes).expect("temp file");
    check(Scenario::load(&path).and_then(|s| s.check()))?;
    if let Ok(text) = std::str::from_utf8(bytes) {
        check(Scenario::from_toml_str(text).and_then(|s| s.check()))?;
    }
    Ok(())
}

/// One to three text mutations of a scenario file.
fn text_mutations() -> impl Strategy<Value = Vec<Mutation>> {
    prop::collection::vec(mutation(REPLACEMENTS, INSERTIONS), 1..=3)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(1024))]

    #[test]
    fn mutated_scenario_text_never_panics(seed in 0usize..5, mutations in text_mutations()) {
        let seed = seeds()[seed].clone().into_bytes();
        load_both(&mutations.iter().fold(seed, |bytes, m| apply(&bytes, m)))?;
    }

    #[test]
    fn edited_scenario_values_never_panic(seed in 0usize..5, edits in prop::collection::vec(toml_edit(), 1..=2)) {
        let mut text = seeds()[seed].clone();
        let mut touched = None;
        for e in &edits {
            let (t, key) = apply_edit(&text, e);
            text = t;
            touched = key;
            if toml::from_str::<toml::Table>(&text).is_err() {
                break;
            }
        }
        let loaded = Scenario::from_toml_str(&text).and_then(|s| s.check());
        // With one edit the only bad value is the touched one: a validation error
        // must name it (or a speed derived from it), an unknown key is named.
        if let (1, Some(key), Err(e)) = (edits.len(), &touched, &loaded) {
            let msg = crate::chain(e);
            if key == "unknown_field" {
                prop_assert!(msg.contains(key), "{msg}");
            } else if let Some(f) = field(e) {
                prop_assert!(
                    f.contains(key.as_str()) || f.ends_with("_speed"),
                    "edited {key}, error names {f}: {msg}"
                );
            }
        }
        check(loaded)?;
    }
}

#[test]
fn failing_saves_leave_no_file_behind() {
    let dir = tempfile::tempdir().expect("temp dir");
    assert_failing_saves_leave_nothing(
        dir.path(),
        "case.toml",
        |path| Scenario::case2().save(path),
        |e| matches!(e, Error::Io { .. }),
    );
    // An invalid scenario is refused before anything is written.
    let path = dir.path().join("bad.toml");
    assert!(Scenario::case1().with_dt(f64::NAN).save(&path).is_err());
    assert_eq!(entries(dir.path()), ["taken"]);
}
