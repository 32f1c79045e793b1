//! Learning configurations that more than one experiment draws or names: the
//! random candidates of the tuning searches and the short names of rewards.

use rand::Rng;
use rand_chacha::ChaCha8Rng;
use sk_facl::{
    AngleFeature, FeatureParams, LearningConfig, MissMeasure, RewardParams, TraceParams,
};
use skfacl_facl::{FaclParams, TraceKind};

/// One of `options`, drawn uniformly from `rng`.
pub(crate) fn choose<T: Copy>(rng: &mut ChaCha8Rng, options: &[T]) -> T {
    options[rng.random_range(0..options.len())]
}

/// Draws one candidate configuration.
pub fn random_config(rng: &mut ChaCha8Rng) -> LearningConfig {
    let rate = choose(rng, &[0.002, 0.005, 0.01, 0.02, 0.05, 0.1, 0.2]);
    let actor_ratio = choose(rng, &[0.25, 0.5, 1.0]);
    let gamma = choose(rng, &[0.9, 0.95, 0.99, 1.0]);
    let sigma = choose(rng, &[0.01, 0.02, 0.05, 0.1, 0.2]);
    let traces = match rng.random_range(0..4) {
        0 => None,
        _ => Some(TraceParams {
            lambda: choose(rng, &[0.5, 0.8, 0.9, 0.95, 0.99, 1.0]),
            kind: choose(rng, &[TraceKind::Accumulating, TraceKind::Replacing]),
        }),
    };
    let reward = match rng.random_range(0..3) {
        0 => RewardParams::ZemShaping {
            scale: choose(rng, &[0.01, 0.05, 0.2]),
            stop_at_pass: false,
        },
        1 => RewardParams::TerminalMiss {
            scale: choose(rng, &[0.001, 0.01, 0.05]),
            miss: choose(rng, &[MissMeasure::Sampled, MissMeasure::Exact]),
        },
        _ => RewardParams::default(),
    };
    let angle = choose(rng, &[AngleFeature::Heading, AngleFeature::LineOfSight]);
    let mut config = LearningConfig::paper();
    config.facl = FaclParams::paper()
        .with_critic_rate(rate)
        .with_actor_rate(rate * actor_ratio)
        .with_gamma(gamma)
        .with_sigma(sigma);
    config.traces = traces;
    config.reward = reward;
    config.features = FeatureParams {
        angle,
        ..FeatureParams::default()
    };
    config
}

/// Short description of a reward configuration.
pub fn reward_name(reward: &RewardParams) -> String {
    match reward {
        RewardParams::Paper(_) => String::from("eq. 25"),
        RewardParams::TerminalMiss { scale, miss } => format!(
            "terminal miss x{scale} ({})",
            match miss {
                MissMeasure::Sampled => "sampled",
                MissMeasure::Exact => "exact",
            }
        ),
        RewardParams::ZemShaping {
            scale,
            stop_at_pass,
        } => format!(
            "ZEM shaping x{scale}{}",
            if *stop_at_pass { " until the pass" } else { "" }
        ),
        RewardParams::MissPotential { scale, miss } => format!(
            "miss potential x{scale} ({})",
            match miss {
                MissMeasure::Sampled => "sampled",
                MissMeasure::Exact => "exact",
            }
        ),
    }
}

/// `config` undiscounted (gamma = 1) with accumulating eligibility traces of
/// `lambda`.
pub(crate) fn undiscounted_accumulating(config: &mut LearningConfig, lambda: f64) {
    config.facl = config.facl.with_gamma(1.0);
    config.traces = Some(TraceParams {
        lambda,
        kind: TraceKind::Accumulating,
    });
}
