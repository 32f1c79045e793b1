//! `write_atomic`, `write_atomic_with` and `AtomicWrite`: creating, replacing,
//! modes, failures without leftovers, and no partial file ever at the target.

use std::fs;
use std::io;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};

use tempfile::TempDir;

use skfacl_io::{AtomicWrite, AtomicWriteError, WriteStep, write_atomic, write_atomic_with};

fn names(dir: &Path) -> Vec<String> {
    skfacl_io::sorted_entry_names(dir).unwrap()
}

fn step(error: &io::Error) -> Option<WriteStep> {
    AtomicWriteError::of(error).map(AtomicWriteError::step)
}

/// A fresh folder (removed on drop) and the path `name` inside it.
fn scratch(name: &str) -> (TempDir, PathBuf) {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join(name);
    (dir, path)
}

#[test]
fn creates_and_replaces_files() {
    let (dir, path) = scratch("summary.md");
    write_atomic(&path, b"first").unwrap();
    assert_eq!(fs::read(&path).unwrap(), b"first");
    write_atomic(&path, b"second, longer").unwrap();
    assert_eq!(fs::read(&path).unwrap(), b"second, longer");
    write_atomic(&path, b"").unwrap();
    assert!(fs::read(&path).unwrap().is_empty());
    assert_eq!(names(dir.path()), ["summary.md"]);
}

#[cfg(unix)]
#[test]
fn files_get_mode_0644_unless_asked_otherwise() {
    use std::os::unix::fs::PermissionsExt;
    let mode = |path: &Path| fs::metadata(path).unwrap().permissions().mode() & 0o7777;
    let (dir, path) = scratch("policy.json");
    write_atomic(&path, b"{}").unwrap();
    assert_eq!(mode(&path), 0o644);
    // A replaced file takes the writer's mode, not the old file's.
    fs::set_permissions(&path, fs::Permissions::from_mode(0o600)).unwrap();
    write_atomic(&path, b"{}").unwrap();
    assert_eq!(mode(&path), 0o644);
    AtomicWrite::new().mode(0o640).write(&path, b"{}").unwrap();
    assert_eq!(mode(&path), 0o640);
    let png = dir.path().join("fig.png");
    write_atomic_with(&png, |temp| fs::write(temp, "png")).unwrap();
    assert_eq!(mode(&png), 0o644);
    AtomicWrite::new()
        .mode(0o600)
        .write_with(&png, |temp| fs::write(temp, "png"))
        .unwrap();
    assert_eq!(mode(&png), 0o600);
}

#[test]
fn a_missing_folder_fails_naming_it_without_leftovers() {
    let (dir, missing) = scratch("missing");
    let error = write_atomic(missing.join("x.csv"), b"a,b").unwrap_err();
    assert_eq!(error.kind(), io::ErrorKind::NotFound);
    let detail = AtomicWriteError::of(&error).unwrap();
    assert_eq!(detail.step(), WriteStep::CreateTemporary);
    assert_eq!(detail.path(), missing);
    assert_eq!(detail.target(), missing.join("x.csv"));
    assert!(error.to_string().contains("missing"), "{error}");
    let error = write_atomic_with(missing.join("x.png"), |_| panic!("not called")).unwrap_err();
    assert_eq!(step(&error), Some(WriteStep::CreateTemporary));
    assert!(names(dir.path()).is_empty());
}

#[test]
fn a_failed_rename_keeps_the_old_file_and_removes_the_temporary() {
    let dir = tempfile::tempdir().unwrap();
    // The target is a non-empty folder: renaming a file onto it fails.
    let target = dir.path().join("out.json");
    fs::create_dir(&target).unwrap();
    fs::write(target.join("keep"), "kept").unwrap();
    let error = write_atomic(&target, b"{}").unwrap_err();
    assert_eq!(step(&error), Some(WriteStep::Rename));
    assert_eq!(names(dir.path()), ["out.json"]);
    assert_eq!(fs::read_to_string(target.join("keep")).unwrap(), "kept");
}

#[test]
fn a_failing_writer_leaves_nothing_and_its_error_is_returned_unchanged() {
    let (dir, path) = scratch("half.csv");
    fs::write(&path, "old").unwrap();
    let result = write_atomic_with(&path, |temp| {
        fs::write(temp, "half of the new")?;
        Err(io::Error::other("writer gave up"))
    });
    let error = result.unwrap_err();
    assert_eq!(error.to_string(), "writer gave up");
    assert_eq!(step(&error), None);
    assert_eq!(fs::read_to_string(&path).unwrap(), "old");
    assert_eq!(names(dir.path()), ["half.csv"]);
}

#[test]
fn a_writer_that_removes_its_file_fails_at_the_sync() {
    let (dir, path) = scratch("gone.txt");
    let error = write_atomic_with(&path, |temp| fs::remove_file(temp)).unwrap_err();
    assert_eq!(error.kind(), io::ErrorKind::NotFound);
    assert_eq!(step(&error), Some(WriteStep::SyncFile));
    assert!(names(dir.path()).is_empty());
}

#[test]
fn the_writer_gets_an_existing_hidden_sibling_with_the_same_extension() {
    let (dir, path) = scratch("fig.png");
    write_atomic_with(&path, |temp| {
        assert_eq!(temp.parent(), Some(dir.path()));
        assert_eq!(temp.extension().unwrap(), "png");
        let name = temp.file_name().unwrap().to_str().unwrap();
        assert!(name.starts_with(".fig.png."), "{name}");
        assert!(temp.is_file());
        // Encoders truncate or recreate the file by path; both must work.
        fs::write(temp, "png bytes")
    })
    .unwrap();
    assert_eq!(fs::read_to_string(&path).unwrap(), "png bytes");
    write_atomic_with(&path, |temp| {
        fs::remove_file(temp)?;
        fs::write(temp, "recreated")
    })
    .unwrap();
    assert_eq!(fs::read_to_string(&path).unwrap(), "recreated");
    assert_eq!(names(dir.path()), ["fig.png"]);
}

#[test]
fn a_reader_only_ever_sees_the_old_or_the_new_file() {
    let (dir, path) = scratch("large.bin");
    // Large enough that a plain write would be seen half-done.
    let versions: Vec<Vec<u8>> = (0..2u8).map(|i| vec![b'a' + i; 4 << 20]).collect();
    write_atomic(&path, &versions[0]).unwrap();
    let done = AtomicBool::new(false);
    let reads = std::thread::scope(|scope| {
        let reader = scope.spawn(|| {
            let mut reads = 0_u32;
            while !done.load(Ordering::Acquire) {
                let seen = fs::read(&path).unwrap();
                assert!(
                    versions.contains(&seen),
                    "a partial file: {} bytes",
                    seen.len()
                );
                reads += 1;
            }
            reads
        });
        for round in 0..12 {
            write_atomic(&path, &versions[(round + 1) % 2]).unwrap();
        }
        done.store(true, Ordering::Release);
        reader.join().unwrap()
    });
    assert!(reads > 0);
    assert_eq!(fs::read(&path).unwrap(), versions[0]);
    assert_eq!(names(dir.path()), ["large.bin"]);
}

#[test]
fn concurrent_writers_leave_one_complete_version() {
    let (dir, path) = scratch("shared.txt");
    let contents: Vec<Vec<u8>> = (0..8u8)
        .map(|i| vec![b'a' + i; 10_000 + usize::from(i)])
        .collect();
    std::thread::scope(|scope| {
        for content in &contents {
            let path = &path;
            scope.spawn(move || {
                for _ in 0..10 {
                    write_atomic(path, content).unwrap();
                }
            });
        }
    });
    let written = fs::read(&path).unwrap();
    assert!(
        contents.contains(&written),
        "a mix of writers: {} bytes",
        written.len()
    );
    assert_eq!(names(dir.path()), ["shared.txt"]);
}
