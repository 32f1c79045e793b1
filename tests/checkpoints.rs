//! `skfacl train --checkpoint FILE --resume-from FILE`: a run stopped at a
//! checkpoint, or killed with SIGKILL at any moment, and resumed from its last
//! checkpoint prints and saves the bytes of the run made in one go; a checkpoint of
//! another run, version or a damaged file is refused, naming why.

use crate::binary::{
    BIN, arg, assert_clean_failure, assert_success, skfacl, stderr, stdout as stdout_of, words,
};
use serde_json::Value;
use std::path::Path;
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

const RUN: &str = "train --preset case2 --method sk-facl --seed 5 --eval-every 7 \
                   --guard-every 9 --guard-episodes 3 --json";

/// Runs `RUN EXTRA`, `{}` in EXTRA filled by `paths`.
fn run(extra: &str, paths: &[&Path]) -> Output {
    let line = format!("{RUN} {extra}");
    let values: Vec<&str> = paths.iter().map(|p| arg(p)).collect();
    skfacl(&words(&line, &values))
}

/// The stdout and the `--save` file of the run made in one go.
fn uninterrupted(dir: &Path, episodes: u32, extra: &str) -> (Vec<u8>, Vec<u8>) {
    let save = dir.join(format!("alone-{episodes}{}.json", extra.len()));
    let o = run(
        &format!("--episodes {episodes} {extra} --save {{}}"),
        &[&save],
    );
    assert_success(&o);
    (o.stdout, std::fs::read(&save).expect("the policy"))
}

fn episodes_done(checkpoint: &Path) -> Option<u64> {
    let text = std::fs::read(checkpoint).ok()?;
    let value: Value = serde_json::from_slice(&text).expect("a checkpoint is whole at all times");
    value["state"]["episodes_done"].as_u64()
}

#[test]
fn a_run_stopped_at_a_checkpoint_and_resumed_is_the_run_made_in_one_go() {
    let dir = tempfile::tempdir().expect("temp dir");
    for extra in ["", "--no-guard"] {
        let (stdout, policy) = uninterrupted(dir.path(), 40, extra);
        for (first, every) in [(13, 5), (20, 1000), (40, 40)] {
            let checkpoint = dir
                .path()
                .join(format!("c-{first}-{every}{}.json", extra.len()));
            let o = run(
                &format!("--episodes {first} {extra} --checkpoint {{}} --checkpoint-every {every}"),
                &[&checkpoint],
            );
            assert_success(&o);
            assert_eq!(episodes_done(&checkpoint), Some(first));
            let save = dir.path().join("resumed.json");
            let o = run(
                &format!("--episodes 40 {extra} --resume-from {{}} --save {{}}"),
                &[&checkpoint, &save],
            );
            assert_success(&o);
            let case = format!("{extra} first {first}, every {every}");
            assert_eq!(
                String::from_utf8_lossy(&o.stdout),
                String::from_utf8_lossy(&stdout),
                "{case}"
            );
            assert_eq!(std::fs::read(&save).expect("saved"), policy, "{case}");
        }
    }
}

/// Episodes of the killed runs.
const KILLED: u64 = 240;

/// Starts `RUN --episodes KILLED --checkpoint FILE --checkpoint-every 8` and kills it
/// (SIGKILL) once the checkpoint reaches `at` episodes, or after `delay` when `at`
/// is 0; then resumes until a run finishes.
fn killed_then_resumed(checkpoint: &Path, save: &Path, at: u64, delay: Duration) -> Output {
    let line = format!(
        "{RUN} --episodes {KILLED} --checkpoint {{}} --checkpoint-every 8 --save {{}} --quiet"
    );
    let args = words(&line, &[arg(checkpoint), arg(save)]);
    let mut child = Command::new(BIN)
        .args(&args)
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .expect("the binary starts");
    let start = Instant::now();
    loop {
        let reached = at > 0 && episodes_done(checkpoint).is_some_and(|d| d >= at);
        let waited = at == 0 && start.elapsed() >= delay;
        let finished = child.try_wait().expect("status").is_some();
        assert!(
            !(finished && at > 0),
            "the run ended before its checkpoint reached {at}"
        );
        if reached || waited || finished {
            break;
        }
        assert!(start.elapsed() < Duration::from_secs(600), "no checkpoint");
        std::thread::sleep(Duration::from_millis(2));
    }
    let _ = child.kill(); // SIGKILL
    let _ = child.wait();
    // Resume from the last checkpoint, if the first run saved one.
    let resume = if checkpoint.exists() {
        format!(
            "{RUN} --episodes {KILLED} --checkpoint {{}} --checkpoint-every 8 --save {{}} --resume-from {{}}"
        )
    } else {
        format!("{RUN} --episodes {KILLED} --checkpoint {{}} --checkpoint-every 8 --save {{}}")
    };
    let mut values = vec![arg(checkpoint), arg(save)];
    if checkpoint.exists() {
        values.push(arg(checkpoint));
    }
    skfacl(&words(&resume, &values))
}

#[test]
fn a_run_killed_at_any_moment_resumes_to_the_same_bytes() {
    let dir = tempfile::tempdir().expect("temp dir");
    let (stdout, policy) = uninterrupted(dir.path(), 240, "");
    // Kill points: at a checkpoint's episode count (reached), and after fixed delays
    // that fall before the first checkpoint, between checkpoints or while one is
    // written.
    let points = [
        (0, Duration::ZERO),
        (8, Duration::ZERO),
        (100, Duration::ZERO),
        (200, Duration::ZERO),
        (0, Duration::from_millis(300)),
        (0, Duration::from_millis(1100)),
    ];
    for (k, &(at, delay)) in points.iter().enumerate() {
        let checkpoint = dir.path().join(format!("killed-{k}.json"));
        let save = dir.path().join(format!("killed-{k}-policy.json"));
        let o = killed_then_resumed(&checkpoint, &save, at, delay);
        assert_success(&o);
        assert_eq!(
            String::from_utf8_lossy(&o.stdout),
            String::from_utf8_lossy(&stdout),
            "kill point {k}"
        );
        assert_eq!(
            std::fs::read(&save).expect("saved"),
            policy,
            "kill point {k}"
        );
        assert_eq!(episodes_done(&checkpoint), Some(KILLED));
    }
}

#[test]
fn batched_seeds_checkpoint_one_file_per_seed() {
    let dir = tempfile::tempdir().expect("temp dir");
    let line =
        "train --preset case2 --episodes 30 --seeds 1-3 --json --guard-every 10 --guard-episodes 2";
    let alone = skfacl(&words(line, &[]));
    assert_success(&alone);
    let folder = dir.path().join("checkpoints");
    let first = format!("{}/", arg(&folder));
    let half = line.replace("--episodes 30", "--episodes 17");
    let o = skfacl(&words(
        &format!("{half} --checkpoint {{}} --checkpoint-every 6"),
        &[&first],
    ));
    assert_success(&o);
    for seed in 1..=3 {
        assert_eq!(
            episodes_done(&folder.join(format!("seed-{seed}.json"))),
            Some(17)
        );
    }
    // A seed without a checkpoint starts from the beginning.
    std::fs::remove_file(folder.join("seed-2.json")).expect("removed");
    let o = skfacl(&words(
        &format!("{line} --resume-from {{}}"),
        &[arg(&folder)],
    ));
    assert_success(&o);
    assert_eq!(stdout_of(&o), stdout_of(&alone));
}

#[test]
fn a_checkpoint_of_another_run_or_version_or_a_damaged_one_is_refused() {
    let dir = tempfile::tempdir().expect("temp dir");
    let checkpoint = dir.path().join("c.json");
    let o = run("--episodes 10 --checkpoint {}", &[&checkpoint]);
    assert_success(&o);
    let resume = |extra: &str, file: &Path| {
        let episodes = if extra.contains("--episodes") {
            ""
        } else {
            "--episodes 20"
        };
        let line = format!(
            "train --preset case2 --method sk-facl --eval-every 7 --guard-every 9 \
             --guard-episodes 3 --json {episodes} {extra} --resume-from {{}}"
        );
        skfacl(&words(&line, &[arg(file)]))
    };
    let shown = checkpoint.display().to_string();
    // Another seed, another learning rate (a configuration file's field).
    let o = resume("--seed 6", &checkpoint);
    assert_clean_failure(
        &o,
        "is of another run configuration; it differs in seed (5 saved, 6 now)",
    );
    assert!(stderr(&o).contains(&shown), "{}", stderr(&o));
    let o = resume("--seed 5 --config paper", &checkpoint);
    assert_clean_failure(&o, "it differs in learning.");
    let o = resume("--seed 5 --no-guard", &checkpoint);
    assert_clean_failure(&o, "it differs in guard");
    // Past --episodes.
    let o = resume("--seed 5 --episodes 4", &checkpoint);
    assert_clean_failure(&o, "past --episodes 4");
    // Another version, another format.
    let text = std::fs::read_to_string(&checkpoint).expect("the checkpoint");
    let edited = dir.path().join("v2.json");
    std::fs::write(&edited, text.replacen("\"version\":1", "\"version\":2", 1)).expect("written");
    assert_clean_failure(
        &resume("--seed 5", &edited),
        "has format version 2; this build reads version 1 only",
    );
    std::fs::write(&edited, "{\"format\":\"skfacl-team-policy\"}").expect("written");
    assert_clean_failure(
        &resume("--seed 5", &edited),
        "is not a checkpoint: format `skfacl-team-policy`",
    );
    // Truncated, empty, missing: the file is named.
    for (name, bytes) in [
        ("cut.json", &text.as_bytes()[..text.len() / 2]),
        ("empty.json", &b""[..]),
    ] {
        let path = dir.path().join(name);
        std::fs::write(&path, bytes).expect("written");
        let o = resume("--seed 5", &path);
        assert_clean_failure(&o, "is not a readable checkpoint (truncated or damaged?)");
        assert!(stderr(&o).contains(name), "{}", stderr(&o));
    }
    let o = resume("--seed 5", &dir.path().join("missing.json"));
    assert_clean_failure(&o, "no such checkpoint file");
    // The two-sided training is refused, naming the option.
    let o = skfacl(&words(
        "train --preset duel --side evader --episodes 5 --checkpoint {}",
        &[arg(&dir.path().join("duel.json"))],
    ));
    assert_clean_failure(&o, "--checkpoint: the two-sided training");
}
