//! The fuzzy actor–critic learner (paper section 2.2), with optional eligibility
//! traces.

use skfacl_fuzzy::{Firing, FuzzyInference, RuleGrid};

use crate::{
    Action, Error, FaclCore, FaclValidParams, Learner, LearnerState, Traces, Transition, Update,
};

/// Fuzzy actor–critic learner: an actor (eq. 5) and a critic (eq. 10) that share one
/// fuzzy inference system and its firing strengths, trained from the TD error of
/// eq. (4) by an [`Update`]: by default [`Traces`], which is the paper's TD(0)
/// update of eq. (12) unless the parameters ask for eligibility traces
/// (FACL(lambda), [`FaclParams::with_trace`](crate::FaclParams::with_trace)).
///
/// - [`Learner::act`]: `a = sum phi_l w_l` (eq. 5) and `a' = a + eps`,
///   `eps ~ N(0, sigma^2)` drawn from the caller's generator (eq. 8). Exactly one
///   [`StandardNormal`](crate::StandardNormal) draw is consumed per call, whatever
///   `sigma` (so `sigma = 0` gives `eps = 0` and keeps the generator's stream aligned
///   with `sigma > 0` runs).
/// - [`Learner::learn`]: `delta = r + gamma V(s') - V(s)` (eq. 4) with `V(s') = 0` at
///   a terminal state, then the update; without traces `w_l += beta delta eps phi_l(s)`
///   and `theta_l += alpha delta phi_l(s)` (eq. 12) with `eps = a' - a` taken from the
///   transition. Both updates use the same `delta` and the consequents before the
///   step, so the order of lines 14–15 of Algorithm 1 does not matter. After a
///   terminal transition the update's episode state (the traces) is cleared.
///
/// The machinery is [`FaclCore`]'s: each state is fuzzified once in the usual
/// `act`/`learn` loop, steps do not allocate, and divergence is an
/// [`Error::Diverged`] naming the quantity that would have become NaN or infinite,
/// with the learner left exactly as before the call.
///
/// **Inputs.** A NaN state component is an [`Error::State`]; infinite components
/// saturate (the nearest set has membership 1, paper section 4.2). A NaN or
/// infinite reward or action is rejected before anything changes.
///
/// Consequents start at zero (Algorithm 1, line 3, gives no values); use
/// [`Facl::set_actor`] / [`Facl::set_critic`] to start elsewhere.
///
/// ```
/// use rand::SeedableRng;
/// use rand_chacha::ChaCha8Rng;
/// use skfacl_facl::{Facl, FaclParams, Learner, Transition};
///
/// let params = FaclParams::default().with_sigma(0.0).check()?;
/// let mut facl = Facl::new(Facl::paper_grid(), params);
/// let mut rng = ChaCha8Rng::seed_from_u64(1);
/// let (s, s_next) = ([2.0, 0.1, -0.1], [1.5, 0.0, 0.0]);
/// let action = facl.act(&s, &mut rng)?;
/// assert_eq!(action.explored, action.greedy); // sigma = 0: no exploration
/// let delta = facl.learn(&Transition::new(&s, action, 1.0, &s_next, false))?;
/// assert_eq!(delta, 1.0); // critic still zero: delta = r
/// assert!(facl.actor().iter().all(|&w| w == 0.0)); // eps = 0: the actor does not move
/// # Ok::<(), skfacl_facl::Error>(())
/// ```
#[derive(Debug, Clone)]
pub struct Facl<F: FuzzyInference = RuleGrid, U = Traces> {
    core: FaclCore<F>,
    params: FaclValidParams,
    update: U,
}

/// The name FACL(lambda) had when it was a learner of its own: [`Facl`], whose
/// traces are switched on by the parameters
/// ([`FaclParams::with_trace`](crate::FaclParams::with_trace), or the nested
/// [`FaclLambdaParams`](crate::FaclLambdaParams)).
pub type FaclLambda<F = RuleGrid> = Facl<F, Traces>;

impl<F: FuzzyInference> Facl<F> {
    /// A learner over `fis` with all consequents zero and the [`Traces`] update
    /// (eq. 12 unless `params` ask for traces).
    pub fn new(fis: F, params: FaclValidParams) -> Self {
        Self::with_update(fis, params, Traces::new())
    }

    /// A learner with the given actor and critic consequents.
    ///
    /// # Errors
    /// [`Error::ConsequentLength`] or [`Error::NonFiniteConsequent`].
    pub fn with_consequents(
        fis: F,
        params: FaclValidParams,
        actor: &[f64],
        critic: &[f64],
    ) -> Result<Self, Error> {
        let core = FaclCore::with_consequents(fis, actor, critic)?;
        Ok(Self::from_core(core, params, Traces::new()))
    }

    /// The actor traces `z_a`, one per rule (all zero without traces; allocates:
    /// for inspection, not for a hot loop).
    pub fn actor_traces(&self) -> Vec<f64> {
        self.padded(self.update.actor())
    }

    /// The critic traces `z_c`, one per rule (as [`Facl::actor_traces`]).
    pub fn critic_traces(&self) -> Vec<f64> {
        self.padded(self.update.critic())
    }

    /// Traces are sized by the first traced step: zeros before.
    fn padded(&self, traces: Vec<f64>) -> Vec<f64> {
        if traces.is_empty() {
            vec![0.0; self.num_rules()]
        } else {
            traces
        }
    }

    /// Number of rules with a live trace ([`Traces::live`]).
    pub fn live_traces(&self) -> usize {
        self.update.live()
    }

    /// Sets every trace to zero (consequents are kept).
    pub fn clear_traces(&mut self) {
        self.update.clear();
    }
}

impl<F: FuzzyInference, U: Update> Facl<F, U> {
    /// A learner over `fis` with all consequents zero and the given update.
    pub fn with_update(fis: F, params: FaclValidParams, update: U) -> Self {
        Self::from_core(FaclCore::new(fis), params, update)
    }

    /// A learner from a core (its consequents and caches), parameters and update.
    pub fn from_core(core: FaclCore<F>, params: FaclValidParams, update: U) -> Self {
        Self {
            core,
            params,
            update,
        }
    }

    /// The core: fuzzy system, consequents and caches.
    pub fn core(&self) -> &FaclCore<F> {
        &self.core
    }

    /// The update (e.g. [`Traces`], to inspect the traces).
    pub fn update(&self) -> &U {
        &self.update
    }

    /// The fuzzy inference system shared by actor and critic.
    pub fn fis(&self) -> &F {
        self.core.fis()
    }

    /// The hyperparameters.
    pub fn params(&self) -> &FaclValidParams {
        &self.params
    }

    /// Replaces the hyperparameters (e.g. to anneal `sigma` or `lambda`, or
    /// `sigma = 0` to evaluate); the consequents are kept, and so are the traces
    /// unless the trace kind changes (they are then cleared).
    pub fn set_params(&mut self, params: FaclValidParams) {
        if params.trace() != self.params.trace() {
            self.update.start_episode();
        }
        self.params = params;
    }

    /// Number of rules (the length of [`Facl::actor`] and [`Facl::critic`]).
    pub fn num_rules(&self) -> usize {
        self.core.num_rules()
    }

    /// The actor consequents `w_l` (eq. 5), one per rule.
    pub fn actor(&self) -> &[f64] {
        self.core.actor()
    }

    /// The critic consequents `theta_l` (eq. 10), one per rule.
    pub fn critic(&self) -> &[f64] {
        self.core.critic()
    }

    /// Replaces the actor consequents (traces are kept).
    ///
    /// # Errors
    /// [`Error::ConsequentLength`] unless one per rule; [`Error::NonFiniteConsequent`]
    /// for NaN or infinity. The actor is unchanged on error.
    pub fn set_actor(&mut self, actor: &[f64]) -> Result<(), Error> {
        self.core.set_actor(actor)
    }

    /// Replaces the critic consequents (traces are kept).
    ///
    /// # Errors
    /// As [`Facl::set_actor`].
    pub fn set_critic(&mut self, critic: &[f64]) -> Result<(), Error> {
        self.core.set_critic(critic)
    }

    /// Takes the learner apart: the system, the actor and the critic consequents.
    pub fn into_parts(self) -> (F, Vec<f64>, Vec<f64>) {
        self.core.into_parts()
    }

    /// Firing strengths of `state` (from the cache when it is the last state seen).
    ///
    /// # Errors
    /// [`Error::State`] if the state cannot be fuzzified (wrong length, NaN).
    pub fn firing(&mut self, state: &[f64]) -> Result<&Firing, Error> {
        self.core.firing(state)
    }

    /// The critic's value `V(s) = sum phi_l theta_l` (eq. 10).
    ///
    /// # Errors
    /// As [`Facl::firing`].
    pub fn value(&mut self, state: &[f64]) -> Result<f64, Error> {
        self.core.value(state)
    }

    /// The actor's greedy action `a(s) = sum phi_l w_l` (eq. 5), without exploration.
    ///
    /// # Errors
    /// As [`Facl::firing`].
    pub fn greedy(&mut self, state: &[f64]) -> Result<f64, Error> {
        self.core.greedy(state)
    }
}

impl<F: FuzzyInference, U: Update> Learner for Facl<F, U> {
    type Error = Error;

    /// Eq. (5) and eq. (8): the greedy action and `a' = a + sigma z`, `z ~ N(0, 1)`
    /// ([`FaclCore::act`]).
    #[inline]
    fn act(&mut self, state: &[f64], rng: &mut dyn rand::RngCore) -> Result<Action, Error> {
        self.core.act(state, self.params.sigma(), rng)
    }

    /// Eq. (4), then the update, reusing the firing of `s_t` and keeping that of
    /// `s_{t+1}` for the next step; a terminal transition ends the episode.
    #[inline]
    fn learn(&mut self, t: &Transition<'_>) -> Result<f64, Error> {
        let mut step = self.core.td_step(t, &self.params)?;
        self.update.apply(&mut step)?;
        let delta = step.delta();
        self.core.advance(t);
        if t.terminal {
            self.update.start_episode();
        }
        Ok(delta)
    }

    /// Starts the update's episode (clears the traces).
    fn start_episode(&mut self) {
        self.update.start_episode();
    }

    /// The fuzzy system's input count.
    fn num_inputs(&self) -> Option<usize> {
        Some(self.core.fis().num_inputs())
    }

    /// The actor's and the critic's consequents (traces are per episode and cleared
    /// by [`Learner::start_episode`], so they are not saved).
    fn state(&self) -> Option<LearnerState> {
        Some(LearnerState::new(vec![
            self.actor().to_vec(),
            self.critic().to_vec(),
        ]))
    }

    /// Takes a state of two parts of [`Facl::num_rules`] finite consequents each.
    fn set_state(&mut self, state: &LearnerState) -> bool {
        match state.parts() {
            [actor, critic]
                if actor.len() == self.num_rules()
                    && critic.len() == self.num_rules()
                    && actor.iter().chain(critic).all(|v| v.is_finite()) =>
            {
                self.set_actor(actor).is_ok() && self.set_critic(critic).is_ok()
            }
            _ => false,
        }
    }
}

#[cfg(test)]
#[allow(
    clippy::float_cmp,
    clippy::disallowed_methods,
    reason = "hand-computed values are exact dyadic rationals; tests make up states with std's math"
)]
mod tests {
    use super::*;
    use crate::test_systems::{
        Doubled, assert_diverged_to_infinity, exploring, grid1, half_rates, huge_exploration,
    };
    use crate::{FaclParams, OneStep, Quantity, TraceKind};
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;

    /// The rates and discount of the hand-computed steps (exact dyadic values).
    fn hand_params() -> FaclValidParams {
        FaclParams::default()
            .with_critic_rate(0.5)
            .with_actor_rate(0.25)
            .with_gamma(0.5)
            .check()
            .unwrap()
    }

    #[test]
    fn repeated_rules_update_and_restore_correctly() {
        let params = hand_params();
        let (actor, critic) = ([0.1, 0.2, 0.3], [1.0, 2.0, 4.0]);
        let mut single = Facl::with_consequents(grid1(), params, &actor, &critic).unwrap();
        let mut doubled =
            Facl::with_consequents(Doubled(grid1()), params, &actor, &critic).unwrap();
        let action = Action {
            greedy: 0.25,
            explored: 0.75,
        };
        let t = Transition::new(&[0.5], action, 1.0, &[-0.25], false);
        assert_eq!(single.learn(&t).unwrap(), doubled.learn(&t).unwrap());
        // Halves of dyadic steps: the two half-updates sum exactly to the single one.
        assert_eq!(single.actor(), doubled.actor());
        assert_eq!(single.critic(), doubled.critic());

        // Each half-step alone stays finite, their sum overflows: caught and undone.
        // Half-step = beta * delta * eps * 0.5 = 0.25 * 1 * 1.6e308 * 0.5 = 0.2e308:
        // 1.5e308 + 0.2e308 is finite, 1.5e308 + 0.4e308 is not.
        let big = [0.0, 1.5e308, 0.0];
        let mut doubled =
            Facl::with_consequents(Doubled(grid1()), params, &big, &[0.0; 3]).unwrap();
        let action = Action {
            greedy: 0.0,
            explored: 1.6e308,
        };
        let t = Transition::new(&[0.0], action, 1.0, &[0.0], true);
        assert_diverged_to_infinity(doubled.learn(&t), Quantity::ActorConsequent, Some(1));
        // The critic had moved too (0.25 per half-step) and is restored as well.
        assert_eq!(doubled.actor(), &big);
        assert_eq!(doubled.critic(), &[0.0; 3]);
    }

    /// A (non-normalised) system whose single rule fires with strength 4.
    #[derive(Debug)]
    struct Amplified;

    impl FuzzyInference for Amplified {
        fn num_inputs(&self) -> usize {
            1
        }
        fn num_rules(&self) -> usize {
            1
        }
        fn fire(&self, _: &[f64], firing: &mut Firing) -> Result<(), skfacl_fuzzy::Error> {
            firing.reset(1);
            firing.push(0, 4.0)
        }
    }

    #[test]
    fn an_overflowing_action_is_an_error_not_infinity() {
        let mut facl =
            Facl::with_consequents(Amplified, FaclValidParams::default(), &[f64::MAX], &[0.0])
                .unwrap();
        let mut rng = ChaCha8Rng::seed_from_u64(0);
        assert_diverged_to_infinity(facl.act(&[0.0], &mut rng), Quantity::Action, None);
    }

    /// Hand computation on peaks -1, 0, 1: s = 0.5 fires rules 1 and 2 with 0.5 each,
    /// s' = -0.25 fires rule 0 with 0.25 and rule 1 with 0.75.
    /// V(s) = 0.5*2 + 0.5*4 = 3, V(s') = 0.25*1 + 0.75*2 = 1.75,
    /// delta = 1 + 0.5*1.75 - 3 = -1.125, eps = 0.75 - 0.25 = 0.5;
    /// actor step 0.25*(-1.125)*0.5 = -0.140625 times phi = 0.5: -0.0703125;
    /// critic step 0.5*(-1.125) = -0.5625 times 0.5: -0.28125.
    #[test]
    fn one_update_step_matches_the_hand_computation() {
        let params = hand_params();
        let mut facl =
            Facl::with_consequents(grid1(), params, &[0.1, 0.2, 0.3], &[1.0, 2.0, 4.0]).unwrap();
        assert_eq!(facl.greedy(&[0.5]).unwrap(), 0.25);
        let action = Action {
            greedy: 0.25,
            explored: 0.75,
        };
        let delta = facl
            .learn(&Transition::new(&[0.5], action, 1.0, &[-0.25], false))
            .unwrap();
        assert_eq!(delta, -1.125);
        assert_eq!(facl.actor(), &[0.1, 0.2 - 0.0703125, 0.3 - 0.0703125]);
        assert_eq!(facl.critic(), &[1.0, 1.71875, 3.71875]);
    }

    #[test]
    fn the_value_kept_by_act_follows_critic_and_state_changes() {
        // The learner of `one_update_step_matches_the_hand_computation`.
        let learner = || {
            Facl::with_consequents(grid1(), hand_params(), &[0.1, 0.2, 0.3], &[1.0, 2.0, 4.0])
                .unwrap()
        };
        let mut rng = ChaCha8Rng::seed_from_u64(9);
        let mut facl = learner();
        // act at 0.5 keeps V(0.5) = 3 under the critic [1, 2, 4] ...
        let action = facl.act(&[0.5], &mut rng).unwrap();
        // ... which a new critic makes stale: V(0.5) = 6, V(-0.25) = 2 under
        // [2, 2, 10], so delta = 1 + 0.5 * 2 - 6 (the stale V would give -1).
        facl.set_critic(&[2.0, 2.0, 10.0]).unwrap();
        let t = Transition::new(&[0.5], action, 1.0, &[-0.25], false);
        assert_eq!(facl.learn(&t).unwrap(), -4.0);
        // act at one state, learn from another: V of the learned-from state is used.
        let mut other = learner();
        let _ = other.act(&[-0.25], &mut rng).unwrap();
        let t = Transition::new(&[0.5], action, 1.0, &[-0.25], false);
        // V(0.5) = 3, V(-0.25) = 1.75: delta = 1 + 0.875 - 3.
        assert_eq!(other.learn(&t).unwrap(), -1.125);
        // The same step through `act` at the learned-from state gives the same delta.
        let mut via_act = learner();
        let _ = via_act.act(&[0.5], &mut rng).unwrap();
        assert_eq!(via_act.learn(&t).unwrap(), -1.125);
        assert_eq!(via_act.critic(), other.critic());
        assert_eq!(via_act.actor(), other.actor());
    }

    #[test]
    fn zero_sigma_gives_zero_exploration_and_a_still_actor() {
        let params = FaclParams::default()
            .with_sigma(0.0)
            .with_critic_rate(0.5)
            .with_actor_rate(0.5)
            .check()
            .unwrap();
        let mut facl =
            Facl::with_consequents(grid1(), params, &[0.3, -0.2, 0.7], &[0.0; 3]).unwrap();
        let before = facl.actor().to_vec();
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        let mut s = 0.9;
        for step in 0..200 {
            let next = -s * 0.97;
            let a = facl.act(&[s], &mut rng).unwrap();
            assert_eq!(a.exploration().to_bits(), 0.0f64.to_bits());
            facl.learn(&Transition::new(&[s], a, step as f64 * 0.1, &[next], false))
                .unwrap();
            s = next;
        }
        assert_eq!(facl.actor(), before.as_slice());
        assert!(facl.critic().iter().any(|&theta| theta != 0.0));
    }

    #[test]
    fn a_terminal_transition_ignores_the_next_state() {
        let params = FaclParams::default()
            .with_critic_rate(0.5)
            .with_actor_rate(0.5)
            .with_gamma(0.9)
            .check()
            .unwrap();
        let mut facl =
            Facl::with_consequents(grid1(), params, &[0.0; 3], &[5.0, 5.0, 5.0]).unwrap();
        let action = Action {
            greedy: 0.0,
            explored: 0.1,
        };
        // V(s') would be 5 if read; NaN would be an error if fuzzified.
        let delta = facl
            .learn(&Transition::new(&[0.0], action, 2.0, &[f64::NAN], true))
            .unwrap();
        assert_eq!(delta, 2.0 - 5.0);
        // Rule 1 alone fires at s = 0.
        assert_eq!(facl.critic(), &[5.0, 5.0 + 0.5 * -3.0, 5.0]);
        assert_eq!(facl.actor(), &[0.0, 0.5 * -3.0 * 0.1, 0.0]);
    }

    #[test]
    fn divergence_restores_the_consequents() {
        let params = half_rates();
        let mut facl =
            Facl::with_consequents(grid1(), params, &[1.0, 2.0, 3.0], &[-1.0, 0.0, 1.0]).unwrap();
        let action = huge_exploration();
        // delta = 1e300 is finite, but beta*delta*eps = 5e599 overflows.
        let err = facl
            .learn(&Transition::new(&[0.3], action, 1e300, &[0.3], true))
            .unwrap_err();
        match err {
            Error::Diverged {
                quantity: Quantity::ActorConsequent,
                index: Some(l),
                value,
            } => {
                assert!(l == 1 || l == 2);
                assert!(value.is_infinite());
            }
            other => panic!("{other:?}"),
        }
        assert_eq!(facl.actor(), &[1.0, 2.0, 3.0]);
        assert_eq!(facl.critic(), &[-1.0, 0.0, 1.0]);
    }

    #[test]
    fn one_step_is_the_default_update_without_traces_bit_for_bit() {
        let params = exploring();
        let grid = Facl::paper_grid();
        let mut traces = Facl::new(grid.clone(), params);
        let mut one_step = Facl::with_update(grid, params, OneStep);
        let (mut rng_a, mut rng_b) = (ChaCha8Rng::seed_from_u64(8), ChaCha8Rng::seed_from_u64(8));
        let mut s: [f64; 3] = [4.0, 0.3, -0.2];
        for step in 0..500 {
            let next = [s[0] - 0.05, (s[1] * 1.7).sin(), s[1] - s[2]];
            let (a, b) = (
                traces.act(&s, &mut rng_a).unwrap(),
                one_step.act(&s, &mut rng_b).unwrap(),
            );
            assert_eq!(a, b);
            let r = -(a.explored - 0.1 * s[1]) * (a.explored - 0.1 * s[1]);
            let terminal = step % 50 == 49;
            let t = Transition::new(&s, a, r, &next, terminal);
            assert_eq!(
                traces.learn(&t).unwrap().to_bits(),
                one_step.learn(&t).unwrap().to_bits()
            );
            s = if terminal { [4.0, 0.3, -0.2] } else { next };
        }
        assert_eq!(traces.actor(), one_step.actor());
        assert_eq!(traces.critic(), one_step.critic());
        // No traced step was taken: the traces were never even sized.
        assert_eq!(traces.update().live(), 0);
        assert!(traces.update().critic().is_empty());
        assert_eq!(traces.critic_traces(), vec![0.0; 27]);
    }

    #[test]
    fn a_new_trace_kind_clears_the_traces_a_new_lambda_keeps_them() {
        let traced = |lambda: f64, trace| {
            FaclParams::default()
                .with_lambda(lambda)
                .with_trace(trace)
                .check()
                .unwrap()
        };
        let mut facl = Facl::new(grid1(), traced(0.9, TraceKind::Accumulating));
        let t = Transition::new(&[0.5], Action::greedy(0.0), 1.0, &[0.5], false);
        facl.learn(&t).unwrap();
        assert_eq!(facl.critic_traces(), &[0.0, 0.5, 0.5]);
        facl.set_params(traced(0.5, TraceKind::Accumulating));
        assert_eq!(facl.critic_traces(), &[0.0, 0.5, 0.5]);
        facl.set_params(traced(0.5, TraceKind::Replacing));
        assert_eq!(facl.critic_traces(), &[0.0; 3]);
        assert_eq!(facl.live_traces(), 0);
        // Replacing traces build up again; switching traces off clears them, and
        // steps without traces leave them alone.
        facl.learn(&t).unwrap();
        assert_eq!(facl.live_traces(), 2);
        facl.set_params(traced(0.5, TraceKind::None));
        assert_eq!(facl.live_traces(), 0);
        let before = facl.critic()[1];
        facl.learn(&t).unwrap();
        assert_eq!(facl.live_traces(), 0);
        assert_ne!(facl.critic()[1], before);
    }
}
