//! The mixed team: one seat flown by the facade's `Facl` over [`RampFis`], one by
//! the [`TableLearner`], both boxed behind one error type.

use crate::ramp::RampFis;
use crate::table::{TableError, TableLearner};
use skfacl::facl::{
    Action, Error as FaclError, Facl, FaclParams, Learner, LearnerState, Transition,
};
use skfacl::rand::RngCore;

/// A crew member's error: the learner of each seat, typed.
#[derive(Debug, thiserror::Error)]
pub enum CrewError {
    /// The fuzzy seat's learner (the facade's `Facl`) failed.
    #[error(transparent)]
    Fuzzy(#[from] FaclError),
    /// The table seat's learner failed.
    #[error(transparent)]
    Table(#[from] TableError),
}

/// A learner whose errors become [`CrewError`]s, so that learners of different
/// types share a team; its input count and saved state are the learner's (so a
/// crew is checked by `SkFacl::try_new` and guarded by `train_guarded`).
#[derive(Debug, Clone)]
pub struct Seat<L>(pub L);

impl<L> Learner for Seat<L>
where
    L: Learner,
    CrewError: From<L::Error>,
{
    type Error = CrewError;

    fn act(&mut self, state: &[f64], rng: &mut dyn RngCore) -> Result<Action, CrewError> {
        Ok(self.0.act(state, rng)?)
    }

    fn learn(&mut self, transition: &Transition<'_>) -> Result<f64, CrewError> {
        Ok(self.0.learn(transition)?)
    }

    fn start_episode(&mut self) {
        self.0.start_episode();
    }

    fn num_inputs(&self) -> Option<usize> {
        self.0.num_inputs()
    }

    fn state(&self) -> Option<LearnerState> {
        self.0.state()
    }

    fn set_state(&mut self, state: &LearnerState) -> bool {
        self.0.set_state(state)
    }
}

/// A team of learners chosen at run time (a boxed learner is snapshotted through
/// its saved state, so the crew can be guarded).
pub type Crew = Vec<Box<dyn Learner<Error = CrewError>>>;

/// The fuzzy learner of the first seat: `Facl` over a [`RampFis`] of `inputs`
/// inputs.
///
/// # Errors
/// The facade's parameter check.
pub fn fuzzy_seat(inputs: usize) -> Result<Facl<RampFis>, FaclError> {
    let params = FaclParams::default()
        .with_critic_rate(0.05)
        .with_actor_rate(0.01)
        .with_sigma(0.2)
        .check()?;
    Ok(Facl::new(RampFis::new(inputs), params))
}

/// Tug 0 flown by [`fuzzy_seat`], tug 1 by `table`.
///
/// # Errors
/// As [`fuzzy_seat`].
pub fn crew(inputs: usize, table: TableLearner) -> Result<Crew, FaclError> {
    Ok(vec![
        Box::new(Seat(fuzzy_seat(inputs)?)),
        Box::new(Seat(table)),
    ])
}
