//! The reproduction's figures: trajectories in stages (Figs. 9-14, 16), learning
//! curves (Fig. 15) and the speed-error sweep (Fig. 17).

use super::job_list::{SWEEP_DV, percent};
use super::key::{ConfigName, LEARNING_METHODS, ReproduceKey};
use super::result::{Reproduction, RunResult, distance, every_seed, need};
use crate::Error;
use crate::common::figures::{LENGTH_UNIT, tracks, turn_events};
use crate::common::output::FigureDir;
use crate::common::stats::mean_range;
use crate::plot::{Figure, LineStyle, Marker, Panel, Series, learning_curves, trajectory_stages};
use sk_facl::{FaclBase, Method};
use skfacl_pursuit_game::{DvReading, Trajectory};
use std::path::Path;

fn stage_ends(t: &Trajectory) -> Vec<usize> {
    let last = t.len().saturating_sub(1);
    (1..=4).map(|k| last * k / 4).collect()
}

/// The colour of a method in every figure.
pub(super) fn method_colour(method: Method) -> usize {
    match method {
        Method::KnowledgeControl => 1,
        Method::SkFacl => 0,
        Method::Facl(FaclBase::LineOfSight) => 2,
        Method::Facl(FaclBase::Absolute) => 3,
    }
}

/// The line style of a pursuer in the learning curves.
fn pursuer_line(pursuer: usize) -> LineStyle {
    [LineStyle::Solid, LineStyle::Dashed, LineStyle::Dotted][pursuer % 3]
}

/// The trajectory figures: file stem, run and title.
fn trajectory_figures() -> [(&'static str, ReproduceKey, &'static str); 12] {
    use ConfigName::{Default, Paper};
    let case2 = |method, config| ReproduceKey::Case2 {
        reading: DvReading::Actuation,
        method,
        config,
        seed: 0,
    };
    let los = Method::Facl(FaclBase::LineOfSight);
    let abs = Method::Facl(FaclBase::Absolute);
    [
        (
            "fig09_case1_kc_dv0",
            ReproduceKey::Case1Kc { speed_error: false },
            "Fig. 9: knowledge control, no speed error",
        ),
        (
            "fig10_case1_kc_dv30",
            ReproduceKey::Case1Kc { speed_error: true },
            "Fig. 10: knowledge control, dv = 30 %",
        ),
        (
            "fig11_case2_kc",
            ReproduceKey::Case2Kc {
                reading: DvReading::Actuation,
            },
            "Fig. 11: knowledge control, dv = 30 %",
        ),
        (
            "fig12_case2_sk_facl_paper",
            case2(Method::SkFacl, Paper),
            "Fig. 12: SK-FACL (paper config), dv = 30 %",
        ),
        (
            "fig12_case2_sk_facl_default",
            case2(Method::SkFacl, Default),
            "Fig. 12: SK-FACL (default config), dv = 30 %",
        ),
        (
            "fig13_case2_facl_los_paper",
            case2(los, Paper),
            "Fig. 13: FACL, line-of-sight base (paper config)",
        ),
        (
            "fig13_case2_facl_los_default",
            case2(los, Default),
            "Fig. 13: FACL, line-of-sight base (default config)",
        ),
        (
            "fig13_case2_facl_abs_paper",
            case2(abs, Paper),
            "Fig. 13: FACL, absolute base (paper config)",
        ),
        (
            "fig14_case2_sk_facl_default",
            case2(Method::SkFacl, Default),
            "Fig. 14: SK-FACL (default config), stages of Fig. 13",
        ),
        (
            "fig16_case3_kc",
            ReproduceKey::Case3Kc,
            "Fig. 16 (reference): knowledge control, smart evader",
        ),
        (
            "fig16_case3_sk_facl_paper",
            ReproduceKey::Case3 {
                config: Paper,
                seed: 0,
            },
            "Fig. 16: SK-FACL (paper config), smart evader",
        ),
        (
            "fig16_case3_sk_facl_default",
            ReproduceKey::Case3 {
                config: Default,
                seed: 0,
            },
            "Fig. 16: SK-FACL (default config), smart evader",
        ),
    ]
}

pub(super) fn write_figures(repro: &Reproduction, out: &Path) -> Result<Vec<String>, Error> {
    let mut figures = FigureDir::create(out)?;
    for (stem, key, title) in trajectory_figures() {
        let t = need(&repro.runs, key)?
            .trajectory
            .as_ref()
            .ok_or(Error::MissingRun {
                id: key.to_string(),
                reason: "its figure needs its trajectory, which it did not record",
            })?;
        let mut figure = trajectory_stages(title, &tracks(t, &turn_events(t)), &stage_ends(t));
        for panel in &mut figure.panels {
            panel.x_label = format!("x ({LENGTH_UNIT})");
            panel.y_label = format!("y ({LENGTH_UNIT})");
        }
        figures.emit(stem, &figure)?;
    }
    for config in ConfigName::ALL {
        let stem = format!("fig15_learning_curves_{}", config.name());
        figures.emit(&stem, &learning_curve_figure(repro, config)?)?;
    }
    figures.emit("fig17_dv_sweep", &sweep_figure(repro)?)?;
    Ok(figures.into_files())
}

/// Fig. 15 for `config`: the greedy evaluations during training of seed 0 of
/// every learning method, and knowledge control's result as a level; one colour
/// per method, one line style per pursuer.
pub(super) fn learning_curve_figure(
    repro: &Reproduction,
    config: ConfigName,
) -> Result<Figure, Error> {
    let kc = need(
        &repro.runs,
        ReproduceKey::Case2Kc {
            reading: DvReading::Actuation,
        },
    )?;
    let mut curves = Vec::new();
    for method in LEARNING_METHODS {
        let key = ReproduceKey::Case2 {
            reading: DvReading::Actuation,
            method,
            config,
            seed: 0,
        };
        let r = need(&repro.runs, key)?;
        for pursuer in 0..r.pursuers.len() {
            let points = r
                .evaluations
                .iter()
                .filter_map(|e| {
                    let d = e.min_distance.get(pursuer)?;
                    Some((e.episode as f64, d.max(1e-3)))
                })
                .collect();
            curves.push(
                Series::line(
                    format!("{} P{pursuer}", method.name()),
                    points,
                    method_colour(method),
                )
                .with_line_style(pursuer_line(pursuer)),
            );
        }
    }
    for (pursuer, p) in kc.pursuers.iter().enumerate() {
        let y = p.min_distance.max(1e-3);
        let points = vec![(0.0, y), (repro.episodes as f64, y)];
        curves.push(
            Series::line(
                format!("KC P{pursuer}"),
                points,
                method_colour(Method::KnowledgeControl),
            )
            .with_line_style(pursuer_line(pursuer)),
        );
    }
    let title = format!(
        "Fig. 15: greedy minimum distance during training, Case 2 ({} config)",
        config.name()
    );
    let mut figure = learning_curves(&title, &curves);
    for panel in &mut figure.panels {
        panel.x_label = String::from("training episodes");
        panel.y_label = format!("greedy minimum distance ({LENGTH_UNIT})");
    }
    Ok(figure)
}

/// Fig. 17: P1's minimum distance against Delta v, mean and range over the
/// perturbed starts; (a) on a linear axis without the paper configuration's
/// SK-FACL, which sits two orders of magnitude above the rest, (b) every series on
/// a log axis.
pub(super) fn sweep_figure(repro: &Reproduction) -> Result<Figure, Error> {
    let p1 = |runs: &[&RunResult]| {
        runs.iter()
            .map(|r| distance(r, 1).map(|d| d.0))
            .collect::<Result<Vec<f64>, Error>>()
    };
    let mut kc_points = Vec::new();
    let mut kc_ranges = Vec::new();
    for dv in SWEEP_DV {
        let pct = percent(dv);
        let what = format!("fig17-kc-dv{pct:02}-s*");
        let chosen = every_seed(&repro.runs, &what, |seed| ReproduceKey::Fig17Kc {
            dv_percent: pct,
            seed,
        })?;
        let (mean, (lo, hi)) = mean_range(&p1(&chosen)?);
        kc_points.push((dv * 100.0, mean));
        kc_ranges.push((dv * 100.0, lo, hi));
    }
    let kc = Series::line(
        "KC (mean, range)",
        kc_points,
        method_colour(Method::KnowledgeControl),
    )
    .with_marker(Marker::Circle)
    .with_ranges(kc_ranges);
    let mut sk_facl = Vec::new();
    // Beside knowledge control's bar at 30 %: the paper configuration left of it,
    // the default right of it.
    for (config, x, marker) in [
        (ConfigName::Paper, 29.0, Marker::Square),
        (ConfigName::Default, 31.0, Marker::Triangle),
    ] {
        let what = format!("fig17-sk-facl-{}-dv30-s*", config.name());
        let chosen = every_seed(&repro.runs, &what, |seed| ReproduceKey::Fig17SkFacl {
            config,
            seed,
        })?;
        let (mean, (lo, hi)) = mean_range(&p1(&chosen)?);
        let series = Series::scatter(
            format!("SK-FACL, {} config (mean, range)", config.name()),
            vec![(x, mean)],
            method_colour(Method::SkFacl),
            marker,
        )
        .with_ranges(vec![(x, lo, hi)]);
        sk_facl.push((config, series));
    }
    let x_label = "Delta v (% of v_p)";
    let y_label = format!("minimum distance of P1 ({LENGTH_UNIT})");
    let mut linear = Panel::new("(a) linear axis", x_label, y_label.as_str());
    linear.series.push(kc.clone());
    linear.series.extend(
        sk_facl
            .iter()
            .filter(|(config, _)| *config == ConfigName::Default)
            .map(|(_, s)| s.clone()),
    );
    let mut log = Panel::new(
        "(b) log axis, with the paper configuration",
        x_label,
        y_label.as_str(),
    );
    log.log_y = true;
    log.series.push(kc);
    log.series.extend(sk_facl.into_iter().map(|(_, s)| s));
    Ok(Figure::new(
        "Fig. 17: minimum distance of P1 against Delta v, over perturbed starts",
        vec![linear, log],
        2,
        (600, 460),
    ))
}
