//! A learner of its own: a linear actor and critic, `a = w.s`, `V = v.s + c`, TD(0),
//! with Gaussian exploration drawn from the generator the trainer passes in.

use skfacl::facl::{Action, Learner, StandardNormal, Transition};
use skfacl::rand::RngCore;
use skfacl::rand::distr::Distribution;

/// Why [`LinearLearner`] refused a state or an update.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum LinearError {
    /// The state does not have one entry per weight.
    #[error("state has {got} entries, the learner has {expected}")]
    Dimension {
        /// Weights.
        expected: usize,
        /// Entries given.
        got: usize,
    },
    /// The TD error is not finite.
    #[error("the critic diverged (TD error {0})")]
    Diverged(f64),
    /// The learner's update budget is spent (see [`LinearLearner::with_budget`]).
    #[error("update budget of {updates} spent")]
    Budget {
        /// Updates allowed.
        updates: usize,
    },
}

/// The linear actor–critic.
#[derive(Debug, Clone, PartialEq)]
pub struct LinearLearner {
    /// Actor weights `w`.
    pub actor: Vec<f64>,
    /// Critic weights `v`.
    pub critic: Vec<f64>,
    /// Critic bias `c`.
    pub bias: f64,
    /// Updates made so far.
    pub updates: usize,
    budget: Option<usize>,
}

/// Critic rate.
const ALPHA: f64 = 0.05;
/// Actor rate.
const BETA: f64 = 0.01;
/// Discount.
const GAMMA: f64 = 0.9;
/// Exploration noise (rad).
const SIGMA: f64 = 0.2;
/// Largest correction of the guide's heading (rad).
const MAX_CORRECTION: f64 = 0.5;

impl LinearLearner {
    /// A learner for states of `dim` entries, all weights zero.
    pub fn new(dim: usize) -> Self {
        Self {
            actor: vec![0.0; dim],
            critic: vec![0.0; dim],
            bias: 0.0,
            updates: 0,
            budget: None,
        }
    }

    /// The same learner, failing with [`LinearError::Budget`] once it has made
    /// `updates` updates.
    pub fn with_budget(mut self, updates: usize) -> Self {
        self.budget = Some(updates);
        self
    }

    fn value(&self, s: &[f64]) -> f64 {
        self.bias + self.critic.iter().zip(s).map(|(v, x)| v * x).sum::<f64>()
    }
}

impl Learner for LinearLearner {
    type Error = LinearError;

    fn act(&mut self, state: &[f64], rng: &mut dyn RngCore) -> Result<Action, LinearError> {
        if state.len() != self.actor.len() {
            return Err(LinearError::Dimension {
                expected: self.actor.len(),
                got: state.len(),
            });
        }
        let greedy: f64 = self.actor.iter().zip(state).map(|(w, x)| w * x).sum();
        let greedy = greedy.clamp(-MAX_CORRECTION, MAX_CORRECTION);
        let noise: f64 = StandardNormal.sample(rng);
        Ok(Action {
            greedy,
            explored: greedy + SIGMA * noise,
        })
    }

    fn learn(&mut self, t: &Transition<'_>) -> Result<f64, LinearError> {
        if let Some(updates) = self.budget.filter(|&b| self.updates >= b) {
            return Err(LinearError::Budget { updates });
        }
        let next = if t.terminal {
            0.0
        } else {
            self.value(t.next_state)
        };
        let delta = t.reward + GAMMA * next - self.value(t.state);
        if !delta.is_finite() {
            return Err(LinearError::Diverged(delta));
        }
        let exploration = t.action.exploration();
        for ((w, v), x) in self.actor.iter_mut().zip(&mut self.critic).zip(t.state) {
            *w += BETA * delta * exploration * x;
            *v += ALPHA * delta * x;
        }
        self.bias += ALPHA * delta;
        self.updates += 1;
        Ok(delta)
    }
}
