//! `atomic`, the re-export of `skfacl-io` (whose own tests cover modes, failures
//! and concurrent readers): the paths the harness and the command line use.

use std::fs;
use std::io;

use skfacl_bench_harness::atomic::{AtomicWriteError, WriteStep, write_atomic, write_atomic_with};

#[test]
fn creates_and_replaces_files() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("summary.md");
    write_atomic(&path, b"first").unwrap();
    write_atomic(&path, b"second, longer").unwrap();
    assert_eq!(fs::read(&path).unwrap(), b"second, longer");
    let png = dir.path().join("fig.png");
    write_atomic_with(&png, |temp| {
        assert_eq!(temp.extension().unwrap(), "png");
        fs::write(temp, "png bytes")
    })
    .unwrap();
    assert_eq!(fs::read_to_string(&png).unwrap(), "png bytes");
    assert_eq!(fs::read_dir(dir.path()).unwrap().count(), 2);
}

#[test]
fn a_missing_directory_fails_without_leftovers() {
    let dir = tempfile::tempdir().unwrap();
    let error = write_atomic(dir.path().join("missing").join("x.csv"), b"a,b").unwrap_err();
    assert_eq!(error.kind(), io::ErrorKind::NotFound);
    assert_eq!(
        AtomicWriteError::of(&error).map(AtomicWriteError::step),
        Some(WriteStep::CreateTemporary)
    );
    assert_eq!(fs::read_dir(dir.path()).unwrap().count(), 0);
}
