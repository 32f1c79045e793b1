//! Learners for the compositions: no learning (knowledge control), FACL, and a
//! runtime choice between them.

use rand::RngCore;
use skfacl_facl::{Action, Facl, FaclLambda, Learner, LearnerState, Transition};

/// The learner that adds nothing and learns nothing: `SkFacl<G, NoLearning>` is
/// knowledge control, the guide law alone.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct NoLearning;

impl Learner for NoLearning {
    type Error = std::convert::Infallible;

    #[inline]
    fn act(&mut self, _state: &[f64], _rng: &mut dyn RngCore) -> Result<Action, Self::Error> {
        Ok(Action::greedy(0.0))
    }

    #[inline]
    fn learn(&mut self, _transition: &Transition<'_>) -> Result<f64, Self::Error> {
        Ok(0.0)
    }

    /// Nothing learned: the empty state.
    fn state(&self) -> Option<LearnerState> {
        Some(LearnerState::default())
    }

    /// Takes the empty state only.
    fn set_state(&mut self, state: &LearnerState) -> bool {
        state.parts().is_empty()
    }
}

/// A runtime choice of learner, so that one agent type covers every method.
// One value per pursuer, stepped in the hot loop: keeping FACL inline avoids a
// pointer chase per step, and the few bytes wasted on `None` do not matter.
#[allow(clippy::large_enum_variant)]
#[derive(Debug, Clone)]
#[non_exhaustive]
pub enum AnyLearner {
    /// No learning (knowledge control).
    None(NoLearning),
    /// One-step fuzzy actor–critic (the paper's FACL).
    Facl(Facl),
    /// Fuzzy actor–critic with eligibility traces, FACL(lambda): the same learner,
    /// built from a configuration with traces.
    FaclLambda(FaclLambda),
}

impl AnyLearner {
    /// The FACL learner inside, if any.
    pub fn as_facl(&self) -> Option<&Facl> {
        match self {
            AnyLearner::Facl(f) | AnyLearner::FaclLambda(f) => Some(f),
            AnyLearner::None(_) => None,
        }
    }
}

impl Learner for AnyLearner {
    type Error = skfacl_facl::Error;

    #[inline]
    fn act(&mut self, state: &[f64], rng: &mut dyn RngCore) -> Result<Action, Self::Error> {
        match self {
            AnyLearner::None(_) => Ok(Action::greedy(0.0)),
            AnyLearner::Facl(l) => l.act(state, rng),
            AnyLearner::FaclLambda(l) => l.act(state, rng),
        }
    }

    #[inline]
    fn learn(&mut self, transition: &Transition<'_>) -> Result<f64, Self::Error> {
        match self {
            AnyLearner::None(_) => Ok(0.0),
            AnyLearner::Facl(l) => l.learn(transition),
            AnyLearner::FaclLambda(l) => l.learn(transition),
        }
    }

    fn start_episode(&mut self) {
        match self {
            AnyLearner::None(_) => {}
            AnyLearner::Facl(l) => l.start_episode(),
            AnyLearner::FaclLambda(l) => l.start_episode(),
        }
    }

    fn num_inputs(&self) -> Option<usize> {
        match self {
            AnyLearner::None(l) => l.num_inputs(),
            AnyLearner::Facl(l) => l.num_inputs(),
            AnyLearner::FaclLambda(l) => l.num_inputs(),
        }
    }

    fn state(&self) -> Option<LearnerState> {
        match self {
            AnyLearner::None(l) => l.state(),
            AnyLearner::Facl(l) => l.state(),
            AnyLearner::FaclLambda(l) => l.state(),
        }
    }

    fn set_state(&mut self, state: &LearnerState) -> bool {
        match self {
            AnyLearner::None(l) => l.set_state(state),
            AnyLearner::Facl(l) => l.set_state(state),
            AnyLearner::FaclLambda(l) => l.set_state(state),
        }
    }
}
