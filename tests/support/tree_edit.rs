//! Structural edits of a parsed document for the property-based fuzz tests of the
//! file formats (JSON policies, TOML scenarios): every path into the document, and
//! an edit that replaces or removes the value at one, adds an unknown key to a table
//! or appends an array's first element again. Included with `#[macro_use]` from a
//! test crate's `tests/lib.rs` (`#[path]`), or through `json_edit.rs`.
//!
//! JSON's and TOML's values have the same layout (tables of named values, arrays,
//! leaves) under other variant names; [`impl_tree!`] makes either a [`Tree`], so
//! the walk is written once for both.

use proptest::prelude::*;

/// A structural mutation of the parsed document: the value at a path replaced (by
/// what `V` describes) or removed, an unknown key added to a table, or an array
/// element duplicated. The `usize` picks the path, modulo the number of candidates.
#[derive(Debug, Clone)]
pub enum Edit<V> {
    Set(usize, V),
    Remove(usize),
    AddUnknown(usize),
    DuplicateElement(usize),
}

/// Edits whose replacement values are drawn from `values`.
pub fn edit<V: Clone + std::fmt::Debug>(
    values: impl Strategy<Value = V>,
) -> impl Strategy<Value = Edit<V>> {
    prop_oneof![
        4 => (any::<usize>(), values).prop_map(|(at, v)| Edit::Set(at, v)),
        2 => any::<usize>().prop_map(Edit::Remove),
        1 => any::<usize>().prop_map(Edit::AddUnknown),
        1 => any::<usize>().prop_map(Edit::DuplicateElement),
    ]
}

/// A step of a path into a document.
#[derive(Debug, Clone)]
pub enum Step {
    Key(String),
    Index(usize),
}

/// A parsed document: tables of named values, arrays, and leaves.
pub trait Tree: Sized + Clone {
    /// The children of a table (by key, in its order) or an array (by index).
    fn children(&self) -> Vec<(Step, &Self)>;
    /// The child at `step`, if this is a table or array that has it.
    fn child_mut(&mut self, step: &Step) -> Option<&mut Self>;
    /// Removes the child at `step` of a table or array.
    fn remove(&mut self, step: &Step);
    /// Adds `key = value` to a table (nothing otherwise).
    fn insert(&mut self, key: &str, value: Self);
    /// Whether this is a table.
    fn is_table(&self) -> bool;
    /// The elements, if this is an array.
    fn array_mut(&mut self) -> Option<&mut Vec<Self>>;
    /// An integer leaf.
    fn integer(value: i64) -> Self;
}

/// Implements [`Tree`] for a document value type `$value` whose tables are the
/// variant `$table` (maps from `String`) and whose arrays are `Array` (vectors).
/// `Tree` and `Step` must be in scope where it is invoked.
macro_rules! impl_tree {
    ($value:ty, $table:ident) => {
        impl Tree for $value {
            fn children(&self) -> Vec<(Step, &Self)> {
                match self {
                    Self::$table(t) => t.iter().map(|(k, v)| (Step::Key(k.clone()), v)).collect(),
                    Self::Array(a) => a
                        .iter()
                        .enumerate()
                        .map(|(i, v)| (Step::Index(i), v))
                        .collect(),
                    _ => Vec::new(),
                }
            }

            fn child_mut(&mut self, step: &Step) -> Option<&mut Self> {
                match (self, step) {
                    (Self::$table(t), Step::Key(k)) => t.get_mut(k.as_str()),
                    (Self::Array(a), Step::Index(i)) => a.get_mut(*i),
                    _ => None,
                }
            }

            fn remove(&mut self, step: &Step) {
                match (self, step) {
                    (Self::$table(t), Step::Key(k)) => {
                        t.remove(k.as_str());
                    }
                    (Self::Array(a), Step::Index(i)) => {
                        a.remove(*i);
                    }
                    _ => unreachable!("path from paths()"),
                }
            }

            fn insert(&mut self, key: &str, value: Self) {
                if let Self::$table(t) = self {
                    t.insert(key.to_owned(), value);
                }
            }

            fn is_table(&self) -> bool {
                matches!(self, Self::$table(_))
            }

            fn array_mut(&mut self) -> Option<&mut Vec<Self>> {
                match self {
                    Self::Array(a) => Some(a),
                    _ => None,
                }
            }

            fn integer(value: i64) -> Self {
                Self::from(value)
            }
        }
    };
}

/// Every path into `root`, each parent before its children, in document order.
pub fn paths<T: Tree>(root: &T) -> Vec<Vec<Step>> {
    fn collect<T: Tree>(value: &T, prefix: &mut Vec<Step>, out: &mut Vec<Vec<Step>>) {
        for (step, child) in value.children() {
            prefix.push(step);
            out.push(prefix.clone());
            collect(child, prefix, out);
            prefix.pop();
        }
    }
    let mut out = Vec::new();
    collect(root, &mut Vec::new(), &mut out);
    out
}

/// The value at `path` (one of [`paths`]).
pub fn at_mut<'a, T: Tree>(root: &'a mut T, path: &[Step]) -> &'a mut T {
    path.iter().fold(root, |v, step| {
        v.child_mut(step).expect("path from paths()")
    })
}

/// Applies `edit` to `root`; `set` writes the value of an [`Edit::Set`] in place.
/// Returns the name of the key the edit touched (the last key on a set path, or the
/// added unknown key), if any.
pub fn apply<T: Tree, V>(
    root: &mut T,
    edit: &Edit<V>,
    set: impl FnOnce(&mut T, &V),
) -> Option<String> {
    let all = paths(root);
    match edit {
        Edit::Set(at, value) => {
            let path = &all[at % all.len()];
            set(at_mut(root, path), value);
            path.iter().rev().find_map(|s| match s {
                Step::Key(k) => Some(k.clone()),
                Step::Index(_) => None,
            })
        }
        Edit::Remove(at) => {
            let path = &all[at % all.len()];
            let (last, parent) = path.split_last().expect("non-empty path");
            at_mut(root, parent).remove(last);
            None
        }
        Edit::AddUnknown(at) => {
            let tables: Vec<_> = std::iter::once(Vec::new())
                .chain(all.iter().cloned())
                .filter(|p| at_mut(root, p).is_table())
                .collect();
            at_mut(root, &tables[at % tables.len()]).insert("unknown_field", T::integer(1));
            Some("unknown_field".into())
        }
        Edit::DuplicateElement(at) => {
            let arrays: Vec<_> = all
                .iter()
                .filter(|p| at_mut(root, p).array_mut().is_some())
                .cloned()
                .collect();
            if let Some(path) = arrays.get(at % arrays.len().max(1))
                && let Some(a) = at_mut(root, path).array_mut()
                && let Some(first) = a.first().cloned()
            {
                a.push(first);
            }
            None
        }
    }
}
