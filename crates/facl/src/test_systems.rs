//! Small fuzzy systems shared by the unit tests of the learner, the core and the
//! traces.

use skfacl_fuzzy::{Firing, FuzzyInference, RuleGrid};

use crate::{Action, Error, FaclParams, FaclValidParams, Quantity};

/// One input with peaks -1, 0, 1 (three rules): hand-computable firings.
pub(crate) fn grid1() -> RuleGrid {
    RuleGrid::uniform(&[(-1.0, 1.0)], 3).unwrap()
}

/// A system that lists every fired rule twice, each with half its strength: the
/// same TSK output, but an update must cope with repeated indices.
#[derive(Debug)]
pub(crate) struct Doubled(pub(crate) RuleGrid);

impl FuzzyInference for Doubled {
    fn num_inputs(&self) -> usize {
        self.0.num_inputs()
    }
    fn num_rules(&self) -> usize {
        self.0.num_rules()
    }
    fn max_fired(&self) -> usize {
        2 * self.0.max_fired()
    }
    fn fire(&self, inputs: &[f64], firing: &mut Firing) -> Result<(), skfacl_fuzzy::Error> {
        let mut single = self.0.new_firing();
        self.0.fire(inputs, &mut single)?;
        firing.reset(self.0.num_rules());
        for &(l, phi) in single.rules() {
            firing.push(l, phi / 2.0)?;
            firing.push(l, phi / 2.0)?;
        }
        Ok(())
    }
}

/// Asserts that `result` is the [`Error::Diverged`] of `quantity` at `index`, with
/// the value `+inf`.
#[track_caller]
pub(crate) fn assert_diverged_to_infinity<T: std::fmt::Debug>(
    result: Result<T, Error>,
    quantity: Quantity,
    index: Option<usize>,
) {
    match result {
        Err(Error::Diverged {
            quantity: q,
            index: i,
            value,
        }) if q == quantity && i == index => {
            assert!(value.is_infinite() && value > 0.0, "{value}");
        }
        other => panic!("{other:?}"),
    }
}

/// Both learning rates 1/2, the other parameters at their defaults.
pub(crate) fn half_rates() -> FaclValidParams {
    FaclParams::default()
        .with_critic_rate(0.5)
        .with_actor_rate(0.5)
        .check()
        .unwrap()
}

/// An exploration of `1e300` from a greedy action of zero: with a reward of
/// `1e300`, `delta` is finite but `beta delta eps` overflows.
pub(crate) fn huge_exploration() -> Action {
    Action {
        greedy: 0.0,
        explored: 1e300,
    }
}

/// Critic rate 0.3, actor rate 0.2 and `sigma = 0.3`: learners that explore and
/// move fast, for comparing two implementations over many steps.
pub(crate) fn exploring() -> FaclValidParams {
    FaclParams::default()
        .with_critic_rate(0.3)
        .with_actor_rate(0.2)
        .with_sigma(0.3)
        .check()
        .unwrap()
}
