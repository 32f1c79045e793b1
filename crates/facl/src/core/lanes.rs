//! Many one-step FACL learners over one rule grid, advanced together: the learner
//! side of a batch of independent training runs.

use rand::Rng;
use skfacl_fuzzy::{Firing, FuzzyInference, RuleGrid};

use super::guard::{Guard, max_abs};
use super::step::UpdateStep;
use super::{checked_exploration, explored_action, same_bits, td_error};
use crate::{Action, Error, Facl, FaclValidParams, OneStep, TraceKind, Transition, Update};

/// `lanes` one-step fuzzy actor–critic learners that share one [`RuleGrid`] (its
/// shape and its partitions), each with its own consequents, hyperparameters and
/// divergence guard.
///
/// Lane `j` computes exactly what a [`Facl`] with the same consequents and
/// parameters computes, in the same order: [`act`](Self::act) and
/// [`learn`](Self::learn) on lane `j` give the bits of
/// [`Learner::act`](crate::Learner::act) and [`Learner::learn`](crate::Learner::learn)
/// on that learner, whatever the number of lanes. Learners with eligibility traces
/// are not taken (see [`from_learners`](Self::from_learners)).
///
/// The consequents are stored lane after lane (`lane * rules + rule`), so that a
/// lane's weights are one slice.
#[derive(Debug, Clone)]
pub struct FaclLanes {
    grid: RuleGrid,
    rules: usize,
    inputs: usize,
    params: Vec<FaclValidParams>,
    actor: Vec<f64>,
    critic: Vec<f64>,
    guards: Vec<Guard>,
    /// The firing of `fired_state[j]` (valid when `fired[j]`).
    firing: Vec<Firing>,
    fired_state: Vec<f64>,
    fired: Vec<bool>,
    /// Scratch firing of a transition's next state.
    next: Firing,
    /// `V(s)` kept by the last `act` for the following `learn`.
    value: Vec<Option<f64>>,
}

impl FaclLanes {
    /// The lanes of `learners`, in order, or `None` when they cannot share lanes:
    /// no learner, grids that differ, or a learner with eligibility traces.
    pub fn from_learners(learners: &[&Facl]) -> Option<Self> {
        let first = learners.first()?;
        let grid = first.fis().clone();
        if learners
            .iter()
            .any(|l| l.fis() != &grid || l.params().trace() != TraceKind::None)
        {
            return None;
        }
        let (rules, inputs, lanes) = (grid.num_rules(), grid.num_inputs(), learners.len());
        let mut this = Self {
            firing: (0..lanes).map(|_| grid.new_firing()).collect(),
            next: grid.new_firing(),
            rules,
            inputs,
            params: learners.iter().map(|l| *l.params()).collect(),
            actor: vec![0.0; lanes * rules],
            critic: vec![0.0; lanes * rules],
            guards: vec![Guard::default(); lanes],
            fired_state: vec![0.0; lanes * inputs],
            fired: vec![false; lanes],
            value: vec![None; lanes],
            grid,
        };
        for (j, learner) in learners.iter().enumerate() {
            this.load(j, learner);
        }
        Some(this)
    }

    /// Number of lanes.
    pub fn lanes(&self) -> usize {
        self.params.len()
    }

    /// The shared rule grid.
    pub fn grid(&self) -> &RuleGrid {
        &self.grid
    }

    /// Lane `j`'s actor consequents.
    pub fn actor(&self, j: usize) -> &[f64] {
        &self.actor[j * self.rules..(j + 1) * self.rules]
    }

    /// Lane `j`'s critic consequents.
    pub fn critic(&self, j: usize) -> &[f64] {
        &self.critic[j * self.rules..(j + 1) * self.rules]
    }

    /// Copies `learner`'s consequents and parameters into lane `j` (the learner's
    /// grid must be the lanes' grid: checked by [`from_learners`](Self::from_learners)
    /// and by [`reload`](Self::reload)).
    fn load(&mut self, j: usize, learner: &Facl) {
        let range = j * self.rules..(j + 1) * self.rules;
        self.actor[range.clone()].copy_from_slice(learner.actor());
        self.critic[range].copy_from_slice(learner.critic());
        self.params[j] = *learner.params();
        self.guards[j].actor = max_abs(learner.actor());
        self.guards[j].critic = max_abs(learner.critic());
        self.fired[j] = false;
        self.value[j] = None;
    }

    /// Copies `learner` (changed from outside, for example restored by a guard)
    /// into lane `j` again; false, with the lane unchanged, when its grid differs
    /// or it has traces.
    pub fn reload(&mut self, j: usize, learner: &Facl) -> bool {
        if learner.fis() != &self.grid || learner.params().trace() != TraceKind::None {
            return false;
        }
        self.load(j, learner);
        true
    }

    /// Writes lane `j`'s consequents back into `learner`.
    ///
    /// # Errors
    /// As [`Facl::set_actor`] (a learner of another grid).
    pub fn store(&self, j: usize, learner: &mut Facl) -> Result<(), Error> {
        learner.set_actor(self.actor(j))?;
        learner.set_critic(self.critic(j))
    }

    /// Starts an episode on lane `j` (a learner without traces keeps nothing
    /// from the last one but its consequents).
    pub fn start_episode(&mut self, j: usize) {
        self.value[j] = None;
    }

    /// [`Learner::act`](crate::Learner::act) of lane `j`: the greedy TSK output
    /// and the output explored with `rng`'s standard normal (eq. 8).
    ///
    /// # Errors
    /// As [`Facl`]'s `act`: a state the grid refuses, or a non-finite action.
    #[inline]
    pub fn act<R: Rng + ?Sized>(
        &mut self,
        j: usize,
        state: &[f64],
        rng: &mut R,
    ) -> Result<Action, Error> {
        self.fire_cached(j, state)?;
        let range = j * self.rules..(j + 1) * self.rules;
        let (greedy, value) =
            self.firing[j].output_pair(&self.actor[range.clone()], &self.critic[range])?;
        self.value[j] = Some(value);
        explored_action(greedy, self.params[j].sigma(), rng)
    }

    /// [`Learner::learn`](crate::Learner::learn) of lane `j`: one TD step
    /// (eqs. 9-12); returns the TD error.
    ///
    /// # Errors
    /// As [`Facl`]'s `learn`: an invalid transition, a state the grid refuses, or
    /// a divergence (the lane's consequents are then left as they were).
    #[inline]
    pub fn learn(&mut self, j: usize, t: &Transition<'_>) -> Result<f64, Error> {
        let eps = checked_exploration(t)?;
        self.fire_cached(j, t.state)?;
        let range = j * self.rules..(j + 1) * self.rules;
        let params = &self.params[j];
        let (firing, critic) = (&self.firing[j], &self.critic[range.clone()]);
        let delta = td_error(
            t,
            params.gamma(),
            (&self.grid, &mut self.next, critic),
            self.value[j].take(),
            || firing.output(critic),
        )?;
        let mut step = UpdateStep {
            firing: &self.firing[j],
            actor: &mut self.actor[range.clone()],
            critic: &mut self.critic[range],
            guard: &mut self.guards[j],
            params,
            delta,
            eps,
        };
        OneStep.apply(&mut step)?;
        if t.terminal {
            self.fired[j] = false;
        } else {
            std::mem::swap(&mut self.firing[j], &mut self.next);
            self.fired_state[j * self.inputs..(j + 1) * self.inputs]
                .copy_from_slice(&t.next_state[..self.inputs]);
            self.fired[j] = true;
        }
        Ok(delta)
    }

    /// Fires `state` on lane `j` unless the lane's firing is already of these bits.
    #[inline]
    fn fire_cached(&mut self, j: usize, state: &[f64]) -> Result<(), Error> {
        let kept = &self.fired_state[j * self.inputs..(j + 1) * self.inputs];
        if self.fired[j] && same_bits(kept, state) {
            return Ok(());
        }
        self.fired[j] = false;
        self.value[j] = None;
        self.grid
            .fire(state, &mut self.firing[j])
            .map_err(|source| Error::State {
                which: "state",
                source,
            })?;
        self.fired_state[j * self.inputs..(j + 1) * self.inputs].copy_from_slice(state);
        self.fired[j] = true;
        Ok(())
    }
}
