//! Shared proptest strategies and helpers.

use proptest::prelude::*;
use skfacl_facl::{Error, Facl, FaclParams, FaclValidParams, Update};
use skfacl_fuzzy::FuzzyInference;
use skfacl_fuzzy::{Partition, RuleGrid};

/// A partition with 2..=5 sets, uniform or with irregular peaks.
pub fn partition() -> impl Strategy<Value = Partition> {
    let uniform = (-5.0..5.0f64, 0.5..10.0f64, 2usize..=5)
        .prop_map(|(lo, width, n)| Partition::uniform(lo, lo + width, n).expect("valid"));
    let irregular =
        (-5.0..5.0f64, prop::collection::vec(0.1..4.0f64, 1..=4)).prop_map(|(start, gaps)| {
            let mut peaks = vec![start];
            for g in gaps {
                let last = *peaks.last().expect("non-empty");
                peaks.push(last + g);
            }
            Partition::from_peaks(peaks).expect("increasing")
        });
    prop_oneof![uniform, irregular]
}

/// A grid of 1..=3 inputs.
pub fn grid() -> impl Strategy<Value = RuleGrid> {
    prop::collection::vec(partition(), 1..=3).prop_map(|p| RuleGrid::new(p).expect("valid"))
}

/// A state component: mostly inside the partitions, sometimes far outside.
pub fn component() -> impl Strategy<Value = f64> {
    prop_oneof![8 => -8.0..8.0f64, 1 => -1e3..1e3f64, 1 => Just(f64::INFINITY)]
}

/// A grid, its consequents and two states, as [`setup`] draws them.
#[derive(Debug, Clone)]
pub struct Setup {
    /// The rule grid.
    pub grid: RuleGrid,
    /// Actor consequents, one per rule.
    pub actor: Vec<f64>,
    /// Critic consequents, one per rule.
    pub critic: Vec<f64>,
    /// A state.
    pub s: Vec<f64>,
    /// A next state.
    pub s_next: Vec<f64>,
}

impl Setup {
    /// A learner on the grid, with these consequents and `params`.
    pub fn learner(&self, params: FaclValidParams) -> Facl {
        Facl::with_consequents(self.grid.clone(), params, &self.actor, &self.critic)
            .expect("consequents sized by the grid")
    }
}

/// A grid, its consequents (actor, critic) and two states.
pub fn setup() -> impl Strategy<Value = Setup> {
    grid().prop_flat_map(|g| {
        let (k, m) = (
            skfacl_fuzzy::FuzzyInference::num_inputs(&g),
            skfacl_fuzzy::FuzzyInference::num_rules(&g),
        );
        (
            Just(g),
            prop::collection::vec(-2.0..2.0f64, m),
            prop::collection::vec(-5.0..5.0f64, m),
            prop::collection::vec(component(), k),
            prop::collection::vec(component(), k),
        )
            .prop_map(|(grid, actor, critic, s, s_next)| Setup {
                grid,
                actor,
                critic,
                s,
                s_next,
            })
    })
}

/// Valid hyperparameters with test-sized rates.
pub fn params() -> impl Strategy<Value = FaclValidParams> {
    (0.001..0.9f64, 0.001..0.9f64, 0.0..=1.0f64, 0.0..1.0f64).prop_map(
        |(alpha, beta, gamma, sigma)| {
            FaclParams::default()
                .with_critic_rate(alpha)
                .with_actor_rate(beta)
                .with_gamma(gamma)
                .with_sigma(sigma)
                .check()
                .expect("valid by construction")
        },
    )
}

/// Bit patterns of a slice, for exact comparisons.
pub fn bits(values: &[f64]) -> Vec<u64> {
    values.iter().map(|v| v.to_bits()).collect()
}

/// The bits of a learner's actor and critic consequents, to compare learners
/// exactly.
pub fn consequent_bits<F: FuzzyInference, U: Update>(facl: &Facl<F, U>) -> (Vec<u64>, Vec<u64>) {
    (bits(facl.actor()), bits(facl.critic()))
}

/// Asserts that `result` is the error for an actor of 26 consequents where the
/// paper's grid has 27 rules.
#[track_caller]
pub fn assert_short_actor<T: std::fmt::Debug>(result: Result<T, Error>) {
    match result {
        Err(Error::ConsequentLength {
            what: "actor",
            expected: 27,
            got: 26,
        }) => {}
        other => panic!("{other:?}"),
    }
}
