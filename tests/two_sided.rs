//! The two-sided game on the command line: `simulate --evader-policy`,
//! `train --side evader | --opponent`, `selfplay`, `two-sided`, and their errors.

use crate::binary::{
    arg, assert_clean_failure, assert_success, json, json_file, skfacl, skfacl_into_closed_pipe,
    stderr, stdout, words,
};
use serde_json::Value;

#[test]
fn simulate_duel_reports_the_evader() {
    let v = json(&skfacl!("simulate --preset duel --method kc --json"));
    let e = &v["evader"];
    assert_eq!(e["method"], "goal-seeking");
    assert_eq!(e["reached_goal"], true);
    assert!(e["captured_at"].is_null());
    let payoff = e["payoff"].as_f64().expect("payoff");
    // The payoff is the miss from the nearest pursuer.
    let nearest = v["pursuers"]
        .as_array()
        .expect("pursuers")
        .iter()
        .filter_map(|p| p["min_distance"].as_f64())
        .fold(f64::INFINITY, f64::min);
    // Copied through, bit for bit.
    assert_eq!(payoff.to_bits(), nearest.to_bits());
    assert_eq!(e["min_distance"], v["evader"]["payoff"]);
    // The paper's cases report no evader.
    let v = json(&skfacl!("simulate --preset case2 --method kc --json"));
    assert!(v.get("evader").is_none(), "{v}");
    // The text report has the evader's line.
    let o = skfacl(&["simulate", "--preset", "duel", "--method", "kc"]);
    assert!(stdout(&o).contains("E0: payoff"), "{}", stdout(&o));
}

#[test]
fn the_two_sides_train_save_and_play_each_other() {
    let dir = tempfile::tempdir().expect("temp dir");
    let evader = dir.path().join("evader.json");
    let evader = arg(&evader);
    let pursuers = dir.path().join("pursuers.json");
    let pursuers = arg(&pursuers);
    let curve = dir.path().join("curve.csv");
    let v = json(&skfacl!(
        "train --preset duel --side evader --method sk-facl --opponent kc --episodes 20 \
         --seed 2 --eval-every 10 --save {} --curve {} --json",
        evader,
        arg(&curve)
    ));
    assert_eq!(v["side"], "evader");
    assert_eq!(v["method"], "sk-facl");
    assert_eq!(v["guide"], "evasion");
    let evals = v["evaluations"].as_array().expect("evaluations");
    let episodes: Vec<u64> = evals.iter().filter_map(|e| e["episode"].as_u64()).collect();
    assert_eq!(episodes, [0, 10, 20]);
    assert!(
        evals
            .iter()
            .all(|e| e["evader"]["payoff"].as_f64().is_some())
    );
    let csv = std::fs::read_to_string(&curve).expect("curve");
    assert!(csv.starts_with("episode,evader_min_distance,evader_min_distance_exact,payoff\n"));
    assert_eq!(csv.lines().count(), 21);
    // The saved evader, played by simulate, gives the training run's last evaluation.
    let s = json(&skfacl!(
        "simulate --preset duel --method kc --evader-policy {} --json",
        evader
    ));
    assert_eq!(s["evader"]["payoff"], v["evader"]["payoff"]);
    assert_eq!(s["evader"]["method"], "sk-facl");
    // The pursuers learn against it; then both policies play.
    let p = json(&skfacl!(
        "train --preset duel --side pursuers --opponent {} --episodes 20 --eval-every 20 \
         --save {} --json",
        evader,
        pursuers
    ));
    assert_eq!(p["side"], "pursuers");
    assert_eq!(p["opponent"], evader);
    assert!(p["evaluations"][1]["evader"]["payoff"].as_f64().is_some());
    let both = json(&skfacl!(
        "simulate --preset duel --policy {} --evader-policy {} --json",
        pursuers,
        evader
    ));
    assert_eq!(both["evader"]["payoff"], p["evader"]["payoff"]);
    assert_eq!(both["pursuers"], p["pursuers"]);
    // The rules of the evader's policy.
    let rules = skfacl(&["rules", "--policy", evader]);
    assert_success(&rules);
    assert!(
        stdout(&rules).contains("IF threat distance is"),
        "{}",
        stdout(&rules)
    );
    // Each side's file is refused for the other, with a message that says so.
    let o = skfacl(&["simulate", "--preset", "duel", "--evader-policy", pursuers]);
    assert_clean_failure(&o, "the pursuers' policy, not the evader's");
    let o = skfacl(&["simulate", "--preset", "duel", "--policy", evader]);
    assert_clean_failure(&o, "the evader's policy, not the pursuers'");
    let o = skfacl!(
        "train --preset duel --side evader --opponent {} --episodes 1",
        evader
    );
    assert_clean_failure(&o, "the evader's policy");
    // A NaN in the evader's file is refused.
    let text = std::fs::read_to_string(evader).expect("policy");
    let nan = dir.path().join("nan.json");
    std::fs::write(
        &nan,
        text.replacen("\"actor\": [\n", "\"actor\": [\n      NaN,\n", 1),
    )
    .expect("write");
    let o = skfacl!("simulate --preset duel --evader-policy {}", arg(&nan));
    assert_clean_failure(&o, "nan.json");
}

#[test]
fn selfplay_is_deterministic_for_a_seed() {
    let run = || {
        json(&skfacl!(
            "selfplay --method alternating --preset duel --rounds 3 --episodes 15 --seed 5 --json"
        ))
    };
    let a = run();
    assert_eq!(a, run());
    let rounds = a["rounds"].as_array().expect("rounds");
    let sides: Vec<&str> = rounds.iter().filter_map(|r| r["side"].as_str()).collect();
    assert_eq!(sides, ["evader", "pursuers", "evader"]);
    for (k, r) in rounds.iter().enumerate() {
        assert_eq!(r["round"].as_u64(), Some(k as u64));
        assert!(r["payoff"].as_f64().is_some(), "{r}");
    }
    let both = json(&skfacl!(
        "selfplay --method alternating --preset duel --rounds 1 --episodes 5 --simultaneous \
         --json"
    ));
    assert_eq!(both["rounds"][0]["side"], "both");
}

#[test]
fn two_sided_quick_writes_its_tables_and_figures() {
    let dir = tempfile::tempdir().expect("temp dir");
    let out = dir.path().join("two-sided");
    assert_success(&skfacl!("two-sided --quick --quiet --out {}", arg(&out)));
    let md = std::fs::read_to_string(out.join("two_sided.md")).expect("two_sided.md");
    assert!(md.contains("## Cross table"));
    let v = json_file(&out.join("two_sided.json"));
    for f in v["files"].as_array().expect("files") {
        let f = f.as_str().expect("string");
        assert!(out.join(f).is_file(), "listed file {f} is missing");
    }
    // The same bytes with one thread.
    let again = dir.path().join("again");
    assert_success(&skfacl!(
        "two-sided --quick --quiet --threads 1 --out {}",
        arg(&again)
    ));
    assert_eq!(
        std::fs::read(out.join("two_sided.json")).expect("json"),
        std::fs::read(again.join("two_sided.json")).expect("json")
    );
}

#[test]
fn bad_two_sided_input_fails_cleanly() {
    // The evader needs a goal; kc and --guide make no evader learner.
    for (line, needle) in [
        ("--preset case2 --side evader", "no goal"),
        ("--preset duel --side evader --method kc", "learns nothing"),
        ("--preset duel --side evader --guide pn", "--guide"),
        (
            "--preset duel --side evader --method facl --facl-base los",
            "--facl-base los",
        ),
        (
            "--preset duel --side pursuers --opponent kc",
            "--opponent kc",
        ),
        (
            "--preset duel --side evader --opponent /nonexistent/p.json",
            "p.json",
        ),
    ] {
        let o = skfacl!(&format!("train {line} --episodes 1"));
        assert_clean_failure(&o, needle);
    }
    // A controlled evader in a scenario file needs a policy.
    let dir = tempfile::tempdir().expect("temp dir");
    let file = dir.path().join("controlled.toml");
    let template = stdout(&skfacl(&["scenario", "--preset", "duel"]));
    assert!(template.contains("goal_seeking"), "{template}");
    std::fs::write(&file, template.replace("goal_seeking", "controlled")).expect("write");
    let o = skfacl!("simulate --scenario {} --method kc", arg(&file));
    assert_clean_failure(&o, "--evader-policy");
    // Work beyond the limits is refused before it starts.
    let o =
        skfacl!("selfplay --method alternating --preset duel --rounds 100000 --episodes 100000");
    assert_clean_failure(&o, "--rounds");
    // A closed standard output ends quietly.
    let o = skfacl_into_closed_pipe(&words(
        "selfplay --method alternating --preset duel --rounds 1 --episodes 2 --json",
        &[],
    ));
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
}

#[test]
fn fictitious_selfplay_measures_exploitability_and_saves_mixtures() {
    population_round_trip("fictitious");
}

#[test]
fn psro_measures_exploitability_and_saves_its_equilibrium_mixtures() {
    let rounds = population_round_trip("psro");
    for r in &rounds {
        let meta = &r["meta_game"];
        assert!(meta["gap"].as_f64().expect("gap") >= -1e-9, "{meta}");
        assert!(meta["value"].as_f64().expect("value").is_finite(), "{meta}");
    }
}

/// Runs a population method on a small budget and checks its rounds, its
/// determinism and that its saved mixtures play as they did in the run; returns the
/// rounds.
fn population_round_trip(method: &str) -> Vec<Value> {
    let dir = tempfile::tempdir().expect("temp dir");
    let save = dir.path().join(method);
    let args = words(
        "selfplay --preset duel --method {} --rounds 2 --episodes 20 \
         --best-response-episodes 20 --starts 3 --seed 4 --json --save-dir {}",
        &[method, arg(&save)],
    );
    let a = json(&skfacl(&args));
    assert_eq!(a["method"], method);
    let rounds = a["rounds"].as_array().expect("rounds");
    assert_eq!(rounds.len(), 3);
    for (k, r) in rounds.iter().enumerate() {
        assert_eq!(r["round"].as_u64(), Some(k as u64));
        assert_eq!(r["members"].as_u64(), Some(k as u64 + 1));
        for side in ["pursuers", "evader"] {
            let w: Vec<f64> = r["weights"][side]
                .as_array()
                .expect("weights")
                .iter()
                .map(|w| w.as_f64().expect("weight"))
                .collect();
            assert_eq!(w.len(), k + 1, "{r}");
            assert!(w.iter().all(|&w| w >= 0.0), "{r}");
            assert!((w.iter().sum::<f64>() - 1.0).abs() < 1e-9, "{r}");
        }
        let x = &r["exploitability"];
        let nash_conv = x["nash_conv"].as_f64().expect("nash_conv");
        let best_evader = x["best_response_evader"]["payoff"]
            .as_f64()
            .expect("br evader");
        let against = x["evader_against_best_response_pursuers"]["payoff"]
            .as_f64()
            .expect("br pursuers");
        assert!((nash_conv - (best_evader - against)).abs() < 1e-9, "{x}");
    }
    // Deterministic for a seed (the saved files are rewritten identically).
    let first = std::fs::read(save.join("evader-1.json")).expect("member");
    assert_eq!(json(&skfacl(&args)), a);
    assert_eq!(
        std::fs::read(save.join("evader-1.json")).expect("member"),
        first
    );
    // The mixtures play wherever a policy does.
    let pursuers = save.join("pursuers.json");
    let evader = save.join("evader.json");
    let (pursuers, evader_path) = (arg(&pursuers), arg(&evader));
    let mixture = json_file(&evader);
    assert_eq!(mixture["members"].as_array().map(Vec::len), Some(3));
    let saved: Vec<&Value> = mixture["members"]
        .as_array()
        .expect("members")
        .iter()
        .map(|m| &m["weight"])
        .collect();
    let last_weights: Vec<&Value> = rounds[2]["weights"]["evader"]
        .as_array()
        .expect("weights")
        .iter()
        .collect();
    assert_eq!(saved, last_weights);
    let e = json(&skfacl!(
        "evaluate --preset duel --policy {} --evader-policy {} --starts 3 --seed 1000000 --json",
        pursuers,
        evader_path
    ));
    let last = &rounds[2];
    assert_eq!(e["payoff"], last["payoff"], "{e} vs {last}");
    assert_eq!(e["starts"], 3);
    assert_success(&skfacl!(
        "simulate --preset duel --policy {} --evader-policy {} --json",
        pursuers,
        evader_path
    ));
    assert_success(&skfacl!(
        "train --preset duel --side pursuers --opponent {} --episodes 5 --json",
        evader_path
    ));
    rounds.clone()
}

#[test]
fn evaluate_reports_the_payoff_on_held_out_starts() {
    let evaluate = |seed: &str| {
        json(&skfacl!(
            "evaluate --preset duel --evader-guide evasion --starts 4 --seed {} --json",
            seed
        ))
    };
    let a = evaluate("9");
    assert_eq!(a, evaluate("9"));
    assert_eq!(a["starts"], 4);
    assert_eq!(a["evader"]["guide"], "evasion");
    let payoff = a["payoff"].as_f64().expect("payoff");
    assert!(payoff >= 0.0);
    // Another seed, other starts.
    assert_ne!(evaluate("10")["min_distance"], a["min_distance"]);
    // Without an evader policy: the scripted goal-seeking evader.
    let s = json(&skfacl!("evaluate --preset duel --starts 2 --json"));
    assert_eq!(s["evader"]["method"], "scripted");
    let o = skfacl(&["evaluate", "--preset", "duel", "--starts", "0"]);
    assert_clean_failure(&o, "--starts");
    let o = skfacl(&["evaluate", "--preset", "duel", "--starts", "99999999999"]);
    assert_clean_failure(&o, "--starts");
}

#[test]
fn bad_mixture_files_name_the_file_and_the_member() {
    let dir = tempfile::tempdir().expect("temp dir");
    let evader = dir.path().join("evader.json");
    assert_success(&skfacl!(
        "train --preset duel --side evader --episodes 2 --save {}",
        arg(&evader)
    ));
    let write = |name: &str, text: &str| {
        let path = dir.path().join(name);
        std::fs::write(&path, text).expect("write");
        path
    };
    let cases = [
        (
            "weights.json",
            r#"{"format": "skfacl-mixture", "version": 1, "side": "evader", "members": [{"policy": "evader.json", "weight": 0.5}, {"policy": "evader.json", "weight": 0.4}]}"#,
            "sum to",
        ),
        (
            "missing.json",
            r#"{"format": "skfacl-mixture", "version": 1, "side": "evader", "members": [{"policy": "evader.json", "weight": 0.5}, {"policy": "gone.json", "weight": 0.5}]}"#,
            "member 1",
        ),
        (
            "side.json",
            r#"{"format": "skfacl-mixture", "version": 1, "side": "pursuers", "members": [{"policy": "evader.json", "weight": 1.0}]}"#,
            "side.json",
        ),
        (
            "member-side.json",
            r#"{"format": "skfacl-mixture", "version": 1, "side": "pursuers", "members": [{"policy": "evader.json", "weight": 1.0}]}"#,
            "member 0",
        ),
    ];
    for (name, text, expected) in cases {
        let path = write(name, text);
        let path = arg(&path);
        // A pursuers' mixture whose member is the evader's policy.
        let option = if name == "member-side.json" {
            "--policy"
        } else {
            "--evader-policy"
        };
        let o = skfacl(&[
            "evaluate", "--preset", "duel", option, path, "--starts", "1",
        ]);
        assert_clean_failure(&o, expected);
        assert!(stderr(&o).contains(name), "{name}: {}", stderr(&o));
    }
}
