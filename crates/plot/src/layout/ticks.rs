//! Tick marks and their labels: nice steps, linear and logarithmic ticks, and the
//! number formats of the labels.

use super::interval::Interval;

/// Tick marks of one axis: labelled major ticks and unlabelled minor grid lines,
/// as positions in plotting space.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Ticks {
    pub(crate) major: Vec<(f64, String)>,
    pub(crate) minor: Vec<f64>,
}

impl Ticks {
    /// The label of the major tick nearest to `position` (plotters hands the
    /// formatter back the exact positions it was given).
    pub(crate) fn label(&self, position: f64) -> String {
        self.major
            .iter()
            .min_by(|a, b| (a.0 - position).abs().total_cmp(&(b.0 - position).abs()))
            .map(|(_, label)| label.clone())
            .unwrap_or_default()
    }

    pub(crate) fn positions(&self) -> Vec<f64> {
        self.major.iter().map(|(position, _)| *position).collect()
    }
}

/// A "nice" step (1, 2, 2.5 or 5 times a power of ten) giving at most about
/// `target` intervals over `span`, with the decimal exponent of its last
/// significant digit (2.5e6 = 25e5: 5; 0.25: -2).
pub(super) fn nice_step(span: f64, target: usize) -> (f64, i32) {
    let raw = span / target.max(1) as f64;
    let exponent = raw.log10().floor();
    let magnitude = 10f64.powf(exponent);
    // Rounding in log10/powf puts an exact 1e-6 at mantissa 1.0000000000000002;
    // the tolerance keeps such steps at the smaller nice value.
    let mantissa = raw / magnitude * (1.0 - 1e-9);
    let (nice, extra_decimal, bump) = if mantissa <= 1.0 {
        (1.0, 0, 0)
    } else if mantissa <= 2.0 {
        (2.0, 0, 0)
    } else if mantissa <= 2.5 {
        (2.5, 1, 0)
    } else if mantissa <= 5.0 {
        (5.0, 0, 0)
    } else {
        (1.0, 0, 1)
    };
    let exponent = exponent + f64::from(bump);
    let step = nice * 10f64.powf(exponent);
    (step, exponent as i32 - extra_decimal)
}

/// Ticks of a linear axis: multiples of a nice step inside `interval`, at most
/// about `target` of them; minor lines halve the step. Labels show every tick to
/// the step's precision: fixed decimals, or scientific notation for magnitudes
/// of 1e6 and more or steps finer than 1e-4.
pub(crate) fn linear_ticks(interval: Interval, target: usize) -> Ticks {
    let (step, last_digit) = nice_step(interval.span(), target);
    let decimals = (-last_digit).max(0) as usize;
    let magnitude = interval.lo.abs().max(interval.hi.abs());
    let scientific = magnitude >= 1e6 || decimals > 4;
    let multiples = |step: f64| {
        let first = (interval.lo / step).ceil();
        let last = (interval.hi / step).floor();
        let count = (last - first).max(-1.0) as i64 + 1;
        (0..count)
            .map(move |k| {
                let value = (first + k as f64) * step;
                // Exact zero, not "-0" or 1e-17 from rounding.
                if value.abs() < step * 1e-9 {
                    0.0
                } else {
                    value
                }
            })
            .filter(move |value| interval.contains(*value))
    };
    let major = multiples(step)
        .map(|value| {
            let label = if !scientific {
                format_fixed(value, decimals)
            } else if value == 0.0 {
                "0".to_owned()
            } else {
                let significant =
                    (value.abs().log10().floor() - f64::from(last_digit)).max(0.0) as usize + 1;
                format_scientific(value, significant)
            };
            (value, label)
        })
        .collect();
    let minor = multiples(step / 2.0).collect();
    Ticks { major, minor }
}

/// Ticks of a logarithmic axis whose `interval` holds decades (`log10` of the
/// values). Two or more whole decades inside: ticks at powers of ten (every
/// k-th decade when there are more than `target`), minor lines at 2..9 times
/// them. Fewer: the linear ticks of the value range, placed logarithmically, so
/// a curve spanning 20..80 still gets labels.
pub(crate) fn log_ticks(interval: Interval, target: usize) -> Ticks {
    let first = interval.lo.ceil();
    let last = interval.hi.floor();
    let decades = (last - first).max(-1.0) as i64 + 1;
    if decades >= 2 {
        let stride = (decades as usize).div_ceil(target.max(1)).max(1) as i64;
        let major = (0..decades)
            .filter(|k| k % stride == 0)
            .map(|k| {
                let exponent = first + k as f64;
                (exponent, format_value(10f64.powf(exponent)))
            })
            .collect();
        let minor = if stride == 1 && decades <= 8 {
            let below = interval.lo.floor() as i64;
            let above = interval.hi.ceil() as i64;
            (below..above)
                .flat_map(|decade| {
                    (2..10).map(move |m| (f64::from(m) * 10f64.powf(decade as f64)).log10())
                })
                .filter(|position| interval.contains(*position))
                .collect()
        } else {
            Vec::new()
        };
        return Ticks { major, minor };
    }
    let values = Interval {
        lo: 10f64.powf(interval.lo),
        hi: 10f64.powf(interval.hi),
    };
    let linear = linear_ticks(values, target);
    let to_log = |value: f64| (value > 0.0).then(|| value.log10());
    Ticks {
        major: linear
            .major
            .into_iter()
            .filter_map(|(value, label)| to_log(value).map(|position| (position, label)))
            .filter(|(position, _)| interval.contains(*position))
            .collect(),
        minor: linear
            .minor
            .into_iter()
            .filter_map(to_log)
            .filter(|position| interval.contains(*position))
            .collect(),
    }
}

/// `value` with `decimals` decimals; never "-0".
pub(super) fn format_fixed(value: f64, decimals: usize) -> String {
    let text = format!("{value:.decimals$}");
    if text.starts_with('-') && text[1..].chars().all(|c| c == '0' || c == '.') {
        text[1..].to_owned()
    } else {
        text
    }
}

/// `value` in scientific notation with `significant` digits: `2.50e6`, `1e-7`.
fn format_scientific(value: f64, significant: usize) -> String {
    format!("{:.*e}", significant.saturating_sub(1), value)
}

/// [`format_scientific`] with trailing zeros of the mantissa trimmed: `2.5e6`.
fn format_scientific_trimmed(value: f64, significant: usize) -> String {
    let text = format_scientific(value, significant);
    match text.split_once('e') {
        Some((mantissa, exponent)) if mantissa.contains('.') => {
            let mantissa = mantissa.trim_end_matches('0').trim_end_matches('.');
            format!("{mantissa}e{exponent}")
        }
        _ => text,
    }
}

/// A tick value without spurious digits: plain decimals between 1e-3 and 1e6,
/// scientific outside, three significant digits.
pub(crate) fn format_value(value: f64) -> String {
    let magnitude = value.abs();
    if magnitude == 0.0 {
        return "0".to_owned();
    }
    if !(1e-3..1e6).contains(&magnitude) {
        return format_scientific_trimmed(value, 3);
    }
    let decimals = (2.0 - magnitude.log10().floor()).max(0.0) as usize;
    let text = format!("{value:.decimals$}");
    if text.contains('.') {
        text.trim_end_matches('0').trim_end_matches('.').to_owned()
    } else {
        text
    }
}
