//! Text-level mutations of a valid input file for the property-based fuzz tests of
//! every crate that reads files (scenario TOML, policy JSON, team policy JSON): bit
//! flips, truncation, deleted, duplicated and inserted lines, numbers replaced by
//! huge, non-finite or mistyped spellings. Each crate includes this file from its
//! `tests/lib.rs` (`#[path]`) and supplies the replacement and insertion texts of
//! its format, beside the [`NUMBER_SPELLINGS`] every format shares.

use std::fmt::Display;
use std::path::Path;

use proptest::prelude::*;

/// A text-level mutation; positions are reduced modulo the length they index.
#[derive(Debug, Clone)]
pub enum Mutation {
    FlipBit { at: usize, bit: u8 },
    Truncate { at: usize },
    DeleteLine { at: usize },
    DuplicateLine { at: usize },
    ReplaceNumber { at: usize, with: &'static str },
    InsertLine { at: usize, with: &'static str },
}

/// Replacement texts for a number in any format: huge, overflowing, NaN and infinity
/// spellings, and values of the wrong type. A format adds its own (`-Infinity` in
/// JSON, `+inf` in TOML, its spelling of a table).
pub const NUMBER_SPELLINGS: &[&str] = &[
    "1e308",
    "-1e308",
    "1e400",
    "-1e400",
    "1e999",
    "1e-320",
    "nan",
    "NaN",
    "inf",
    "-inf",
    "Infinity",
    "0",
    "-0.0",
    "-1",
    "18446744073709551616",
    "\"fast\"",
    "[1.0, 2.0]",
    "true",
    "",
];

/// A replacement for a number: one of the shared [`NUMBER_SPELLINGS`] or of the
/// format's own `replacements`.
fn replacement(replacements: &'static [&'static str]) -> impl Strategy<Value = &'static str> {
    prop_oneof![
        prop::sample::select(NUMBER_SPELLINGS),
        prop::sample::select(replacements),
    ]
}

/// Any one text mutation, with replacement numbers drawn from [`NUMBER_SPELLINGS`]
/// and the format's own `replacements`, and inserted lines from its `insertions`.
pub fn mutation(
    replacements: &'static [&'static str],
    insertions: &'static [&'static str],
) -> impl Strategy<Value = Mutation> {
    prop_oneof![
        (any::<usize>(), 0u8..8).prop_map(|(at, bit)| Mutation::FlipBit { at, bit }),
        any::<usize>().prop_map(|at| Mutation::Truncate { at }),
        any::<usize>().prop_map(|at| Mutation::DeleteLine { at }),
        any::<usize>().prop_map(|at| Mutation::DuplicateLine { at }),
        (any::<usize>(), replacement(replacements))
            .prop_map(|(at, with)| Mutation::ReplaceNumber { at, with }),
        (any::<usize>(), prop::sample::select(insertions))
            .prop_map(|(at, with)| Mutation::InsertLine { at, with }),
    ]
}

/// Byte ranges of the number literals in `text` (a digit run with its sign).
pub fn numbers(text: &[u8]) -> Vec<(usize, usize)> {
    let mut found = Vec::new();
    let mut i = 0;
    while i < text.len() {
        let starts = text[i].is_ascii_digit()
            && (i == 0 || !(text[i - 1].is_ascii_alphanumeric() || text[i - 1] == b'_'));
        if starts {
            let start = if i > 0 && matches!(text[i - 1], b'-' | b'+') {
                i - 1
            } else {
                i
            };
            let mut end = i;
            while end < text.len()
                && (text[end].is_ascii_alphanumeric() || matches!(text[end], b'.' | b'_'))
                || (end < text.len()
                    && matches!(text[end], b'-' | b'+')
                    && matches!(text[end - 1], b'e' | b'E'))
            {
                end += 1;
            }
            found.push((start, end));
            i = end;
        } else {
            i += 1;
        }
    }
    found
}

pub fn apply(text: &[u8], m: &Mutation) -> Vec<u8> {
    let mut out = text.to_vec();
    let lines =
        |t: &[u8]| -> Vec<Vec<u8>> { t.split(|&b| b == b'\n').map(<[u8]>::to_vec).collect() };
    match *m {
        Mutation::FlipBit { at, bit } => {
            if !out.is_empty() {
                let at = at % out.len();
                out[at] ^= 1 << bit;
            }
        }
        Mutation::Truncate { at } => out.truncate(at % (text.len() + 1)),
        Mutation::DeleteLine { at } => {
            let mut l = lines(text);
            l.remove(at % l.len());
            out = l.join(&b'\n');
        }
        Mutation::DuplicateLine { at } => {
            let mut l = lines(text);
            let at = at % l.len();
            l.insert(at, l[at].clone());
            out = l.join(&b'\n');
        }
        Mutation::ReplaceNumber { at, with } => {
            let found = numbers(text);
            if !found.is_empty() {
                let (start, end) = found[at % found.len()];
                out.splice(start..end, with.bytes());
            }
        }
        Mutation::InsertLine { at, with } => {
            let mut l = lines(text);
            l.insert(at % (l.len() + 1), with.as_bytes().to_vec());
            out = l.join(&b'\n');
        }
    }
    out
}

/// Lists a folder's entries, sorted.
pub fn entries(dir: &Path) -> Vec<String> {
    let mut names: Vec<_> = std::fs::read_dir(dir)
        .expect("readable")
        .map(|e| e.expect("entry").file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    names
}

/// Checks that failing saves leave nothing behind in the empty folder `dir`. `save`
/// into a missing folder fails with an error that `is_io` accepts and that names
/// the file `file_name`; `save` onto a folder (`taken`, holding one file) fails after
/// the temporary file was written, and both folders hold what they held.
pub fn assert_failing_saves_leave_nothing<E: Display>(
    dir: &Path,
    file_name: &str,
    save: impl Fn(&Path) -> Result<(), E>,
    is_io: impl Fn(&E) -> bool,
) {
    // The target folder is missing.
    let Err(e) = save(&dir.join("missing").join(file_name)) else {
        panic!("a save into a missing folder succeeded");
    };
    assert!(is_io(&e), "{e}");
    assert!(e.to_string().contains(file_name), "{e}");
    assert!(entries(dir).is_empty(), "{:?}", entries(dir));
    // The target is a folder: the rename fails after the temporary file was written.
    let target = dir.join("taken");
    std::fs::create_dir(&target).expect("mkdir");
    std::fs::write(target.join("inside"), b"x").expect("write");
    assert!(save(&target).is_err());
    assert_eq!(entries(dir), ["taken"]);
    assert_eq!(entries(&target), ["inside"]);
}
