//! A learner of its own: a table actor–critic over the sign pattern of the state
//! (one cell per orthant, `2^dim` cells), TD(0), with Gaussian exploration drawn
//! from the generator the trainer passes in.

use skfacl::facl::{Action, Learner, LearnerState, StandardNormal, Transition};
use skfacl::rand::RngCore;
use skfacl::rand::distr::Distribution;

/// Why [`TableLearner`] refused a state or an update.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum TableError {
    /// The state does not have the learner's length.
    #[error("state has {got} entries, the learner reads {expected}")]
    Dimension {
        /// Entries the learner reads.
        expected: usize,
        /// Entries given.
        got: usize,
    },
    /// The state has a NaN entry (it has no orthant).
    #[error("state entry {index} is NaN")]
    NotANumber {
        /// Its position.
        index: usize,
    },
    /// The TD error is not finite.
    #[error("the critic diverged (TD error {0})")]
    Diverged(f64),
    /// The learner's update budget is spent (see [`TableLearner::with_budget`]).
    #[error("update budget of {updates} spent")]
    Budget {
        /// Updates allowed.
        updates: usize,
    },
}

/// The table actor–critic: `a = w[cell(s)]`, `V = v[cell(s)]`.
#[derive(Debug, Clone, PartialEq)]
pub struct TableLearner {
    /// Actor table `w`, one correction per cell.
    pub actor: Vec<f64>,
    /// Critic table `v`, one value per cell.
    pub critic: Vec<f64>,
    /// Updates made so far.
    pub updates: usize,
    /// Rates, noise and the largest correction.
    pub rates: Rates,
    dim: usize,
    budget: Option<usize>,
}

/// The learner's rates, defaulting to those the tests train with.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rates {
    /// Critic rate.
    pub alpha: f64,
    /// Actor rate.
    pub beta: f64,
    /// Discount.
    pub gamma: f64,
    /// Exploration noise (rad).
    pub sigma: f64,
    /// Largest correction of the guide's heading (rad).
    pub max_correction: f64,
}

impl Default for Rates {
    fn default() -> Self {
        Self {
            alpha: 0.1,
            beta: 0.05,
            gamma: 0.9,
            sigma: 0.2,
            max_correction: 0.5,
        }
    }
}

impl TableLearner {
    /// A learner for states of `dim` entries (at most 16), all cells zero.
    pub fn new(dim: usize) -> Self {
        let dim = dim.min(16);
        Self {
            actor: vec![0.0; 1 << dim],
            critic: vec![0.0; 1 << dim],
            updates: 0,
            rates: Rates::default(),
            dim,
            budget: None,
        }
    }

    /// The same learner, failing with [`TableError::Budget`] once it has made
    /// `updates` updates.
    pub fn with_budget(mut self, updates: usize) -> Self {
        self.budget = Some(updates);
        self
    }

    /// The cell of `state`: bit `i` set where entry `i` is positive.
    ///
    /// # Errors
    /// [`TableError::Dimension`], [`TableError::NotANumber`].
    pub fn cell(&self, state: &[f64]) -> Result<usize, TableError> {
        if state.len() != self.dim {
            return Err(TableError::Dimension {
                expected: self.dim,
                got: state.len(),
            });
        }
        state.iter().enumerate().try_fold(0, |cell, (index, &x)| {
            if x.is_nan() {
                Err(TableError::NotANumber { index })
            } else {
                Ok(cell | usize::from(x > 0.0) << index)
            }
        })
    }
}

impl Learner for TableLearner {
    type Error = TableError;

    fn act(&mut self, state: &[f64], rng: &mut dyn RngCore) -> Result<Action, TableError> {
        let greedy = self.actor[self.cell(state)?];
        let noise: f64 = StandardNormal.sample(rng);
        Ok(Action {
            greedy,
            explored: greedy + self.rates.sigma * noise,
        })
    }

    fn learn(&mut self, t: &Transition<'_>) -> Result<f64, TableError> {
        if let Some(updates) = self.budget.filter(|&b| self.updates >= b) {
            return Err(TableError::Budget { updates });
        }
        let here = self.cell(t.state)?;
        let ahead = match t.terminal {
            true => 0.0,
            false => self.critic[self.cell(t.next_state)?],
        };
        let Rates {
            alpha,
            beta,
            gamma,
            max_correction,
            ..
        } = self.rates;
        let delta = t.reward + gamma * ahead - self.critic[here];
        if !delta.is_finite() {
            return Err(TableError::Diverged(delta));
        }
        self.critic[here] += alpha * delta;
        let corrected = self.actor[here] + beta * delta * t.action.exploration();
        self.actor[here] = corrected.clamp(-max_correction, max_correction);
        self.updates += 1;
        Ok(delta)
    }

    /// The state's length, so that a composition refuses another feature map.
    fn num_inputs(&self) -> Option<usize> {
        Some(self.dim)
    }

    /// The actor's and the critic's tables (the update count and the budget are
    /// not learned, so they are not saved).
    fn state(&self) -> Option<LearnerState> {
        Some(LearnerState::new(vec![
            self.actor.clone(),
            self.critic.clone(),
        ]))
    }

    /// Takes a state of two tables of one value per cell.
    fn set_state(&mut self, state: &LearnerState) -> bool {
        match state.parts() {
            [actor, critic]
                if actor.len() == self.actor.len() && critic.len() == self.critic.len() =>
            {
                self.actor.clone_from(actor);
                self.critic.clone_from(critic);
                true
            }
            _ => false,
        }
    }
}
