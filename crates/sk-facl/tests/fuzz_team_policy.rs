//! Fuzzing team policy JSON: valid files (written by `TeamPolicy::save` for built and
//! briefly trained agents) are mutated byte by byte, line by line and value by
//! value. `TeamPolicy::load` and `TeamPolicy::into_agent` must give a typed error
//! with a message, or an agent that runs a short episode; never a panic. A failing
//! save leaves nothing behind.

use crate::support::training;
use std::path::{Path, PathBuf};

use crate::json_edit::{REPLACEMENTS, apply_edit, edit};
use crate::text_mutation::{apply, assert_failing_saves_leave_nothing, mutation};
use proptest::prelude::*;
use sk_facl::{
    FaclBase, LearningConfig, Method, Mode, PolicyError, TeamPolicy, TraceParams, apollonius,
    evaluate, train,
};
use skfacl_facl::TraceKind;
use skfacl_pursuit_game::{PursuitGame, Scenario};

/// Pursuers of every seed policy (the paper's two).
const PURSUERS: usize = 2;

/// A short game: a loaded agent flies a few steps, whatever its file said.
fn short_game() -> PursuitGame {
    PursuitGame::new(Scenario::case2().with_horizon(5.0)).expect("valid scenario")
}

/// A temporary folder under the system's, removed on drop (the crate has no
/// `tempfile` dependency and needs none for this).
struct TempDir(PathBuf);

impl TempDir {
    fn new() -> Self {
        use std::sync::atomic::{AtomicU64, Ordering};
        static NEXT: AtomicU64 = AtomicU64::new(0);
        let path = std::env::temp_dir().join(format!(
            "sk-facl-fuzz-{}-{}",
            std::process::id(),
            NEXT.fetch_add(1, Ordering::Relaxed)
        ));
        std::fs::create_dir_all(&path).expect("temp dir");
        Self(path)
    }

    fn path(&self) -> &Path {
        &self.0
    }
}

impl Drop for TempDir {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

/// The valid files the mutations start from: SK-FACL trained for a few short
/// episodes, and an untrained pure FACL with traces.
fn seeds() -> Vec<String> {
    let dir = TempDir::new();
    let mut game = PursuitGame::new(Scenario::case2().with_horizon(20.0)).expect("valid");
    let paper = LearningConfig::paper();
    let mut sk = paper
        .build(Method::SkFacl, apollonius(), PURSUERS, 7)
        .expect("valid config");
    let config = training(3, 0);
    train(&mut sk, &mut game, &config, |_| {}).expect("training runs");
    let mut traced = LearningConfig::project_default();
    traced.traces = Some(TraceParams {
        lambda: 0.8,
        kind: TraceKind::Accumulating,
    });
    let method = Method::Facl(FaclBase::LineOfSight);
    let facl = traced
        .build(method, apollonius(), PURSUERS, 1)
        .expect("valid config");
    [
        TeamPolicy::of(&sk, Method::SkFacl, paper),
        TeamPolicy::of(&facl, method, traced),
    ]
    .into_iter()
    .map(|policy| {
        let path = dir.path().join("team.json");
        policy.expect("learners to save").save(&path).expect("save");
        std::fs::read_to_string(&path).expect("read back")
    })
    .collect()
}

thread_local! {
    /// The seed files, built once per test thread (training takes a moment).
    static SEEDS: Vec<String> = seeds();
}

/// Lines inserted at a random place: unknown and duplicate fields, stray brackets.
const INSERTIONS: &[&str] = &[
    "\"extra\": 1,",
    "\"format\": \"skfacl-team-policy\",",
    "\"version\": 2,",
    "\"actor\": [],",
    "\"pursuers\": [],",
    "\"method\": \"kc\",",
    "\"sigma\": -1,",
    "{",
    "]",
    ",",
];

fn check_error(e: &PolicyError) -> Result<(), TestCaseError> {
    prop_assert!(!e.to_string().is_empty(), "empty message for {e:?}");
    Ok(())
}

/// The contract for one file: a typed error, or a policy that saves and reloads
/// equal and builds an agent that flies a short episode (or refuses with a typed
/// error); never a panic.
fn check_file(dir: &Path, bytes: &[u8]) -> Result<(), TestCaseError> {
    let path = dir.join("fuzzed.json");
    std::fs::write(&path, bytes).expect("temp file");
    let policy = match TeamPolicy::load(&path) {
        Err(e) => return check_error(&e),
        Ok(p) => p,
    };
    let again = dir.join("again.json");
    let saved = policy.save(&again);
    prop_assert!(saved.is_ok(), "{saved:?}");
    let back = TeamPolicy::load(&again);
    prop_assert!(back.is_ok(), "{back:?}");
    prop_assert_eq!(back.ok(), Some(policy.clone()));
    if let Err(e) = policy.clone().into_agent(PURSUERS + 1, 0, &path) {
        check_error(&e)?;
    }
    let mut agent = match policy.into_agent(PURSUERS, 0, &path) {
        Err(e) => return check_error(&e),
        Ok(agent) => agent,
    };
    let mut game = short_game();
    for mode in [Mode::Greedy, Mode::Explore, Mode::Train] {
        if let Err(e) = evaluate(&mut agent, &mut game, 0, mode) {
            prop_assert!(!e.to_string().is_empty());
        }
    }
    if let Err(e) = agent.run_episode(&mut game, 1, Mode::Train) {
        prop_assert!(!e.to_string().is_empty());
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(1024))]

    #[test]
    fn mutated_team_policy_text_never_panics(
        seed in 0usize..2,
        mutations in prop::collection::vec(mutation(REPLACEMENTS, INSERTIONS), 1..=3),
    ) {
        let dir = TempDir::new();
        let mut bytes = SEEDS.with(|s| s[seed].clone()).into_bytes();
        for m in &mutations {
            bytes = apply(&bytes, m);
        }
        check_file(dir.path(), &bytes)?;
    }

    #[test]
    fn edited_team_policy_values_never_panic(
        seed in 0usize..2,
        edits in prop::collection::vec(edit(), 1..=2),
    ) {
        let dir = TempDir::new();
        let mut text = SEEDS.with(|s| s[seed].clone());
        for e in &edits {
            text = apply_edit(&text, e);
        }
        check_file(dir.path(), text.as_bytes())?;
    }
}

#[test]
fn failing_saves_leave_no_file_behind() {
    let dir = TempDir::new();
    let config = LearningConfig::paper();
    let agent = config
        .build(Method::SkFacl, apollonius(), PURSUERS, 0)
        .expect("valid");
    let policy = TeamPolicy::of(&agent, Method::SkFacl, config).expect("learners");
    assert_failing_saves_leave_nothing(
        dir.path(),
        "team.json",
        |path| policy.save(path),
        |e| matches!(e, PolicyError::Io { .. }),
    );
    // Knowledge control has nothing to save.
    let kc = config
        .build(Method::KnowledgeControl, apollonius(), PURSUERS, 0)
        .expect("valid");
    assert!(matches!(
        TeamPolicy::of(&kc, Method::KnowledgeControl, config),
        Err(PolicyError::NothingToSave { .. })
    ));
}
