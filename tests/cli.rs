//! The `skfacl` binary: `reproduce --quick`, `simulate --json`, `train`, `rules`,
//! `scenario`, bad input, work beyond the limits and a closed standard output.

use crate::binary::{
    arg, assert_clean_failure, assert_success, json, json_file, skfacl, skfacl_into_closed_pipe,
    stderr, stdout, words,
};
use serde_json::Value;
use std::path::Path;

#[test]
fn reproduce_quick_writes_the_summary_and_every_figure() {
    let dir = tempfile::tempdir().expect("temp dir");
    let out = dir.path().join("results");
    let o = skfacl!("reproduce --quick --episodes 40 --out {}", arg(&out));
    assert_success(&o);
    let summary = json_file(&out.join("summary.json"));
    let files = summary["files"].as_array().expect("files list");
    for f in files {
        let f = f.as_str().expect("string");
        assert!(out.join(f).is_file(), "listed file {f} is missing");
    }
    for fig in [
        "fig09_case1_kc_dv0",
        "fig15_learning_curves_paper",
        "fig17_dv_sweep",
    ] {
        for ext in ["svg", "png"] {
            let path = out.join("figures").join(format!("{fig}.{ext}"));
            assert!(path.is_file(), "{} missing", path.display());
        }
    }
    let md = std::fs::read_to_string(out.join("summary.md")).expect("summary.md");
    assert!(md.contains("| Case 1, KC, no error: min distance P0 | Fig. 9d | 12.4 |"));
    assert!(
        summary["comparison"]
            .as_array()
            .is_some_and(|c| c.len() >= 8)
    );
    // No temporary file is left behind.
    let leftovers: Vec<_> = walk(&out)
        .into_iter()
        .filter(|p| {
            Path::new(p)
                .file_name()
                .is_some_and(|n| n.to_string_lossy().contains("tmp"))
        })
        .collect();
    assert!(leftovers.is_empty(), "{leftovers:?}");
}

fn walk(dir: &Path) -> Vec<String> {
    let mut out = Vec::new();
    for entry in std::fs::read_dir(dir).expect("readable").flatten() {
        let p = entry.path();
        if p.is_dir() {
            out.extend(walk(&p));
        } else {
            out.push(p.display().to_string());
        }
    }
    out
}

#[test]
fn simulate_json_reports_every_pursuer() {
    let v = json(&skfacl!("simulate --preset case2 --method kc --json"));
    let pursuers = v["pursuers"].as_array().expect("pursuers array");
    assert_eq!(pursuers.len(), 2);
    for p in pursuers {
        let sampled = p["min_distance"].as_f64().expect("number");
        let exact = p["min_distance_exact"].as_f64().expect("number");
        assert!(exact <= sampled);
        assert!(p["time_of_min"].as_f64().is_some());
        assert!(p.get("captured_at").is_some());
    }
}

#[test]
fn simulate_agrees_with_the_dv_flags() {
    // --dv 0 on Case 2 is Case 1's error-free setting (same start).
    let a = json(&skfacl!("simulate --preset case1 --method kc --json"));
    let b = json(&skfacl!(
        "simulate --preset case2 --method kc --dv 0 --json"
    ));
    assert_eq!(a["pursuers"], b["pursuers"]);
}

#[test]
fn train_saves_a_policy_that_simulate_and_rules_read() {
    let dir = tempfile::tempdir().expect("temp dir");
    let policy = dir.path().join("policy.json");
    let curve = dir.path().join("curve.csv");
    let v = json(&skfacl!(
        "train --preset case2 --episodes 30 --eval-every 10 --save {} --curve {} --json",
        arg(&policy),
        arg(&curve)
    ));
    let evals = v["evaluations"].as_array().expect("evaluations");
    let episodes: Vec<u64> = evals.iter().filter_map(|e| e["episode"].as_u64()).collect();
    assert_eq!(episodes, [0, 10, 20, 30]);
    // Case 2 has no capture distance: every episode runs its 200 s horizon at dt = 1 s.
    assert_eq!(v["steps"].as_u64(), Some(30 * 200));
    assert!(
        evals[0]["pursuers"][1]["min_distance_exact"]
            .as_f64()
            .is_some()
    );
    let csv = std::fs::read_to_string(&curve).expect("curve");
    assert_eq!(csv.lines().count(), 31);
    // The guard is on by default: reference, checks at 30 (the end), no mixed check
    // on a deterministic scenario whose two pursuers come from one check.
    let from = v["guard"]["deployed_from"].as_array().expect("guard");
    assert_eq!(from.len(), 2);
    assert!(v["guard"]["validation_episodes"].as_u64() >= Some(2 * 100));

    let s = json(&skfacl!(
        "simulate --preset case2 --policy {} --json",
        arg(&policy)
    ));
    // The saved policy, evaluated greedily, gives the training run's final evaluation.
    assert_eq!(s["pursuers"], v["pursuers"]);

    let rules = skfacl!("rules --policy {}", arg(&policy));
    assert_success(&rules);
    let text = stdout(&rules);
    // The inputs in their own units, from the default configuration's features
    // (distance offset 1000, scale 100; the line-of-sight angle; rate scale 0.2).
    assert!(
        text.contains("#   distance: d = 1000 + 100·s1, the pursuer's distance to the evader; sets centred at 0, 1000, 2000"),
        "{text}"
    );
    assert!(text.contains("#   angle: β − θE = 180°·s2"), "{text}");
    assert!(text.contains("#   angle rate: Δ = 0.2 rad·s3"), "{text}");
    assert!(
        text.contains("rule  0: IF d near 0 AND β − θE near -180° AND Δ ≤ -0.2 rad THEN"),
        "{text}"
    );
    assert!(text.contains("IF d ≥ 2000 AND β − θE near 180° AND Δ ≥ 0.2 rad THEN"));
    assert!(!text.contains("negative far"), "{text}");
    // Two pursuers, 27 rules each, the inputs explained once.
    assert_eq!(text.matches("## P").count(), 2);
    assert_eq!(text.lines().filter(|l| l.starts_with("rule ")).count(), 54);
    assert_eq!(text.matches("# inputs").count(), 1);
}

#[test]
fn scenario_file_errors_keep_their_snippet_and_name_the_option() {
    let dir = tempfile::tempdir().expect("temp dir");
    let template = stdout(&skfacl(&["scenario", "--preset", "case2"]));
    let file = |name: &str, text: &str| {
        let path = dir.path().join(name);
        std::fs::write(&path, text).expect("write");
        path.to_str().expect("utf-8").to_owned()
    };
    // A TOML error: the snippet (the line, a caret under the value) on its own lines.
    let bad = file("bad.toml", "dt = [oops\n");
    let o = skfacl(&["simulate", "--scenario", &bad]);
    assert_clean_failure(&o, "bad.toml");
    let err = stderr(&o);
    assert!(
        err.starts_with(&format!("error: --scenario {bad}: ")),
        "{err}"
    );
    assert!(
        err.lines()
            .any(|l| l.trim_start().starts_with("1 | dt = [oops")),
        "{err}"
    );
    assert!(err.lines().any(|l| l.trim_end().ends_with('^')), "{err}");
    assert!(!err.contains(" | | "), "folded onto one line: {err}");
    // A position of three numbers says what it expects.
    let three = file(
        "three.toml",
        &template.replacen(
            "position = [2500.0, -1500.0]",
            "position = [2500.0, -1500.0, 7.0]",
            1,
        ),
    );
    let o = skfacl(&["simulate", "--scenario", &three]);
    assert_clean_failure(&o, "position: expected 2 numbers [x, y], got 3");
    assert!(!stderr(&o).contains("matrix array"), "{}", stderr(&o));
    // A bad value in the file names the file, the field and the value.
    let slow = file(
        "slow.toml",
        &template.replacen("speed = 50.0", "speed = -2.0", 1),
    );
    let o = skfacl(&["simulate", "--scenario", &slow]);
    assert_eq!(
        stderr(&o).trim_end(),
        format!("error: --scenario {slow}: evader.speed = -2: must be positive")
    );
    // The file's own value is blamed on the file, whatever else the options set.
    let o = skfacl(&["simulate", "--scenario", &slow, "--dv", "0.1"]);
    assert_eq!(
        stderr(&o).trim_end(),
        format!("error: --scenario {slow}: evader.speed = -2: must be positive")
    );
    // A bad override names its option, not the file.
    let o = skfacl(&["simulate", "--preset", "case2", "--dv", "2"]);
    assert_eq!(
        stderr(&o).trim_end(),
        "error: --dv 2: delta_v.fraction = 2: must lie in [0, 1)"
    );
    let o = skfacl(&["simulate", "--preset", "case2", "--dt=-1"]);
    assert_eq!(
        stderr(&o).trim_end(),
        "error: --dt -1: dt = -1: must be positive"
    );
    // The step limit names --dt when it is given, the file otherwise.
    let long = file(
        "long.toml",
        &template.replacen("horizon = 200.0", "horizon = 2e7", 1),
    );
    let o = skfacl(&["simulate", "--scenario", &long]);
    assert_clean_failure(&o, &format!("--scenario {long}: horizon = 20000000 s"));
    assert_clean_failure(&o, "the limit is 1e7");
    let o = skfacl(&["simulate", "--scenario", &long, "--dt", "10"]);
    assert!(o.status.success(), "2e6 steps are allowed: {}", stderr(&o));
    let o = skfacl(&["simulate", "--scenario", &long, "--dt", "0.5"]);
    assert_clean_failure(&o, "error: --dt 0.5: horizon = 20000000 s at dt = 0.5 s");
}

#[test]
fn dv_readings_take_either_spelling_on_the_command_line_and_in_files() {
    let dir = tempfile::tempdir().expect("temp dir");
    let run = |args: &[&str]| {
        let o = skfacl(args);
        assert!(o.status.success(), "{args:?}: {}", stderr(&o));
        let v: Value = serde_json::from_str(&stdout(&o)).expect("json");
        v["pursuers"].clone()
    };
    let base = ["simulate", "--preset", "case2", "--method", "kc", "--json"];
    let kebab = run(&[&base[..], &["--dv-reading", "estimate-own"]].concat());
    let snake = run(&[&base[..], &["--dv-reading", "estimate_own"]].concat());
    assert_eq!(kebab, snake);
    let actuation = run(&base);
    assert_ne!(kebab, actuation, "the reading changes the chase");
    // The same reading written both ways in a scenario file.
    let template = stdout(&skfacl(&["scenario", "--preset", "case2"]));
    for spelling in ["estimate_own", "estimate-own"] {
        let path = dir.path().join(format!("{spelling}.toml"));
        std::fs::write(
            &path,
            template.replacen(
                "reading = \"actuation\"",
                &format!("reading = \"{spelling}\""),
                1,
            ),
        )
        .expect("write");
        let from_file = run(&words(
            "simulate --scenario {} --method kc --json",
            &[arg(&path)],
        ));
        assert_eq!(from_file, kebab, "{spelling}");
    }
}

#[test]
fn train_without_the_guard_deploys_the_policy_as_trained() {
    let run = |guard: &str| -> Value {
        json(&skfacl!(&format!(
            "train --preset case3 --episodes 40 --json {guard}"
        )))
    };
    let plain = run("--no-guard");
    assert_eq!(plain["guard"], Value::Null);
    let guarded = run("--guard-every 10 --guard-episodes 1");
    // Training is the same; what is deployed is no worse than the guide on
    // validation, pursuer by pursuer.
    assert_eq!(plain["steps"], guarded["steps"]);
    let g = &guarded["guard"];
    for i in 0..2 {
        let deployed = g["deployed"][i][0].as_f64().expect("deployed");
        let reference = g["reference"][i][0].as_f64().expect("reference");
        assert!(deployed <= reference, "{g}");
    }
    assert!(g["validation_episodes"].as_u64() >= Some(5));
}

#[test]
fn turning_commands_write_their_tables() {
    let dir = tempfile::tempdir().expect("temp dir");
    let path = |name: &str| dir.path().join(name).to_str().expect("utf-8").to_owned();
    let (diagnose, tune, report) = (path("diagnose"), path("tune"), path("report"));
    let o = skfacl!(
        "turning --diagnose --episodes 20 --seeds 1 --quiet --out {}",
        &diagnose
    );
    assert_success(&o);
    let md = std::fs::read_to_string(dir.path().join("diagnose/turning_diagnosis.md")).expect("md");
    assert!(
        md.contains("| Case 3, two scripted turns | knowledge control | 616.4 (616.1) |"),
        "{md}"
    );
    let o = skfacl!(
        "turning --tune --episodes 40 --trials 1 --seeds 1 --held-out 2 --quiet --out {}",
        &tune
    );
    assert_success(&o);
    let results = json_file(&dir.path().join("tune/turning_tune.json"));
    // Four candidates (paper, default, the other objective variant, one draw) for
    // three methods.
    assert_eq!(results.as_array().map(Vec::len), Some(3 * 4));
    let tuned = path("tune/turning_tune.json");
    let o = skfacl!(
        "turning --episodes 40 --seeds 1 --held-out 3 --tuned {} --quiet --out {}",
        &tuned,
        &report
    );
    assert_success(&o);
    let md = std::fs::read_to_string(dir.path().join("report/turning.md")).expect("md");
    for row in [
        "| knowledge control |",
        "| SK-FACL, guarded |",
        "| FACL, absolute base |",
    ] {
        assert!(md.contains(row), "{row} missing in {md}");
    }
    assert_clean_failure(
        &skfacl!(
            "turning --tuned {} --out {}",
            &path("missing.json"),
            &report
        ),
        "--tuned",
    );
}

#[test]
fn scenario_template_round_trips_through_simulate() {
    let dir = tempfile::tempdir().expect("temp dir");
    let file = dir.path().join("case2.toml");
    assert_success(&skfacl!("scenario --preset case2 --out {}", arg(&file)));
    let a = json(&skfacl!(
        "simulate --scenario {} --method kc --json",
        arg(&file)
    ));
    let b = json(&skfacl!("simulate --preset case2 --method kc --json"));
    assert_eq!(a["pursuers"], b["pursuers"]);
}

#[test]
fn bad_input_fails_cleanly() {
    let dir = tempfile::tempdir().expect("temp dir");
    let file = |name: &str, text: &str| {
        let path = dir.path().join(name);
        std::fs::write(&path, text).expect("write");
        path
    };
    assert_clean_failure(&skfacl(&["simulate", "--preset", "case9"]), "case9");
    let template = stdout(&skfacl(&["scenario", "--preset", "case2"]));
    for (path, needle) in [
        (file("bad.toml", "dt = [oops"), "bad.toml"),
        (
            file(
                "invalid.toml",
                &template.replacen("dt = 1.0", "dt = -1.0", 1),
            ),
            "dt",
        ),
    ] {
        assert_clean_failure(&skfacl!("simulate --scenario {}", arg(&path)), needle);
    }
    for (line, needle) in [
        ("simulate --preset case2 --dv 1.5", "1.5"),
        ("simulate --preset case2 --dt nan", "dt"),
        ("train --episodes 0", "episodes"),
        ("rules --policy /nonexistent/policy.json", "policy.json"),
    ] {
        assert_clean_failure(&skfacl!(line), needle);
    }
    let garbage = file(
        "garbage.json",
        "{\"format\": \"something-else\", \"version\": 7}",
    );
    assert_clean_failure(
        &skfacl!("rules --policy {}", arg(&garbage)),
        "something-else",
    );
    // An output directory that cannot be created.
    let out = file("file", "not a directory").join("results");
    assert_clean_failure(
        &skfacl!("reproduce --quick --episodes 2 --out {}", arg(&out)),
        "file",
    );
}

#[test]
fn a_closed_stdout_ends_every_command_quietly_with_status_0() {
    let dir = tempfile::tempdir().expect("temp dir");
    let policy = dir.path().join("policy.json");
    let policy = arg(&policy);
    assert_success(&skfacl!(
        "train --preset case2 --episodes 3 --save {}",
        policy
    ));
    let mut commands: Vec<Vec<&str>> = vec![
        vec!["rules", "--policy", policy],
        vec!["scenario", "--preset", "case2"],
        vec!["simulate", "--preset", "case2", "--json"],
        vec!["simulate", "--preset", "case2", "--method", "kc"],
        vec!["train", "--preset", "case2", "--episodes", "3", "--json"],
        vec!["train", "--preset", "case2", "--episodes", "3"],
        vec!["jobs", "reproduce", "--quick"],
    ];
    // The trajectory written to standard output itself (what `--trajectory
    // /dev/stdout` names; /proc/self/fd/1 is the same pipe, and a regression could
    // not rename a file over it).
    if cfg!(target_os = "linux") {
        commands.push(words(
            "simulate --preset case2 --method kc --trajectory /proc/self/fd/1",
            &[],
        ));
    }
    for args in commands {
        let o = skfacl_into_closed_pipe(&args);
        assert_eq!(o.status.code(), Some(0), "{args:?}: {}", stderr(&o));
        // Nothing but the warnings the flags call for (an untrained learner).
        let err = stderr(&o);
        assert!(
            err.lines().all(|l| l.starts_with("warning: ")),
            "{args:?} wrote to stderr: {err}"
        );
    }
}

#[test]
fn work_beyond_the_limits_is_refused_before_it_starts() {
    let dir = tempfile::tempdir().expect("temp dir");
    let out = dir.path().join("results");
    let out = arg(&out);
    // 2 * 10^11 steps per episode: ran without end and grew past 1.4 GB.
    let o = skfacl(&["simulate", "--preset", "case2", "--dt", "1e-9"]);
    assert_clean_failure(&o, "--dt");
    assert_clean_failure(&o, "1e7");
    // Aborted on a failed allocation.
    let huge = dir.path().join("huge.toml");
    let template = stdout(&skfacl(&["scenario", "--preset", "case2"]));
    assert!(template.contains("horizon = 200.0"), "{template}");
    std::fs::write(
        &huge,
        template.replacen("horizon = 200.0", "horizon = 1e12", 1),
    )
    .expect("write");
    let huge = arg(&huge);
    for args in [
        vec!["simulate", "--scenario", huge],
        vec!["train", "--scenario", huge, "--episodes", "1"],
    ] {
        let o = skfacl(&args);
        assert_clean_failure(&o, "horizon");
        assert_clean_failure(&o, "huge.toml");
    }
    // Panicked in the allocator; a value beyond u64 and one that does not parse.
    for episodes in ["1000000000000000", "18446744073709551616", "1e15"] {
        assert_clean_failure(
            &skfacl(&["train", "--preset", "case2", "--episodes", episodes]),
            "--episodes",
        );
    }
    // 6 * 10^9 training steps are allowed; evaluating after every episode doubles them.
    assert_clean_failure(
        &skfacl!("train --preset case2 --episodes 3000000 --eval-every 1 --dt 0.1"),
        "--eval-every",
    );
    // 10^7 steps per episode is allowed, but not 3 GiB of its trajectory as CSV.
    assert_clean_failure(
        &skfacl!(
            "simulate --preset case2 --dt 2e-5 --trajectory {}",
            arg(&dir.path().join("t.csv"))
        ),
        "--trajectory",
    );
    for (line, needle) in [
        ("reproduce --episodes 100000000 --out {}", "--episodes"),
        ("study --checkpoints 1,100000000 --out {}", "--checkpoints"),
        ("tune --trials 18446744073709551615 --out {}", "--trials"),
        (
            "tune --ablation --episodes 1000000000 --out {}",
            "--episodes",
        ),
        (
            "claims --long-episodes 200000000 --out {}",
            "--long-episodes",
        ),
        (
            "claims --held-out 18446744073709551615 --out {}",
            "--held-out",
        ),
        (
            "collect study --checkpoints 1,100000000 --out {}",
            "--checkpoints",
        ),
        ("turning --episodes 100000000 --out {}", "--episodes"),
        ("turning --tune --trials 10000 --out {}", "--trials"),
    ] {
        assert_clean_failure(&skfacl!(line, out), needle);
    }
    assert_clean_failure(
        &skfacl!("jobs tune --trials 18446744073709551615"),
        "--trials",
    );
    // Refused before anything was written.
    assert!(!Path::new(out).exists());
}

#[test]
fn conflicting_flags_are_errors() {
    let dir = tempfile::tempdir().expect("temp dir");
    let policy = dir.path().join("policy.json");
    let policy = arg(&policy);
    assert_success(&skfacl(&["train", "--episodes", "2", "--save", policy]));
    // The policy defines method, guide, base and configuration.
    for flag in [
        ["--method", "kc"],
        ["--config", "paper"],
        ["--guide", "pn"],
        ["--facl-base", "abs"],
    ] {
        let o = skfacl(&["simulate", "--policy", policy, flag[0], flag[1]]);
        assert_clean_failure(&o, "--policy");
        assert_clean_failure(&o, flag[0]);
    }
    // A flag the method does not use.
    for command in [&["simulate"][..], &["train", "--episodes", "1"]] {
        let with = |flags: &[&'static str]| [command, flags].concat();
        let o = skfacl(&with(&["--method", "facl", "--guide", "pn"]));
        assert_clean_failure(&o, "--guide: pure FACL");
        let o = skfacl(&with(&["--method", "sk-facl", "--facl-base", "abs"]));
        assert_clean_failure(&o, "--facl-base: only pure FACL");
    }
    // Pure FACL's label names no guide law.
    let o = skfacl(&["simulate", "--method", "facl", "--facl-base", "abs"]);
    assert_success(&o);
    assert!(
        stdout(&o).starts_with("case2, facl-abs\n"),
        "{}",
        stdout(&o)
    );
    assert!(!stdout(&o).contains("apollonius"), "{}", stdout(&o));
    let v = json(&skfacl(&["simulate", "--method", "facl", "--json"]));
    assert_eq!(v["method"], "facl-los");
    assert!(v["guide"].is_null(), "{v}");
}

#[test]
fn an_untrained_learner_is_warned_about_on_stderr() {
    let kc = skfacl!("simulate --preset case2 --method kc --json");
    assert_success(&kc);
    assert_eq!(
        stderr(&kc),
        "",
        "knowledge control learns nothing to warn about"
    );
    let sk = skfacl(&["simulate", "--preset", "case2", "--json"]);
    assert_success(&sk);
    let warning = stderr(&sk);
    assert_eq!(warning.lines().count(), 1, "{warning}");
    assert!(warning.starts_with("warning: "), "{warning}");
    assert!(warning.contains("untrained"), "{warning}");
    assert!(warning.contains("knowledge control"), "{warning}");
    // What the warning says: the untrained SK-FACL is knowledge control.
    assert_eq!(json(&kc)["pursuers"], json(&sk)["pursuers"]);
    let facl = skfacl(&["simulate", "--preset", "case2", "--method", "facl"]);
    assert_success(&facl);
    assert!(stderr(&facl).contains("untrained"), "{}", stderr(&facl));
    assert!(stderr(&facl).contains("base law"), "{}", stderr(&facl));
}

#[test]
fn output_paths_are_checked_before_any_work() {
    let dir = tempfile::tempdir().expect("temp dir");
    let start = std::time::Instant::now();
    let o = skfacl!("train --save /nonexistent/dir/p.json --episodes 1000000");
    assert!(
        start.elapsed().as_secs_f64() < 1.0,
        "trained before failing"
    );
    assert_clean_failure(&o, "--save /nonexistent/dir/p.json");
    assert!(!stderr(&o).contains(".tmp"), "{}", stderr(&o));
    assert_eq!(stderr(&o).lines().count(), 1, "{}", stderr(&o));
    let missing = "/nonexistent/dir/out.csv";
    for (line, option) in [
        ("train --episodes 1000000 --curve {}", "--curve"),
        ("simulate --method kc --trajectory {}", "--trajectory"),
        ("scenario --out {}", "--out"),
    ] {
        let o = skfacl!(line, missing);
        assert_clean_failure(&o, option);
        assert_clean_failure(&o, missing);
    }
    // A folder under a file cannot be created.
    let blocker = dir.path().join("file");
    std::fs::write(&blocker, "not a directory").expect("write");
    let out = blocker.join("results");
    let out = arg(&out);
    for command in ["reproduce", "study", "tune", "claims", "turning"] {
        let start = std::time::Instant::now();
        let o = skfacl(&[command, "--out", out]);
        assert!(
            start.elapsed().as_secs_f64() < 1.0,
            "{command} worked first"
        );
        assert_clean_failure(&o, "--out");
        assert_clean_failure(&o, out);
    }
}

#[test]
fn written_files_are_reported_on_stderr() {
    let dir = tempfile::tempdir().expect("temp dir");
    let path = |name: &str| dir.path().join(name).to_str().expect("utf-8").to_owned();
    let (policy, curve, trajectory, toml) = (
        path("p.json"),
        path("curve.csv"),
        path("t.csv"),
        path("s.toml"),
    );
    let o = skfacl!("train --episodes 3 --save {} --curve {}", &policy, &curve);
    assert_success(&o);
    assert_eq!(stderr(&o), format!("wrote {curve}\nwrote {policy}\n"));
    let o = skfacl(&["simulate", "--policy", &policy, "--trajectory", &trajectory]);
    assert_success(&o);
    assert_eq!(stderr(&o), format!("wrote {trajectory}\n"));
    let o = skfacl(&["scenario", "--out", &toml]);
    assert_success(&o);
    assert_eq!(stderr(&o), format!("wrote {toml}\n"));
    assert_eq!(stdout(&o), "");
    let out = path("results");
    let o = skfacl!("reproduce --quick --episodes 2 --quiet --out {}", &out);
    assert_success(&o);
    assert_eq!(stderr(&o), format!("wrote {out}\n"));
    // Written files are reported, never temporary ones.
    for name in ["p.json", "curve.csv", "t.csv", "s.toml"] {
        assert!(dir.path().join(name).is_file(), "{name} missing");
    }
}
