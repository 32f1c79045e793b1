//! Learned policies as rules a person can read: every input of the paper's fuzzy
//! system (section 4.2) in the units of the quantity it scales, with the sets'
//! centres and labels taken from the grid and the policy's [`FeatureParams`].

use crate::features::{AngleFeature, FeatureParams};
use skfacl_fuzzy::RuleGrid;
use std::f64::consts::PI;
use std::fmt::Write as _;

/// What one input of the fuzzy system means, in the units of its quantity.
///
/// ```
/// use sk_facl::{FeatureParams, input_meanings};
/// use skfacl_facl::Facl;
///
/// let inputs = input_meanings(&FeatureParams::default(), &Facl::paper_grid());
/// assert_eq!(inputs[0].mapping, "d = 1000 + 100·s1");
/// assert_eq!(inputs[0].centres, [0.0, 1000.0, 2000.0]);
/// assert_eq!(inputs[0].labels, ["d near 0", "d near 1000", "d ≥ 2000"]);
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct InputMeaning {
    /// The input's name in the grid (`distance`, `angle`, `angle rate`).
    pub name: String,
    /// The quantity as a function of the input, e.g. `d = 1000 + 100·s1`.
    pub mapping: String,
    /// What the quantity is, in words.
    pub description: String,
    /// The centre (peak) of each set, in the quantity's unit.
    pub centres: Vec<f64>,
    /// The unit the centres are written in (`""` for distances, `"°"`, `" rad"`).
    pub unit: &'static str,
    /// One label per set: `d near 1000`; the outer sets, which take every value
    /// beyond them, read `d ≥ 2000` where the quantity can get there.
    pub labels: Vec<String>,
}

/// How the `index`-th state variable of [`Features`](crate::Features) maps to a
/// quantity: `quantity = offset + scale * s`, its symbol, unit and the range the
/// quantity itself can take.
struct Quantity {
    symbol: String,
    description: String,
    offset: f64,
    scale: f64,
    unit: &'static str,
    /// Smallest and largest value the quantity can take before clamping.
    range: (f64, f64),
}

fn quantity(features: &FeatureParams, index: usize) -> Option<Quantity> {
    let (angle, angle_words) = match features.angle {
        AngleFeature::Heading => ("θP − θE", "the pursuer's heading relative to the evader's"),
        AngleFeature::LineOfSight => (
            "β − θE",
            "the line of sight to the evader relative to the evader's heading",
        ),
    };
    match index {
        0 => Some(Quantity {
            symbol: "d".to_owned(),
            description: "the pursuer's distance to the evader".to_owned(),
            offset: features.distance_offset,
            scale: features.distance_scale,
            unit: "",
            range: (0.0, f64::INFINITY),
        }),
        1 => Some(Quantity {
            symbol: angle.to_owned(),
            description: format!("{angle_words}, wrapped into (-180°, 180°]"),
            offset: 0.0,
            scale: 180.0,
            unit: "°",
            range: (-180.0, 180.0),
        }),
        2 => Some(Quantity {
            symbol: "Δ".to_owned(),
            description: format!("the change of {angle} over one step"),
            offset: 0.0,
            scale: features.rate_scale,
            unit: " rad",
            range: (-PI, PI),
        }),
        _ => None,
    }
}

/// A number as people write it: at most four significant digits, no trailing
/// zeros, no `-0`.
fn number(value: f64) -> String {
    if value == 0.0 || !value.is_finite() {
        return if value.is_finite() {
            "0".to_owned()
        } else {
            value.to_string()
        };
    }
    let digits = (3 - libm::floor(libm::log10(value.abs())) as i32).max(0) as usize;
    let text = format!("{value:.digits$}");
    let text = if text.contains('.') {
        text.trim_end_matches('0').trim_end_matches('.').to_owned()
    } else {
        text
    };
    if text == "-0" { "0".to_owned() } else { text }
}

/// The meaning of every input of `grid` under `features`: the paper's three inputs
/// `s1` (distance), `s2` (angle) and `s3` (angle rate) as
/// [`Features`](crate::Features) computes them. An input beyond the third keeps
/// the grid's own labels.
pub fn input_meanings(features: &FeatureParams, grid: &RuleGrid) -> Vec<InputMeaning> {
    grid.inputs()
        .iter()
        .enumerate()
        .map(|(index, partition)| {
            let peaks = partition.peaks();
            let Some(q) = quantity(features, index) else {
                return InputMeaning {
                    name: partition.name().to_owned(),
                    mapping: format!("s{}", index + 1),
                    description: String::new(),
                    centres: peaks.to_vec(),
                    unit: "",
                    labels: partition.labels().to_vec(),
                };
            };
            let centres: Vec<f64> = peaks.iter().map(|&s| q.offset + q.scale * s).collect();
            let last = centres.len() - 1;
            let labels = centres
                .iter()
                .enumerate()
                .map(|(i, &c)| {
                    let at = |v: f64| format!("{}{}", number(v), q.unit);
                    // An outer set takes every value beyond its centre (the input is
                    // clamped): say so where the quantity can get beyond it.
                    if i == 0 && c > q.range.0 {
                        format!("{} ≤ {}", q.symbol, at(c))
                    } else if i == last && c < q.range.1 {
                        format!("{} ≥ {}", q.symbol, at(c))
                    } else {
                        format!("{} near {}", q.symbol, at(c.clamp(q.range.0, q.range.1)))
                    }
                })
                .collect();
            let s = format!("s{}", index + 1);
            let scale = format!("{}{}", number(q.scale), q.unit);
            let mapping = if q.offset == 0.0 {
                format!("{} = {scale}·{s}", q.symbol)
            } else {
                format!("{} = {} + {scale}·{s}", q.symbol, number(q.offset))
            };
            InputMeaning {
                name: partition.name().to_owned(),
                mapping,
                description: q.description,
                centres,
                unit: q.unit,
                labels,
            }
        })
        .collect()
}

/// What each input of `grid` means under `features` ([`input_meanings`]), as
/// comment lines:
/// `#   distance: d = 1000 + 100·s1, the pursuer's distance to the evader; sets
/// centred at 0, 1000, 2000`.
pub fn describe_inputs(features: &FeatureParams, grid: &RuleGrid) -> String {
    let mut text = String::from("# inputs (each clamped to the range of its sets):\n");
    for input in input_meanings(features, grid) {
        let centres: Vec<String> = input
            .centres
            .iter()
            .map(|&c| format!("{}{}", number(c), input.unit))
            .collect();
        let _ = write!(text, "#   {}: {}", input.name, input.mapping);
        if !input.description.is_empty() {
            let _ = write!(text, ", {}", input.description);
        }
        let _ = writeln!(text, "; sets centred at {}", centres.join(", "));
    }
    text
}

/// The actor `actor` over `grid` as rules for people, one line per rule, labels in
/// the inputs' own units ([`input_meanings`] under `features`):
/// `rule  0: IF d near 0 AND θP − θE near -180° AND Δ ≤ -0.2 rad THEN 0.012000 rad`.
/// [`describe_inputs`] gives the header that explains the symbols.
///
/// ```
/// use sk_facl::{FeatureParams, rule_table};
/// use skfacl_facl::Facl;
///
/// let facl = Facl::paper();
/// let table = rule_table(facl.fis(), facl.actor(), &FeatureParams::default());
/// assert!(table.contains("rule 13: IF d near 1000 AND θP − θE near 0° AND Δ near 0 rad THEN"));
/// ```
pub fn rule_table(grid: &RuleGrid, actor: &[f64], features: &FeatureParams) -> String {
    let inputs = input_meanings(features, grid);
    let mut text = String::new();
    let width = actor.len().saturating_sub(1).to_string().len();
    for (rule, &consequent) in actor.iter().enumerate() {
        let premise = match grid.rule_sets(rule) {
            Ok(sets) => sets
                .iter()
                .zip(&inputs)
                .map(|(&set, input)| input.labels[set].as_str())
                .collect::<Vec<_>>()
                .join(" AND "),
            Err(e) => format!("<{e}>"),
        };
        // A correction that rounds to zero is written without a sign.
        let consequent = if consequent.abs() < 5e-7 {
            0.0
        } else {
            consequent
        };
        let _ = writeln!(
            text,
            "rule {rule:>width$}: IF {premise} THEN {consequent:.6} rad"
        );
    }
    text
}

#[cfg(test)]
mod tests {
    use super::*;
    use skfacl_facl::Facl;

    #[test]
    fn numbers_read_as_written() {
        for (value, text) in [
            (0.0, "0"),
            (-0.0, "0"),
            (1000.0, "1000"),
            (2000.0, "2000"),
            (0.2, "0.2"),
            (-0.2, "-0.2"),
            (180.0, "180"),
            (57.29577951308232, "57.3"),
            (1e-4, "0.0001"),
            (123456.0, "123456"),
        ] {
            assert_eq!(number(value), text, "{value}");
        }
    }

    #[test]
    fn the_default_features_read_in_their_units() {
        let inputs = input_meanings(&FeatureParams::default(), &Facl::paper_grid());
        assert_eq!(inputs.len(), 3);
        assert_eq!(inputs[0].name, "distance");
        assert_eq!(inputs[0].labels, ["d near 0", "d near 1000", "d ≥ 2000"]);
        assert_eq!(inputs[1].mapping, "θP − θE = 180°·s2");
        assert_eq!(inputs[1].centres, [-180.0, 0.0, 180.0]);
        // Wrapped angles never pass ±180°: the outer sets are "near", not beyond.
        assert_eq!(
            inputs[1].labels,
            ["θP − θE near -180°", "θP − θE near 0°", "θP − θE near 180°"]
        );
        assert_eq!(inputs[2].mapping, "Δ = 0.2 rad·s3");
        assert_eq!(
            inputs[2].labels,
            ["Δ ≤ -0.2 rad", "Δ near 0 rad", "Δ ≥ 0.2 rad"]
        );
    }

    #[test]
    fn labels_follow_the_feature_parameters() {
        // Centres computed by hand from s = -10, 0, 10: d = 300 + 50 s.
        let features = FeatureParams {
            angle: AngleFeature::LineOfSight,
            distance_offset: 300.0,
            distance_scale: 50.0,
            rate_scale: 0.05,
        };
        let inputs = input_meanings(&features, &Facl::paper_grid());
        assert_eq!(inputs[0].mapping, "d = 300 + 50·s1");
        assert_eq!(inputs[0].centres, [-200.0, 300.0, 800.0]);
        // A distance is never negative: the first set is "near 0", its closest.
        assert_eq!(inputs[0].labels, ["d near 0", "d near 300", "d ≥ 800"]);
        assert!(inputs[1].mapping.starts_with("β − θE"));
        assert!(inputs[1].description.contains("line of sight"));
        assert_eq!(
            inputs[2].labels,
            ["Δ ≤ -0.05 rad", "Δ near 0 rad", "Δ ≥ 0.05 rad"]
        );
        // A distance offset above zero leaves room below the first set.
        let far = FeatureParams {
            distance_offset: 1500.0,
            ..FeatureParams::default()
        };
        let inputs = input_meanings(&far, &Facl::paper_grid());
        assert_eq!(inputs[0].labels, ["d ≤ 500", "d near 1500", "d ≥ 2500"]);
    }

    #[test]
    fn the_table_has_a_header_and_one_readable_line_per_rule() {
        let mut facl = Facl::paper();
        let actor: Vec<f64> = (0..27).map(|l| f64::from(l) * 0.01).collect();
        facl.set_actor(&actor).unwrap();
        let features = FeatureParams::default();
        let header = describe_inputs(&features, facl.fis());
        let header: Vec<&str> = header.lines().collect();
        assert_eq!(header.len(), 4);
        assert_eq!(
            header[1],
            "#   distance: d = 1000 + 100·s1, the pursuer's distance to the evader; sets \
             centred at 0, 1000, 2000"
        );
        assert!(header[3].ends_with("sets centred at -0.2 rad, 0 rad, 0.2 rad"));
        let table = rule_table(facl.fis(), facl.actor(), &features);
        let lines: Vec<&str> = table.lines().collect();
        assert_eq!(lines.len(), 27);
        // Rule 0 takes the first set of every input, rule 26 the last.
        assert_eq!(
            lines[0],
            "rule  0: IF d near 0 AND θP − θE near -180° AND Δ ≤ -0.2 rad THEN 0.000000 rad"
        );
        assert_eq!(
            lines[26],
            "rule 26: IF d ≥ 2000 AND θP − θE near 180° AND Δ ≥ 0.2 rad THEN 0.260000 rad"
        );
        assert!(!table.contains("negative far"), "{table}");
        // A correction that rounds to zero has no sign.
        let mut tiny = actor.clone();
        tiny[1] = -1e-9;
        facl.set_actor(&tiny).unwrap();
        let table = rule_table(facl.fis(), facl.actor(), &features);
        assert!(
            table.lines().nth(1).unwrap().ends_with("THEN 0.000000 rad"),
            "{table}"
        );
    }
}
