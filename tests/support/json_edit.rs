//! Structural edits of a valid JSON file for the property-based fuzz tests of the
//! policy formats (FACL policies, team policies): a value set to a hostile spelling,
//! a key removed, an unknown key added, an array element duplicated. Included from
//! the test crates' `tests/lib.rs` (`#[path]`); the walk itself is `tree_edit.rs`.

use proptest::prelude::*;

#[macro_use]
#[path = "tree_edit.rs"]
mod tree_edit;
use tree_edit::{Step, Tree};

impl_tree!(serde_json::Value, Object);

/// Replacement texts for a number that only JSON spells so (beside the shared
/// `text_mutation::NUMBER_SPELLINGS`): `-Infinity`, a `u32` overflow, an object and
/// `null`.
pub const REPLACEMENTS: &[&str] = &["-Infinity", "4294967296", "{\"a\": 1}", "null"];

/// A structural mutation of the parsed document (see `tree_edit.rs`), with the
/// raw text of a replacement value.
pub type Edit = tree_edit::Edit<&'static str>;

/// Values an edit writes, as JSON text; `nan`, `inf` and `1e999` are not JSON but
/// are what a hand-edited file may hold.
const VALUES: &[&str] = &[
    "NaN",
    "nan",
    "Infinity",
    "-inf",
    "1e999",
    "1e400",
    "1e308",
    "-1e308",
    "0",
    "-1",
    "18446744073709551616",
    "\"x\"",
    "[]",
    "[1.0]",
    "{}",
    "null",
    "true",
];

pub fn edit() -> impl Strategy<Value = Edit> {
    tree_edit::edit(prop::sample::select(VALUES))
}

/// A placeholder replaced by the raw value text after serialisation, so that
/// non-JSON spellings (`NaN`, `1e999`) reach the parser.
const PLACEHOLDER: &str = "__fuzz_value__";

pub fn apply_edit(text: &str, edit: &Edit) -> String {
    let Ok(mut root) = serde_json::from_str::<serde_json::Value>(text) else {
        return text.to_owned();
    };
    tree_edit::apply(&mut root, edit, |value, _| {
        *value = serde_json::Value::from(PLACEHOLDER);
    });
    let text = serde_json::to_string_pretty(&root).expect("a JSON value serialises");
    match edit {
        Edit::Set(_, value) => text.replace(&format!("\"{PLACEHOLDER}\""), value),
        _ => text,
    }
}
