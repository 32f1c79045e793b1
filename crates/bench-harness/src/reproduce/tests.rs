use super::ReproduceOptions;
use super::compare::compare;
use super::figures::{learning_curve_figure, method_colour, sweep_figure};
use super::job_list::{SWEEP_DV, jobs};
use super::key::{ConfigName, ReproduceKey, seed_of};
use super::result::{PursuerResult, Reproduction, RunResult};
use crate::Error;
use crate::plot::{Figure, Series};
use crate::reference::{Measured, PAPER_VALUES};
use crate::run::EvaluationPoint;
use sk_facl::Method;
use skfacl_pursuit_game::DvReading;

#[test]
fn every_key_reads_back_from_its_id_and_ids_are_unique() {
    for options in [ReproduceOptions::full(), ReproduceOptions::quick()] {
        let jobs = jobs(&options).unwrap();
        let mut ids: Vec<String> = jobs.iter().map(|j| j.key.to_string()).collect();
        for (job, id) in jobs.iter().zip(&ids) {
            assert_eq!(id.parse::<ReproduceKey>(), Ok(job.key), "{id}");
        }
        ids.sort();
        ids.dedup();
        assert_eq!(ids.len(), jobs.len());
    }
    // The ids of the committed summaries.
    assert_eq!(
        ReproduceKey::Case2 {
            reading: DvReading::EstimateOwn,
            method: Method::SkFacl,
            config: ConfigName::Default,
            seed: 0
        }
        .to_string(),
        "case2-estimate-own-sk-facl-default-s0"
    );
    assert_eq!(
        ReproduceKey::Fig17Kc {
            dv_percent: 5,
            seed: 2
        }
        .to_string(),
        "fig17-kc-dv05-s2"
    );
    for bad in [
        "case2-actuation-kc-s0",
        "fig17-kc-dv5-s2",
        "case2-actuation-sk-facl-paper-s01",
        "case2-actuation-kc-facl-paper-s0",
        "",
    ] {
        assert!(bad.parse::<ReproduceKey>().is_err(), "{bad}");
    }
}

#[test]
fn the_job_list_follows_the_options() {
    let options = ReproduceOptions {
        episodes: 10,
        seeds: 3,
        sweep_seeds: 2,
        evaluations: 5,
    };
    let jobs = jobs(&options).unwrap();
    // Case 1: 2; Case 2: 3 KC, 2 configs x 3 methods x 3 seeds under actuation
    // and 2 configs x 1 under each estimate reading; Case 3: 3, and per turning
    // reading 1 KC + 4 learning policies x 3 seeds; Fig. 17: 2 starts x (7 KC +
    // 2 SK-FACL).
    assert_eq!(jobs.len(), 2 + 3 + 18 + 4 + 3 + 2 * (1 + 4 * 3) + 18);
    for job in &jobs {
        assert_eq!(job.spec.scenario.pursuers.len(), 2);
        // Case 3's turning runs keep no learning curve.
        let turning = matches!(job.key, ReproduceKey::Case3Turn { .. });
        match job.spec.plan.training {
            Some(t) => {
                assert!(job.spec.method.learns());
                assert_eq!(
                    (t.episodes, t.eval_every, t.env_seed),
                    (10, if turning { None } else { Some(2) }, job.spec.seed)
                );
            }
            None => assert!(!job.spec.method.learns()),
        }
    }
    let mut none = options.clone();
    none.sweep_seeds = 0;
    assert!(matches!(
        super::jobs(&none),
        Err(Error::InvalidOption {
            field: "sweep_seeds",
            ..
        })
    ));
}

/// A result for every job of the quick reproduction without running it: the
/// comparison and the figures depend only on which runs exist and on their
/// distances (10 + the seed of the key for every pursuer, two greedy
/// evaluations).
fn fake_runs() -> Vec<RunResult> {
    jobs(&ReproduceOptions::quick())
        .unwrap()
        .iter()
        .map(|job| RunResult {
            episodes: job.spec.plan.episodes(),
            pursuers: vec![
                PursuerResult {
                    min_distance: 10.0 + seed_of(job.key) as f64,
                    min_distance_exact: 1.0,
                    time_of_min: 0.0,
                    captured_at: None,
                };
                2
            ],
            evaluations: [0, job.spec.plan.episodes()]
                .into_iter()
                .map(|episode| EvaluationPoint {
                    episode,
                    min_distance: vec![5.0, 6.0],
                    min_distance_exact: vec![1.0, 2.0],
                })
                .collect(),
            ..RunResult::of_job(job)
        })
        .collect()
}

fn fake_reproduction() -> Reproduction {
    Reproduction {
        episodes: 400,
        seeds: 2,
        sweep_seeds: 2,
        runs: fake_runs(),
        comparison: Vec::new(),
        files: Vec::new(),
    }
}

/// Every axis names its unit, in parentheses.
fn assert_units(figure: &Figure) {
    for panel in &figure.panels {
        for label in [&panel.x_label, &panel.y_label] {
            assert!(label.contains('(') && label.ends_with(')'), "{label:?}");
        }
    }
}

#[test]
fn learning_curves_give_each_method_a_colour_and_each_pursuer_a_line_style() {
    let figure = learning_curve_figure(&fake_reproduction(), ConfigName::Default).unwrap();
    let series = &figure.panels[0].series;
    // Three learning methods and knowledge control, two pursuers each.
    assert_eq!(series.len(), 8);
    let method = |s: &Series| s.label.split(' ').next().map(str::to_owned);
    let pursuer = |s: &Series| s.label.split(' ').nth(1).map(str::to_owned);
    for a in series {
        for b in series {
            assert_eq!(a.color == b.color, method(a) == method(b), "{a:?} {b:?}");
            assert_eq!(a.line_style == b.line_style, pursuer(a) == pursuer(b));
        }
    }
    assert_eq!(figure.panels[0].x_label, "training episodes");
    assert!(figure.panels[0].y_label.ends_with("(length units)"));
}

#[test]
fn the_sweep_figure_keeps_the_paper_configuration_off_its_linear_panel() {
    let figure = sweep_figure(&fake_reproduction()).unwrap();
    assert_units(&figure);
    let [linear, log] = &figure.panels[..] else {
        panic!("two panels: {}", figure.panels.len());
    };
    assert!(!linear.log_y && log.log_y);
    assert!(linear.series.iter().all(|s| !s.label.contains("paper")));
    assert_eq!(log.series.len(), linear.series.len() + 1);
    // Knowledge control's mean and range at every Delta v: seeds 0 and 1.
    let kc = &linear.series[0];
    assert_eq!(kc.ranges.len(), SWEEP_DV.len());
    for (&(x, lo, hi), dv) in kc.ranges.iter().zip(SWEEP_DV) {
        assert_eq!((x, lo, hi), (dv * 100.0, 10.0, 11.0));
    }
    // SK-FACL in its own colour, beside knowledge control's 30 % bar.
    for s in &log.series[1..] {
        assert_eq!(s.color, method_colour(Method::SkFacl));
        assert_ne!(s.color, kc.color);
        let offset = (s.points[0].0 - 30.0).abs();
        assert!((offset - 1.0).abs() < 1e-12, "{:?}", s.points);
    }
}

#[test]
fn every_paper_value_is_compared_and_a_missing_run_is_an_error() {
    let runs = fake_runs();
    let comparison = compare(&runs).unwrap();
    // Per configuration: Case 2 compares SK-FACL with itself and the paper's
    // FACL with both bases; Fig. 17's SK-FACL once.
    let expected: usize = PAPER_VALUES
        .iter()
        .map(|v| match v.measured {
            Measured::Case2Trained { method, .. } => 2 * method.ours().len(),
            Measured::Fig17SkFacl { .. } => 2,
            _ => 1,
        })
        .sum();
    assert_eq!(comparison.len(), expected);
    // Two seeds: the mean of 10 and 11, and their range.
    let sk = comparison
        .iter()
        .find(|c| c.quantity.starts_with("Case 2, SK-FACL") && c.reading.contains("paper"))
        .unwrap();
    assert_eq!((sk.ours, sk.ours_range), (10.5, Some((10.0, 11.0))));
    let without: Vec<RunResult> = runs
        .iter()
        .filter(|r| !matches!(r.key, ReproduceKey::Fig17SkFacl { .. }))
        .cloned()
        .collect();
    assert!(matches!(compare(&without), Err(Error::MissingRun { .. })));
}
