//! The list of the reproduction's runs, in the order their results are
//! assembled, and the perturbed starts of the Fig. 17 sweep.

use super::ReproduceOptions;
use super::key::{ConfigName, LEARNING_METHODS, READINGS, ReproduceKey};
use crate::Error;
use crate::run::RunSpec;
use crate::sweep::Job;
use sk_facl::{LearningConfig, Method};
use skfacl_pursuit_game::{DvReading, Scenario};

/// Deterministic perturbation of every start position (uniform in `+-position`) and
/// heading (`+-heading` rad) from `seed` (SplitMix64): what varies between the seeds
/// of the Fig. 17 sweep.
pub fn perturbed(scenario: &Scenario, seed: u64, position: f64, heading: f64) -> Scenario {
    let mut state = seed ^ 0xA076_1D64_78BD_642F;
    let mut uniform = move || {
        state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = state;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^= z >> 31;
        // 53 random bits -> [-1, 1).
        2.0 * ((z >> 11) as f64 / (1u64 << 53) as f64) - 1.0
    };
    let mut s = scenario.clone();
    s.evader.position.x += position * uniform();
    s.evader.position.y += position * uniform();
    s.evader.heading += heading * uniform();
    for p in &mut s.pursuers {
        p.position.x += position * uniform();
        p.position.y += position * uniform();
        p.heading += heading * uniform();
    }
    s
}

/// Position perturbation of the Fig. 17 seeds (per axis).
pub const SWEEP_POSITION_NOISE: f64 = 100.0;
/// Heading perturbation of the Fig. 17 seeds (rad).
pub const SWEEP_HEADING_NOISE: f64 = 0.05;
/// Delta v values of the Fig. 17 sweep.
pub const SWEEP_DV: [f64; 7] = [0.0, 0.05, 0.10, 0.15, 0.20, 0.25, 0.30];

/// Delta v in percent, as the keys of Fig. 17 name it.
pub(super) fn percent(dv: f64) -> u32 {
    (dv * 100.0).round() as u32
}

/// Every job of the reproduction, in a fixed order.
///
/// # Errors
/// [`Error::InvalidOption`] ([`ReproduceOptions::check`]).
pub fn jobs(options: &ReproduceOptions) -> Result<Vec<Job<ReproduceKey>>, Error> {
    options.check()?;
    let episodes = options.episodes;
    let eval_every = Some((episodes / options.evaluations).max(1));
    let mut jobs = Vec::new();
    let kc = |key, scenario, record| Job {
        key,
        spec: RunSpec::new(
            scenario,
            Method::KnowledgeControl,
            LearningConfig::paper(),
            0,
        )
        .with_record(record),
    };
    let learn = |key, scenario, method, config: ConfigName, seed, record| Job {
        key,
        spec: RunSpec::new(scenario, method, config.config(), seed)
            .trained(episodes, eval_every)
            .with_record(record),
    };

    // Case 1 (Figs. 9, 10): knowledge control without and with the speed error.
    for speed_error in [false, true] {
        let scenario = if speed_error {
            Scenario::case1().with_speed_error(DvReading::Actuation, 0.3)
        } else {
            Scenario::case1()
        };
        jobs.push(kc(ReproduceKey::Case1Kc { speed_error }, scenario, true));
    }

    // Case 2 (Figs. 11-15), with every Delta v reading side by side; the learning
    // methods and seeds in full under the actuation reading, SK-FACL on one seed
    // under the others.
    for reading in READINGS {
        let scenario = Scenario::case2().with_speed_error(reading, 0.3);
        jobs.push(kc(
            ReproduceKey::Case2Kc { reading },
            scenario.clone(),
            true,
        ));
        let (methods, seeds): (&[Method], usize) = if reading == DvReading::Actuation {
            (&LEARNING_METHODS, options.seeds)
        } else {
            (&[Method::SkFacl], 1)
        };
        for config in ConfigName::ALL {
            for &method in methods {
                for seed in 0..seeds as u64 {
                    let key = ReproduceKey::Case2 {
                        reading,
                        method,
                        config,
                        seed,
                    };
                    jobs.push(learn(
                        key,
                        scenario.clone(),
                        method,
                        config,
                        seed,
                        seed == 0,
                    ));
                }
            }
        }
    }

    // Case 3 (Fig. 16): the smart evader; then both readings of a turning evader,
    // every method (crate::case3).
    jobs.push(kc(ReproduceKey::Case3Kc, Scenario::case3(), true));
    for config in ConfigName::ALL {
        let key = ReproduceKey::Case3 { config, seed: 0 };
        jobs.push(learn(
            key,
            Scenario::case3(),
            Method::SkFacl,
            config,
            0,
            true,
        ));
    }
    jobs.extend(crate::reproduce::case3::jobs(episodes, options.seeds));

    // Fig. 17: P1's minimum distance against Delta v, over perturbed starts.
    for seed in 0..options.sweep_seeds as u64 {
        let start = perturbed(
            &Scenario::case2(),
            seed,
            SWEEP_POSITION_NOISE,
            SWEEP_HEADING_NOISE,
        );
        for dv in SWEEP_DV {
            let scenario = start.clone().with_speed_error(DvReading::Actuation, dv);
            let key = ReproduceKey::Fig17Kc {
                dv_percent: percent(dv),
                seed,
            };
            jobs.push(kc(key, scenario, false));
        }
        for config in ConfigName::ALL {
            let scenario = start.clone().with_speed_error(DvReading::Actuation, 0.3);
            let key = ReproduceKey::Fig17SkFacl { config, seed };
            jobs.push(learn(key, scenario, Method::SkFacl, config, seed, false));
        }
    }
    Ok(jobs)
}
