use super::{KnowledgeOptions, knowledge};

#[test]
fn the_quick_study_writes_its_files_and_is_deterministic() {
    let dir = tempfile::tempdir().expect("temp dir");
    let options = KnowledgeOptions::quick(dir.path().join("a"));
    let files = knowledge(&options, &|_| {}).expect("study");
    assert!(files.iter().any(|f| f == "duel_knowledge.md"));
    let a = std::fs::read(dir.path().join("a/duel_knowledge.json")).expect("json");
    let options = KnowledgeOptions::quick(dir.path().join("b"));
    knowledge(&options, &|_| {}).expect("study");
    let b = std::fs::read(dir.path().join("b/duel_knowledge.json")).expect("json");
    assert_eq!(a, b);
    let study: serde_json::Value = serde_json::from_slice(&a).expect("json");
    // The target is five times the goal-seeking evader's payoff.
    let goal = study["goal_seeking"].as_f64().expect("goal");
    assert!((study["target"].as_f64().expect("target") - 5.0 * goal).abs() < 1e-9);
    let rounds = study["results"][0]["rounds"].as_array().expect("rounds");
    let psro = study["results"][0]["psro"].as_array().expect("psro");
    assert_eq!(rounds.len(), options.fictitious.0 + 1);
    assert_eq!(psro.len(), options.fictitious.0 + 1);
    for r in rounds.iter().chain(psro) {
        let x = r["nash_conv"].as_f64().expect("nash_conv");
        let e = r["best_evader"].as_f64().expect("best evader");
        let p = r["best_pursuers"].as_f64().expect("best pursuers");
        assert!((x - (e - p)).abs() < 1e-9);
    }
}
