//! `atomic::write_atomic` and `write_atomic_with`.

use std::fs;
use std::io;
use std::sync::Arc;

use skfacl_bench_harness::atomic::{write_atomic, write_atomic_with};

fn names(dir: &std::path::Path) -> Vec<String> {
    let mut names: Vec<String> = fs::read_dir(dir)
        .unwrap()
        .map(|entry| entry.unwrap().file_name().into_string().unwrap())
        .collect();
    names.sort();
    names
}

#[test]
fn creates_and_replaces_files() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("summary.md");
    write_atomic(&path, b"first").unwrap();
    assert_eq!(fs::read(&path).unwrap(), b"first");
    write_atomic(&path, b"second, longer").unwrap();
    assert_eq!(fs::read(&path).unwrap(), b"second, longer");
    write_atomic(&path, b"").unwrap();
    assert!(fs::read(&path).unwrap().is_empty());
    assert_eq!(names(dir.path()), ["summary.md"]);
}

#[test]
fn a_missing_directory_fails_without_leftovers() {
    let dir = tempfile::tempdir().unwrap();
    let error = write_atomic(&dir.path().join("missing").join("x.csv"), b"a,b").unwrap_err();
    assert_eq!(error.kind(), io::ErrorKind::NotFound);
    assert!(names(dir.path()).is_empty());
}

#[test]
fn a_failed_rename_keeps_the_old_file_and_removes_the_temporary() {
    let dir = tempfile::tempdir().unwrap();
    // The target is a non-empty directory: rename onto it fails.
    let target = dir.path().join("out.json");
    fs::create_dir(&target).unwrap();
    fs::write(target.join("keep"), "kept").unwrap();
    assert!(write_atomic(&target, b"{}").is_err());
    assert_eq!(names(dir.path()), ["out.json"]);
    assert_eq!(fs::read_to_string(target.join("keep")).unwrap(), "kept");
}

#[test]
fn a_failing_writer_leaves_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("half.csv");
    fs::write(&path, "old").unwrap();
    let result = write_atomic_with(&path, |temp| {
        fs::write(temp, "half of the new")?;
        Err(io::Error::other("writer gave up"))
    });
    assert_eq!(result.unwrap_err().to_string(), "writer gave up");
    assert_eq!(fs::read_to_string(&path).unwrap(), "old");
    assert_eq!(names(dir.path()), ["half.csv"]);
}

#[test]
fn the_writer_gets_a_sibling_with_the_same_extension() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("fig.png");
    write_atomic_with(&path, |temp| {
        assert_eq!(temp.parent(), Some(dir.path()));
        assert_eq!(temp.extension().unwrap(), "png");
        assert_ne!(temp, path.as_path());
        fs::write(temp, "png bytes")
    })
    .unwrap();
    assert_eq!(fs::read_to_string(&path).unwrap(), "png bytes");
}

#[test]
fn concurrent_writers_leave_one_complete_version() {
    let dir = tempfile::tempdir().unwrap();
    let path = Arc::new(dir.path().join("shared.txt"));
    let contents: Vec<Vec<u8>> = (0..8u8)
        .map(|i| vec![b'a' + i; 10_000 + usize::from(i)])
        .collect();
    std::thread::scope(|scope| {
        for content in &contents {
            let path = Arc::clone(&path);
            scope.spawn(move || {
                for _ in 0..10 {
                    write_atomic(&path, content).unwrap();
                }
            });
        }
    });
    let written = fs::read(path.as_ref()).unwrap();
    assert!(
        contents.contains(&written),
        "a mix of writers: {} bytes",
        written.len()
    );
    assert_eq!(names(dir.path()), ["shared.txt"]);
}
