//! Sweeps that are interrupted, resumed, split into jobs and collected: each way
//! gives the bytes of an uninterrupted in-process run.

use crate::binary::{
    BIN, arg, assert_clean_failure, assert_success, skfacl, stderr, stdout, words,
};
use std::collections::BTreeMap;
use std::io::Write as _;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

/// Every file under `dir` but the per-run results (`runs/`), by relative path.
fn outputs(dir: &Path) -> BTreeMap<PathBuf, Vec<u8>> {
    fn walk(root: &Path, dir: &Path, out: &mut BTreeMap<PathBuf, Vec<u8>>) {
        for entry in std::fs::read_dir(dir).expect("readable folder").flatten() {
            let path = entry.path();
            let relative = path.strip_prefix(root).expect("under root").to_owned();
            if relative.starts_with("runs") {
                continue;
            }
            if path.is_dir() {
                walk(root, &path, out);
            } else {
                out.insert(relative, std::fs::read(&path).expect("readable file"));
            }
        }
    }
    let mut out = BTreeMap::new();
    walk(dir, dir, &mut out);
    out
}

/// Asserts that `a` and `b` hold the same files with the same bytes.
fn assert_same_outputs(a: &Path, b: &Path) {
    let (a, b) = (outputs(a), outputs(b));
    assert!(!a.is_empty(), "no outputs");
    assert_eq!(a.keys().collect::<Vec<_>>(), b.keys().collect::<Vec<_>>());
    for (name, bytes) in &a {
        assert!(bytes == &b[name], "{} differs", name.display());
    }
}

fn run_results(dir: &Path) -> Vec<PathBuf> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(dir.join("runs"))
        .map(|d| {
            d.flatten()
                .map(|e| e.path())
                .filter(|p| {
                    p.extension().is_some_and(|x| x == "json")
                        && !p
                            .file_name()
                            .is_some_and(|n| n.to_string_lossy().starts_with('.'))
                })
                .collect()
        })
        .unwrap_or_default();
    files.sort();
    files
}

/// Small versions of the sweeps but `reproduce` (whose own tests below kill it and
/// run it through xargs): the options after the command name.
fn small_sweeps() -> Vec<Vec<&'static str>> {
    [
        "study --checkpoints 4,6 --seeds 1",
        "tune --trials 1 --episodes 20 --seeds 2",
        "tune --ablation --episodes 10 --seeds 1",
        "claims --seeds 1 --episodes 20 --long-episodes 40 --eval-every 10 --held-out 2",
    ]
    .into_iter()
    .map(|line| words(line, &[]))
    .collect()
}

/// Each of the [`small_sweeps`] with two output folders of its own under `dir`,
/// `{a}{k}` and `{b}{k}` for the `k`-th sweep.
fn small_sweeps_into(dir: &Path, [a, b]: [&str; 2]) -> Vec<(Vec<&'static str>, [PathBuf; 2])> {
    small_sweeps()
        .into_iter()
        .enumerate()
        .map(|(k, sweep)| {
            let folders = [a, b].map(|name| dir.join(format!("{name}{k}")));
            (sweep, folders)
        })
        .collect()
}

/// The arguments of `sweep` with `extra` options, run quietly into `out`.
fn with_out<'a>(sweep: &[&'a str], extra: &[&'a str], out: &'a Path) -> Vec<&'a str> {
    let mut args = sweep.to_vec();
    args.extend_from_slice(extra);
    args.extend_from_slice(&["--quiet", "--out", arg(out)]);
    args
}

/// Runs `sweep` with `extra` options quietly into `out` and asserts that it succeeded.
fn run_sweep(sweep: &[&str], extra: &[&str], out: &Path) {
    let o = skfacl(&with_out(sweep, extra, out));
    assert!(o.status.success(), "{sweep:?}: {}", stderr(&o));
}

#[test]
fn a_resumed_sweep_writes_the_bytes_of_an_uninterrupted_one() {
    let dir = tempfile::tempdir().expect("temp dir");
    for (sweep, [whole, resumed]) in small_sweeps_into(dir.path(), ["whole", "resumed"]) {
        let sweep = &sweep;
        for out in [&whole, &resumed] {
            run_sweep(sweep, &[], out);
        }
        // Lose every other run's result and every summary, as a run killed before
        // them would.
        let results = run_results(&resumed);
        assert!(results.len() >= 4, "{sweep:?}: {results:?}");
        for path in results.iter().step_by(2) {
            std::fs::remove_file(path).expect("remove");
        }
        for (name, _) in outputs(&resumed) {
            std::fs::remove_file(resumed.join(name)).expect("remove");
        }
        run_sweep(sweep, &["--resume"], &resumed);
        assert_eq!(run_results(&resumed), results, "{sweep:?}");
        assert_same_outputs(&whole, &resumed);
    }
}

#[test]
fn a_result_of_another_configuration_or_format_is_an_error_not_reused() {
    let dir = tempfile::tempdir().expect("temp dir");
    let out = dir.path().join("study");
    run_sweep(
        &["study", "--checkpoints", "4,6", "--seeds", "1"],
        &[],
        &out,
    );
    let other = ["study", "--checkpoints", "4,8", "--seeds", "1"];
    let o = skfacl(&with_out(&other, &["--resume"], &out));
    assert_clean_failure(&o, "job.spec.plan.training.episodes is 6 there, 8 now");
    // Without --resume the runs are simply run again.
    run_sweep(&other, &[], &out);
    // A file of another results version, and one cut short.
    let path = out.join("runs/eq25-kc.json");
    let text = std::fs::read_to_string(&path).expect("result");
    std::fs::write(&path, text.replacen("\"version\":1,", "\"version\":99,", 1)).expect("write");
    let o = skfacl(&with_out(&other, &["--resume"], &out));
    assert_clean_failure(&o, "results format version 99");
    std::fs::write(&path, &text[..text.len() / 2]).expect("write");
    let o = skfacl(&with_out(&other, &["--resume"], &out));
    assert_clean_failure(&o, "eq25-kc.json");
    assert_clean_failure(&o, "not JSON");
}

#[test]
fn a_sweep_killed_with_sigkill_resumes_to_the_same_bytes() {
    let dir = tempfile::tempdir().expect("temp dir");
    let whole = dir.path().join("whole");
    let killed = dir.path().join("killed");
    let sweep = ["reproduce", "--quick", "--episodes", "100"];
    run_sweep(&sweep, &[], &whole);
    // One thread, killed once a few runs are done: mid-way through the sweep.
    let mut child = Command::new(BIN)
        .args(with_out(&sweep, &["--threads", "1"], &killed))
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .expect("the binary starts");
    let start = Instant::now();
    while run_results(&killed).len() < 3 {
        assert!(start.elapsed() < Duration::from_secs(60), "no results");
        std::thread::sleep(Duration::from_millis(2));
    }
    child.kill().expect("SIGKILL");
    child.wait().expect("reaped");
    let done = run_results(&killed).len();
    assert!(
        !killed.join("summary.json").exists(),
        "the sweep finished before it was killed ({done} runs)"
    );
    run_sweep(&sweep, &["--resume"], &killed);
    assert_same_outputs(&whole, &killed);
}

/// `sh -c script` with the binary's folder first on PATH, as a user would run it.
fn shell(script: &str, dir: &Path) -> std::process::Output {
    let bin_dir = Path::new(BIN).parent().expect("binary folder");
    let path = std::env::var_os("PATH").unwrap_or_default();
    let mut paths = vec![bin_dir.to_owned()];
    paths.extend(std::env::split_paths(&path));
    Command::new("sh")
        .arg("-c")
        .arg(script)
        .current_dir(dir)
        .env("PATH", std::env::join_paths(paths).expect("PATH"))
        .output()
        .expect("sh runs")
}

#[test]
fn jobs_run_by_xargs_give_the_bytes_of_the_in_process_run() {
    let dir = tempfile::tempdir().expect("temp dir");
    run_sweep(
        &["reproduce", "--quick", "--episodes", "40"],
        &[],
        &dir.path().join("in-process"),
    );
    // The commands of docs/reproduction.md, "Running a sweep elsewhere".
    let o = shell(
        "skfacl jobs reproduce --quick --episodes 40 > jobs.jsonl && \
         xargs -d '\\n' -n 1 -P 2 sh -c 'printf \"%s\\n\" \"$1\" | skfacl run-job --quiet --out results' sh < jobs.jsonl && \
         skfacl collect reproduce --quick --episodes 40 --out results",
        dir.path(),
    );
    assert_success(&o);
    let lines = std::fs::read_to_string(dir.path().join("jobs.jsonl")).expect("jobs");
    assert_eq!(
        run_results(&dir.path().join("results")).len(),
        lines.lines().count()
    );
    assert_same_outputs(&dir.path().join("in-process"), &dir.path().join("results"));
}

#[test]
fn the_jobs_of_every_sweep_run_anywhere_and_collect_to_the_same_bytes() {
    let dir = tempfile::tempdir().expect("temp dir");
    for (sweep, [here, there]) in small_sweeps_into(dir.path(), ["here", "there"]) {
        let sweep = &sweep;
        run_sweep(sweep, &[], &here);
        let mut args = vec!["jobs"];
        args.extend_from_slice(sweep);
        let jobs = skfacl(&args);
        assert!(jobs.status.success(), "{sweep:?}: {}", stderr(&jobs));
        // Every line at once into one run-job (jobs run in any grouping).
        let o = run_job(&jobs.stdout, &there, &[]);
        assert!(o.status.success(), "{sweep:?}: {}", stderr(&o));
        assert_eq!(stdout(&o).lines().count(), stdout(&jobs).lines().count());
        let mut args = vec!["collect"];
        args.extend_from_slice(sweep);
        args.extend_from_slice(&["--out", arg(&there)]);
        let o = skfacl(&args);
        assert!(o.status.success(), "{sweep:?}: {}", stderr(&o));
        assert_same_outputs(&here, &there);
    }
}

fn run_job(stdin: &[u8], out: &Path, extra: &[&str]) -> std::process::Output {
    let mut child = Command::new(BIN)
        .args(["run-job", "--quiet", "--out", arg(out)])
        .args(extra)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("run-job starts");
    child
        .stdin
        .take()
        .expect("stdin")
        .write_all(stdin)
        .expect("write");
    child.wait_with_output().expect("run-job ends")
}

#[test]
fn bad_job_lines_and_missing_results_are_clear_errors() {
    let dir = tempfile::tempdir().expect("temp dir");
    let out = dir.path().join("results");
    assert_clean_failure(&run_job(b"", &out, &[]), "no job on standard input");
    assert_clean_failure(
        &run_job(b"{\"sweep\": \"reproduce\"}\n", &out, &[]),
        "line 1",
    );
    assert_clean_failure(&run_job(b"\nnot json\n", &out, &[]), "line 2");
    let jobs = skfacl(&["jobs", "study", "--checkpoints", "2", "--seeds", "1"]);
    assert_success(&jobs);
    let first = stdout(&jobs)
        .lines()
        .nth(1)
        .expect("a learning job")
        .to_owned();
    // A line asking for more than the limits allow is refused before it runs.
    let huge = first.replacen("\"episodes\":2,", "\"episodes\":100000000000,", 1);
    assert_ne!(huge, first);
    let start = Instant::now();
    assert_clean_failure(&run_job(huge.as_bytes(), &out, &[]), "1e10");
    assert!(start.elapsed() < Duration::from_secs(1));
    // A line of another version (or of none) is refused before it runs, naming both
    // versions; nothing is written for it.
    let version = env!("CARGO_PKG_VERSION");
    let tag = format!("{{\"skfacl\":\"{version}\",");
    assert!(first.starts_with(&tag), "{first}");
    let older = first.replacen(&tag, "{\"skfacl\":\"0.0.1\",", 1);
    let o = run_job(older.as_bytes(), &out, &[]);
    assert_clean_failure(&o, "a job of skfacl \"0.0.1\"");
    assert_clean_failure(&o, &format!("this is skfacl {version}"));
    let unversioned = first.replacen(&tag, "{", 1);
    assert_clean_failure(
        &run_job(unversioned.as_bytes(), &out, &[]),
        "no field \"skfacl\"",
    );
    assert!(run_results(&out).is_empty());
    // One job ran, the others did not: collect names what is missing.
    let o = run_job(first.as_bytes(), &out, &[]);
    assert_success(&o);
    assert!(stdout(&o).starts_with("eq25-corrected-exp-bonus-every-step-sk-facl-s0 in "));
    let again = run_job(first.as_bytes(), &out, &["--resume"]);
    assert!(stdout(&again).contains("kept"), "{}", stdout(&again));
    let o = skfacl!(
        "collect study --checkpoints 2 --seeds 1 --out {}",
        arg(&out)
    );
    assert_clean_failure(&o, "24 of 25 runs have no result");
    assert_clean_failure(&o, "eq25-kc");
}

#[test]
fn the_committed_results_read_back_typed_and_write_the_same_bytes() {
    use skfacl::harness::{claims::Claims, reproduce::Reproduction, tune::TuneResult};
    macro_rules! round_trip {
        ($type:ty, $name:literal) => {{
            let path = Path::new(env!("CARGO_MANIFEST_DIR"))
                .join("docs/data")
                .join($name);
            let bytes = std::fs::read(&path).expect("committed result");
            let value: $type = serde_json::from_slice(&bytes).expect("typed");
            let again = serde_json::to_vec_pretty(&value).expect("serialises");
            assert!(
                again == bytes,
                "{} does not write back the same bytes",
                $name
            );
        }};
    }
    round_trip!(Reproduction, "summary.json");
    round_trip!(Vec<TuneResult>, "tune.json");
    round_trip!(Vec<(String, TuneResult)>, "ablation.json");
    round_trip!(Claims, "claims.json");
}
