//! What a batch asks of a team: its learners on the bank's lanes, and its steps
//! with them.

use super::{Bank, LaneLearner};
use crate::Error;
use crate::agent::{Mode, SkFacl};
use crate::features::FeatureMap;
use crate::reward::Reward;
use crate::train::{TrainEnvironment, evaluate};
use skfacl_apollonius::GuideLaw;
use skfacl_facl::Facl;

/// A team that trains in a batch on environment `E`: every [`SkFacl`] whose
/// guide is a [`GuideLaw`], whose learners are [`LaneLearner`]s and whose
/// features and reward read `E`'s observation. Implemented by the crate only.
pub trait BatchTeam<E: TrainEnvironment>: OnLanes<E> {}

impl<E: TrainEnvironment, T: OnLanes<E>> BatchTeam<E> for T {}

/// The team's side of a batch (the bank is the batch's lanes; run `r` is the
/// team's run).
pub trait OnLanes<E: TrainEnvironment> {
    /// The number of learning agents.
    fn team_size(&self) -> usize;
    /// Agent `i`'s learner, if it can go on a lane.
    fn lane_learner(&self, i: usize) -> Option<&Facl>;
    /// The index of the first learning agent in the environment.
    fn first_agent(&self) -> usize;
    /// The steps of the current episode so far.
    fn steps(&self) -> usize;
    /// Writes run `r`'s lanes back into the learners.
    fn store(&mut self, bank: &Bank, r: usize) -> Result<(), Error>;
    /// Reads the learners into run `r`'s lanes again (after anything outside the
    /// batch may have changed them).
    fn reload(&self, bank: &mut Bank, r: usize);
    /// Starts an episode from `seed`: reset, guide, features, rewards and the
    /// first actions from the lanes.
    fn begin(&mut self, bank: &mut Bank, r: usize, env: &mut E, seed: u64) -> Result<(), Error>;
    /// One step: the environment moves, the lanes learn, the next actions are
    /// chosen; true when the episode is over.
    fn step(&mut self, bank: &mut Bank, r: usize, env: &mut E) -> Result<bool, Error>;
    /// A greedy evaluation episode from `seed` on the team's own learners.
    fn evaluate(&mut self, env: &mut E, seed: u64) -> Result<E::Metrics, Error>;
}

impl<E, G, L, F, R> OnLanes<E> for SkFacl<G, L, F, R>
where
    E: TrainEnvironment,
    G: GuideLaw,
    L: LaneLearner,
    F: FeatureMap<E::Observation>,
    R: Reward<E::Observation>,
{
    fn team_size(&self) -> usize {
        self.num_agents()
    }

    fn lane_learner(&self, i: usize) -> Option<&Facl> {
        self.agents[i].learner.lane()
    }

    fn first_agent(&self) -> usize {
        SkFacl::first_agent(self)
    }

    fn steps(&self) -> usize {
        SkFacl::steps(self)
    }

    fn store(&mut self, bank: &Bank, r: usize) -> Result<(), Error> {
        let first = SkFacl::first_agent(self);
        for (i, a) in self.agents.iter_mut().enumerate() {
            if let Some(facl) = a.learner.lane_mut() {
                bank.lanes
                    .store(bank.first[r] + i, facl)
                    .map_err(|e| Error::learner(first + i, e))?;
            }
        }
        Ok(())
    }

    fn reload(&self, bank: &mut Bank, r: usize) {
        for (i, a) in self.agents.iter().enumerate() {
            if let Some(facl) = a.learner.lane() {
                bank.lanes.reload(bank.first[r] + i, facl);
            }
        }
    }

    fn begin(&mut self, bank: &mut Bank, r: usize, env: &mut E, seed: u64) -> Result<(), Error> {
        self.reset_episode(env, seed, Mode::Train)?;
        for i in 0..self.num_agents() {
            bank.lanes.start_episode(bank.first[r] + i);
        }
        act(self, bank, r)
    }

    fn step(&mut self, bank: &mut Bank, r: usize, env: &mut E) -> Result<bool, Error> {
        let step = env.step(self.headings()).map_err(Error::env)?;
        let done = self.observe(&step, Mode::Train)?;
        let (lanes, first) = (&mut bank.lanes, bank.first[r]);
        self.learn_pending(|i, _, transition| lanes.learn(first + i, transition))?;
        if done {
            self.finish_step(true, Mode::Train)?;
        } else {
            self.swap_states();
            act(self, bank, r)?;
        }
        Ok(done)
    }

    fn evaluate(&mut self, env: &mut E, seed: u64) -> Result<E::Metrics, Error> {
        evaluate(self, env, seed, Mode::Greedy)
    }
}

/// Run `r`'s actions from its lanes.
fn act<G: GuideLaw, L: LaneLearner, F, R>(
    team: &mut SkFacl<G, L, F, R>,
    bank: &mut Bank,
    r: usize,
) -> Result<(), Error> {
    let first = team.first_agent();
    for i in 0..team.agents.len() {
        let a = &mut team.agents[i];
        let action = bank
            .lanes
            .act(bank.first[r] + i, &a.state, &mut a.rng)
            .map_err(|e| Error::learner(first + i, e))?;
        team.set_action(i, action, Mode::Train)?;
    }
    Ok(())
}
