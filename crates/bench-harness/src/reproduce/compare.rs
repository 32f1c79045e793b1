//! The numbers the paper reports beside ours.

use super::key::{ConfigName, ReproduceKey};
use super::result::{Comparison, RunResult, distance, every_seed, need};
use crate::Error;
use crate::common::stats::mean_range;
use crate::reference::{Measured, PAPER_VALUES, PaperValue};
use sk_facl::{FaclBase, Method};
use skfacl_pursuit_game::DvReading;

/// The label of a method in the comparison's quantities.
fn method_label(method: Method) -> &'static str {
    match method {
        Method::KnowledgeControl => "KC",
        Method::SkFacl => "SK-FACL",
        Method::Facl(FaclBase::LineOfSight) => "FACL (line-of-sight base)",
        Method::Facl(FaclBase::Absolute) => "FACL (absolute base)",
    }
}

/// `(mean; paper range 34.0-74.4)`, or nothing.
fn paper_range(value: &PaperValue) -> String {
    value.range.map_or(String::new(), |(lo, hi)| {
        format!(" (mean; paper range {lo:.1}-{hi:.1})")
    })
}

/// The paper's numbers ([`PAPER_VALUES`]) next to ours, in the table's order;
/// Case 2 and Fig. 17's SK-FACL once per configuration.
///
/// # Errors
/// [`Error::MissingRun`] for a paper value without runs to compare with.
pub fn compare(runs: &[RunResult]) -> Result<Vec<Comparison>, Error> {
    let mut out = Vec::new();
    let mut push = |value: &PaperValue,
                    quantity: String,
                    chosen: &[&RunResult],
                    pursuer: usize,
                    reading: String|
     -> Result<(), Error> {
        let distances = chosen
            .iter()
            .map(|r| distance(r, pursuer))
            .collect::<Result<Vec<_>, _>>()?;
        let sampled: Vec<f64> = distances.iter().map(|d| d.0).collect();
        let exact: Vec<f64> = distances.iter().map(|d| d.1).collect();
        let (ours, range) = mean_range(&sampled);
        out.push(Comparison {
            quantity,
            source: value.source.to_owned(),
            paper: value.value,
            ours,
            ours_exact: mean_range(&exact).0,
            ours_range: (chosen.len() > 1).then_some(range),
            reading,
        });
        Ok(())
    };
    for value in &PAPER_VALUES {
        if let Measured::Case1Kc {
            speed_error,
            pursuer,
        } = value.measured
        {
            let run = need(runs, ReproduceKey::Case1Kc { speed_error })?;
            let (setting, reading) = if speed_error {
                ("dv = 30 %", "actuation")
            } else {
                ("no error", "dv = 0")
            };
            let quantity = format!("Case 1, KC, {setting}: min distance P{pursuer}");
            push(value, quantity, &[run], pursuer, reading.to_owned())?;
        }
    }
    for config in ConfigName::ALL {
        let c = config.name();
        for value in &PAPER_VALUES {
            let Measured::Case2Trained { method, pursuer } = value.measured else {
                continue;
            };
            for &ours in method.ours() {
                let what = format!("case2-actuation-{}-{c}-s*", ours.name());
                let chosen = every_seed(runs, &what, |seed| ReproduceKey::Case2 {
                    reading: DvReading::Actuation,
                    method: ours,
                    config,
                    seed,
                })?;
                let label = method_label(ours);
                let quantity = format!("Case 2, {label} after training: min distance P{pursuer}");
                push(
                    value,
                    quantity,
                    &chosen,
                    pursuer,
                    format!("actuation, {c} config"),
                )?;
            }
        }
    }
    for value in &PAPER_VALUES {
        let Measured::Fig17Kc {
            speed_error,
            pursuer,
        } = value.measured
        else {
            continue;
        };
        let dv = if speed_error { 30 } else { 0 };
        let chosen = every_seed(runs, &format!("fig17-kc-dv{dv:02}-s*"), |seed| {
            ReproduceKey::Fig17Kc {
                dv_percent: dv,
                seed,
            }
        })?;
        let (setting, reading) = if speed_error {
            ("dv = 30 %", "actuation, perturbed starts")
        } else {
            ("dv = 0", "perturbed starts")
        };
        let range = paper_range(value);
        let quantity = format!("Fig. 17, KC, {setting}: min distance P{pursuer}{range}");
        push(value, quantity, &chosen, pursuer, reading.to_owned())?;
    }
    for config in ConfigName::ALL {
        let c = config.name();
        for value in &PAPER_VALUES {
            let Measured::Fig17SkFacl { pursuer } = value.measured else {
                continue;
            };
            let what = format!("fig17-sk-facl-{c}-dv30-s*");
            let chosen = every_seed(runs, &what, |seed| ReproduceKey::Fig17SkFacl {
                config,
                seed,
            })?;
            let range = paper_range(value);
            let quantity =
                format!("Fig. 17, SK-FACL, dv = 30 %: min distance P{pursuer}{range}, {c} config");
            let reading = format!("actuation, perturbed starts, {c} config");
            push(value, quantity, &chosen, pursuer, reading)?;
        }
    }
    Ok(out)
}
