//! Statistics over seeds, as the summaries show them.

/// The mean of `values` (0 for none) and their range (`(inf, -inf)` for none).
pub(crate) fn mean_range(values: &[f64]) -> (f64, (f64, f64)) {
    let mean = values.iter().sum::<f64>() / values.len().max(1) as f64;
    let lo = values.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = values.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    (mean, (lo, hi))
}
