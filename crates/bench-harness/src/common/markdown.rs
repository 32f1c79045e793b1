//! The pieces of the summaries' Markdown tables.

use super::stats::mean_range;
use std::fmt::{Display, Write as _};

/// `mean (lo–hi)` of `values`, to one decimal.
pub(crate) fn fmt_range(values: &[f64]) -> String {
    let (mean, (lo, hi)) = mean_range(values);
    format!("{mean:.1} ({lo:.1}–{hi:.1})")
}

/// `mean (lo–hi; n/seeds seeds)` of whole numbers (episodes) found on `n =
/// values.len()` of `seeds` seeds.
pub(crate) fn fmt_count_range(values: &[f64], seeds: usize) -> String {
    let (mean, (lo, hi)) = mean_range(values);
    format!(
        "{mean:.0} ({lo:.0}–{hi:.0}; {}/{} seeds)",
        values.len(),
        seeds
    )
}

/// Writes the head of a table of numbers, `| corner | column | ... |` and its
/// rule: the first column left-aligned, the others right-aligned.
pub(crate) fn table_head<C: Display>(md: &mut String, corner: &str, columns: &[C]) {
    let _ = write!(md, "| {corner} |");
    for column in columns {
        let _ = write!(md, " {column} |");
    }
    md.push_str("\n|---|");
    for _ in columns {
        md.push_str("---:|");
    }
    md.push('\n');
}

/// Writes the rows of a table under [`table_head`]: `| row | cell | ... |` for
/// each of `rows`, its `columns` cells from `cell(row, column)`.
pub(crate) fn table_rows(
    md: &mut String,
    rows: &[&str],
    columns: usize,
    cell: impl Fn(usize, usize) -> String,
) {
    for (i, row) in rows.iter().enumerate() {
        let _ = write!(md, "| {row} |");
        for j in 0..columns {
            let _ = write!(md, " {} |", cell(i, j));
        }
        md.push('\n');
    }
}
