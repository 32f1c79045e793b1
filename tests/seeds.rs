//! `skfacl train --seeds LIST`: a batch reports, byte for byte, what its single
//! `--seed K` runs report, whatever the thread count, and refuses a bad list or
//! bad output paths before any work.

use crate::binary::{
    arg, assert_clean_failure, assert_success, entries, skfacl, skfacl_into_closed_pipe, stderr,
    stdout,
};
use std::path::Path;

/// `skfacl train --preset case2 --episodes 1000000 --seeds` followed by `rest`:
/// a batch far too long to finish, for what is refused before any work.
fn long_batch(rest: &[&str]) -> std::process::Output {
    let mut args = vec![
        "train",
        "--preset",
        "case2",
        "--episodes",
        "1000000",
        "--seeds",
    ];
    args.extend_from_slice(rest);
    skfacl(&args)
}

const RUN: &str = "train --preset case2 --method sk-facl --episodes 30";

/// What `skfacl RUN --seed K EXTRA` prints on standard output.
fn single(seed: u64, extra: &str) -> Vec<u8> {
    let o = skfacl!(&format!("{RUN} --seed {seed} {extra}"));
    assert_success(&o);
    o.stdout
}

#[test]
fn a_batch_prints_its_single_runs_in_the_order_of_the_list() {
    let seeds = [4, 1, 2];
    // The JSON array's element k is the object `--seed k --json` prints.
    let objects: Vec<String> = seeds
        .iter()
        .map(|&s| {
            let text = String::from_utf8(single(s, "--json")).expect("utf-8");
            text.strip_suffix('\n').expect("one line").to_owned()
        })
        .collect();
    let expected = format!("[{}]\n", objects.join(","));
    for threads in ["1", "2"] {
        let o = skfacl!(&format!("{RUN} --seeds 4,1-2 --json --threads {threads}"));
        assert_success(&o);
        assert_eq!(stdout(&o), expected, "--threads {threads}");
        assert_eq!(stderr(&o), "", "--threads {threads}");
    }
    // Text: the blocks of the single runs, one after the other.
    let expected: Vec<u8> = seeds.iter().flat_map(|&s| single(s, "")).collect();
    let o = skfacl!(&format!("{RUN} --seeds 4,1-2 --threads 2"));
    assert_success(&o);
    assert_eq!(o.stdout, expected);
}

#[test]
fn a_batch_of_the_two_sided_game_prints_its_single_runs() {
    let run = "train --preset duel --side evader --episodes 20 --json";
    let object = |seed: &str| {
        let o = skfacl!(&format!("{run} --seed {seed}"));
        assert_success(&o);
        stdout(&o).trim_end().to_owned()
    };
    let o = skfacl!(&format!("{run} --seeds 0,3 --threads 2"));
    assert_success(&o);
    assert_eq!(stdout(&o), format!("[{},{}]\n", object("0"), object("3")));
}

#[test]
fn save_and_curve_name_a_folder_of_one_file_per_seed() {
    let dir = tempfile::tempdir().expect("temp dir");
    let out = dir.path().join("runs");
    // A folder that does not exist yet is created when its path ends in `/`.
    let folder = format!("{}/", arg(&out));
    let o = skfacl!(
        &format!("{RUN} --seeds 2-3 --save {{}} --curve {{}} --threads 2"),
        &folder,
        &folder
    );
    assert_success(&o);
    let wrote: Vec<String> = ["seed-2.csv", "seed-2.json", "seed-3.csv", "seed-3.json"]
        .iter()
        .map(|name| format!("wrote {folder}{name}\n"))
        .collect();
    assert_eq!(stderr(&o), wrote.concat());
    let names = entries(&out);
    assert_eq!(
        names,
        ["seed-2.csv", "seed-2.json", "seed-3.csv", "seed-3.json"]
    );
    // Each file is the one the single run writes.
    let single_dir = dir.path().join("single");
    std::fs::create_dir(&single_dir).expect("a folder");
    let (policy, curve) = (single_dir.join("p.json"), single_dir.join("c.csv"));
    for seed in ["2", "3"] {
        let o = skfacl!(
            &format!("{RUN} --seed {seed} --save {{}} --curve {{}}"),
            arg(&policy),
            arg(&curve)
        );
        assert_success(&o);
        let read = |path: &Path| std::fs::read(path).expect("a file");
        assert_eq!(read(&policy), read(&out.join(format!("seed-{seed}.json"))));
        assert_eq!(read(&curve), read(&out.join(format!("seed-{seed}.csv"))));
    }
    // An existing folder needs no `/`.
    let o = skfacl!(&format!("{RUN} --seeds 5 --save {{}}"), arg(&single_dir));
    assert_success(&o);
    assert!(single_dir.join("seed-5.json").is_file());
}

#[test]
fn bad_seed_lists_are_refused_naming_seeds_and_the_bad_part() {
    let dir = tempfile::tempdir().expect("temp dir");
    let out = format!("{}/", arg(&dir.path().join("out")));
    for (list, part) in [
        ("", "empty"),
        ("8-1", "8-1"),
        ("1,4,1", "seed 1 is listed twice"),
        ("1-5,3", "seed 3 is listed twice"),
        ("1-1e12", "1e12"),
        ("x", "`x`"),
        ("18446744073709551616", "18446744073709551616"),
        ("1-18446744073709551616", "18446744073709551616"),
        ("0-18446744073709551615", "18446744073709551616 seeds"),
        ("1-10001", "at most 10000"),
    ] {
        let o = long_batch(&[list, "--save", &out]);
        assert_clean_failure(&o, "--seeds");
        assert_clean_failure(&o, part);
    }
    // The work limits hold for the whole batch: one run of 50000 episodes is
    // allowed, a thousand are not.
    let o = skfacl!(
        "train --preset case2 --episodes 50000 --seeds 1-1000 --save {}",
        &out
    );
    assert_clean_failure(&o, "--seeds 1-1000 with --episodes 50000");
    assert_clean_failure(&o, "limit is 1e10 steps");
    let o = skfacl!("train --preset case2 --episodes 30 --seeds 1-2 --seed 3");
    assert_clean_failure(&o, "--seeds");
    assert_clean_failure(&o, "--seed");
    // Nothing was written.
    assert!(!dir.path().join("out").exists());
}

#[test]
fn with_seeds_save_and_curve_must_name_folders() {
    let dir = tempfile::tempdir().expect("temp dir");
    let file = dir.path().join("p.json");
    std::fs::write(&file, "{}").expect("write");
    let new = dir.path().join("new");
    let blocked = format!("{}/runs/", arg(&file));
    for option in ["--save", "--curve"] {
        // An existing file; a path that does not exist and does not end in `/`; a
        // folder that cannot be created under a file.
        for (path, needle) in [
            (arg(&file), "per seed, not a file"),
            (arg(&new), "end the path with /"),
            (blocked.as_str(), "not a folder"),
        ] {
            let start = std::time::Instant::now();
            let o = long_batch(&["1-2", option, path]);
            assert!(start.elapsed().as_secs_f64() < 5.0, "trained first");
            assert_clean_failure(&o, &format!("{option} {path}"));
            assert_clean_failure(&o, needle);
        }
    }
    // A seed's file that is a folder.
    let runs = dir.path().join("runs");
    std::fs::create_dir_all(runs.join("seed-2.json")).expect("folders");
    let o = skfacl!("train --episodes 1000000 --seeds 1-2 --save {}", arg(&runs));
    assert_clean_failure(&o, "seed-2.json: is a folder");
    // Nothing was written or created.
    assert_eq!(std::fs::read(&file).expect("read"), b"{}");
    assert!(!new.exists());
    let names = entries(&runs);
    assert_eq!(names, ["seed-2.json"]);
}

#[test]
fn a_batch_into_a_closed_stdout_ends_quietly() {
    for format in [&["--json"][..], &[]] {
        let args = [
            &[
                "train",
                "--preset",
                "case2",
                "--episodes",
                "3",
                "--seeds",
                "1-2",
            ][..],
            format,
        ]
        .concat();
        let o = skfacl_into_closed_pipe(&args);
        assert_eq!(o.status.code(), Some(0), "{args:?}: {}", stderr(&o));
        assert_eq!(stderr(&o), "", "{args:?}");
    }
}

#[test]
fn threads_without_seeds_are_warned_about_and_change_nothing() {
    let run = "train --preset case2 --episodes 3 --json";
    let o = skfacl!(&format!("{run} --threads 2"));
    assert_success(&o);
    assert!(
        stderr(&o).starts_with("warning: --threads"),
        "{}",
        stderr(&o)
    );
    let plain = skfacl!(run);
    assert_success(&plain);
    assert_eq!(o.stdout, plain.stdout);
}
