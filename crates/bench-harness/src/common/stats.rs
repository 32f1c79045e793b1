//! Statistics over seeds, as the summaries show them.

/// The mean of `values` (0 for none) and their range (`(inf, -inf)` for none).
pub(crate) fn mean_range(values: &[f64]) -> (f64, (f64, f64)) {
    let mean = values.iter().sum::<f64>() / values.len().max(1) as f64;
    let lo = values.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = values.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    (mean, (lo, hi))
}

/// Cell `(i, j)` of each seed's cross table (rows: pursuers, columns: evaders),
/// for the seeds that have it.
pub(crate) fn cross_cells<'a, T: Copy + 'a>(
    tables: impl Iterator<Item = &'a Vec<Vec<T>>>,
    i: usize,
    j: usize,
) -> Vec<T> {
    tables
        .filter_map(|table| table.get(i).and_then(|row| row.get(j)).copied())
        .collect()
}

/// The episodes at which runs first got somewhere (`None`: a run that never did),
/// as numbers for the statistics, leaving out the runs that never did.
pub(crate) fn episodes_found(first: impl Iterator<Item = Option<usize>>) -> Vec<f64> {
    first.flatten().map(|e| e as f64).collect()
}
