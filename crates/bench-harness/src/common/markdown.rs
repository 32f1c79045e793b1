//! The pieces of the summaries' Markdown tables.

use super::stats::mean_range;
use std::fmt::{Display, Write as _};

/// The ranks per method that a search's Markdown table shows (its CSV has every
/// candidate).
pub(crate) const MARKDOWN_RANKS: usize = 15;

/// Writes the ranked tables of a search: `results` come grouped by `method`, best
/// first; `header` opens the Markdown section of each method at its first result,
/// then `lines(rank, result)` gives the CSV line (written for every result) and the
/// Markdown line (written for the first [`MARKDOWN_RANKS`] of each method) of each
/// result, ranked from 1 within its method.
pub(crate) fn ranked_tables<R, M: PartialEq>(
    results: &[R],
    (md, csv): (&mut String, &mut String),
    method: impl Fn(&R) -> M,
    mut header: impl FnMut(&mut String, &R),
    mut lines: impl FnMut(usize, &R) -> (String, String),
) {
    let mut last = None;
    let mut rank = 0;
    for r in results {
        let m = method(r);
        if last.as_ref() != Some(&m) {
            last = Some(m);
            rank = 0;
            header(md, r);
        }
        rank += 1;
        let (csv_line, md_line) = lines(rank, r);
        let _ = writeln!(csv, "{csv_line}");
        if rank <= MARKDOWN_RANKS {
            let _ = writeln!(md, "{md_line}");
        }
    }
}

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

/// `values`, each to `decimals` decimals, separated by commas.
pub(crate) fn fmt_list(values: &[f64], decimals: usize) -> String {
    values
        .iter()
        .map(|x| format!("{x:.decimals$}"))
        .collect::<Vec<_>>()
        .join(", ")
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

/// Writes a section of a report: the heading `## title`, then `head`, the head of
/// its table (columns and rule, as one text).
pub(crate) fn section(md: &mut String, title: &str, head: &str) {
    let _ = writeln!(md, "\n## {title}\n\n{head}");
}
