//! Running the `skfacl` binary in the root package's integration tests: a command
//! written as one line, its output read as text or JSON, and the checks every test
//! makes of a run (it succeeded; it failed cleanly with a message naming a value).
//! Included from `tests/lib.rs` (`#[path]`, `#[macro_use]` for [`skfacl!`]).

use serde_json::Value;
use std::ffi::OsStr;
use std::path::Path;
use std::process::{Command, Output, Stdio};

/// The binary under test.
pub(crate) const BIN: &str = env!("CARGO_BIN_EXE_skfacl");

/// Runs `skfacl` with `args`.
pub(crate) fn skfacl(args: &[impl AsRef<OsStr>]) -> Output {
    Command::new(BIN)
        .args(args)
        .output()
        .expect("the binary runs")
}

/// The arguments of `line`, split at whitespace, with each `{}` replaced by the next
/// of `values` as one argument (a path, which may hold spaces).
pub(crate) fn words<'a>(line: &'a str, values: &[&'a str]) -> Vec<&'a str> {
    let mut values = values.iter();
    let args: Vec<&str> = line
        .split_whitespace()
        .map(|word| match word {
            "{}" => values.next().expect("a value for each {}"),
            word => word,
        })
        .collect();
    assert!(values.next().is_none(), "more values than {{}} in {line:?}");
    args
}

/// Runs `skfacl` with the command line `$line`, each `{}` in it filled by the next
/// value (see [`words`]): `skfacl!("rules --policy {}", path)`.
macro_rules! skfacl {
    ($line:expr $(, $value:expr)* $(,)?) => {
        $crate::binary::skfacl(&$crate::binary::words($line, &[$($value),*]))
    };
}
/// Runs `skfacl` with its standard output a pipe whose read end is closed before
/// the command starts, so that every write to it fails with a broken pipe however
/// fast the command gets there (closing it after the start raced with commands
/// that write at once).
pub(crate) fn skfacl_into_closed_pipe(args: &[&str]) -> Output {
    let (reader, writer) = std::io::pipe().expect("a pipe");
    drop(reader);
    Command::new(BIN)
        .args(args)
        .stdout(writer)
        .stderr(Stdio::piped())
        .output()
        .expect("the binary runs")
}

pub(crate) fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

pub(crate) fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// Asserts that the run succeeded, showing its standard error if not.
pub(crate) fn assert_success(o: &Output) {
    assert!(o.status.success(), "{}", stderr(o));
}

/// The one JSON object a successful run printed.
pub(crate) fn json(o: &Output) -> Value {
    assert_success(o);
    serde_json::from_str(&stdout(o)).expect("one JSON object")
}

/// The JSON file at `path`.
pub(crate) fn json_file(path: &Path) -> Value {
    serde_json::from_slice(&std::fs::read(path).expect("a readable file")).expect("valid JSON")
}

/// `path` as an argument (temporary paths are UTF-8).
pub(crate) fn arg(path: &Path) -> &str {
    path.to_str().expect("utf-8 path")
}

/// A failure: non-zero exit, a one-line message naming `needle`, no panic.
pub(crate) fn assert_clean_failure(o: &Output, needle: &str) {
    assert!(
        !o.status.success(),
        "expected failure, got success: {}",
        stdout(o)
    );
    let err = stderr(o);
    assert!(
        err.contains(needle),
        "stderr does not name `{needle}`: {err}"
    );
    assert!(!err.contains("panicked"), "panic: {err}");
    assert!(!err.contains("RUST_BACKTRACE"), "backtrace hint: {err}");
}

/// A folder's entries, sorted.
pub(crate) fn entries(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .expect("a readable folder")
        .map(|e| {
            e.expect("an entry")
                .file_name()
                .to_string_lossy()
                .into_owned()
        })
        .collect();
    names.sort();
    names
}
