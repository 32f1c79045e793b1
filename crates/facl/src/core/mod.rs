//! The part of fuzzy actor–critic learning that every update rule shares:
//! [`FaclCore`] (the fuzzy system, the consequents, the firing cache, eq. 4's TD
//! error) and [`UpdateStep`] (one learning step as an [`Update`](crate::Update) sees it,
//! with the divergence checks and the rollback).

use rand::Rng;
use rand::distr::Distribution;
use skfacl_fuzzy::{Firing, FuzzyInference, RuleGrid};

use crate::{Action, Error, FaclValidParams, Quantity, StandardNormal, Transition};

mod guard;
mod lanes;
mod step;

pub(crate) use guard::SAFE;
use guard::{Guard, max_abs};
pub use lanes::FaclLanes;
pub use step::UpdateStep;
pub(crate) use step::total_strength;

/// The fuzzy system, the actor and critic consequents, and the machinery around
/// them that does not depend on how the consequents are updated: the firing cache,
/// the greedy and explored actions (eqs. 5, 8), the critic's value (eq. 10), the TD
/// error (eq. 4), and divergence detection with rollback.
///
/// [`Facl`](crate::Facl) is this core driven by an [`Update`](crate::Update); a
/// learner with another update rule (a different gradient, a clipped TD error, a
/// fuzzy Q-learner's table kept beside the critic) can be built on it the same way:
///
/// 1. [`FaclCore::act`] for `s_t`,
/// 2. [`FaclCore::td_step`] for the transition: the TD error and an [`UpdateStep`] that
///    gives the update the firing of `s_t` and the consequents,
/// 3. the update, through the [`UpdateStep`],
/// 4. [`FaclCore::advance`] once it succeeded: `s_{t+1}` becomes the cached state.
///
/// **No state is fuzzified twice.** The core keeps the firing of the last state it
/// fuzzified, keyed on the state's bits, and `V(s)` from `act`. `td_step`
/// fuzzifies `s_{t+1}` into a second buffer and `advance` swaps the buffers, so the
/// usual loop `act(s_t)`, `learn(s_t -> s_{t+1})`, `act(s_{t+1})`, ... fuzzifies each
/// state once. A state that is not bit-identical to the cached one is simply
/// fuzzified again (correctness first). Nothing allocates per step.
///
/// **Divergence.** The core keeps upper bounds on `max |w_l|` and `max |theta_l|`.
/// A [`UpdateStep`] first bounds the worst case of what it is about to do (a consequent
/// moves by at most `|step| sum |phi_l|`); while the bounds plus that stay below
/// `f64::MAX / 4`, nothing can overflow and the step is applied without checks or
/// copies (in practice always: consequents of order 1 leave a margin of 300 orders
/// of magnitude). Only near the limit is the old state copied, every new value
/// checked, and the copy restored on failure, so a failed step leaves the
/// consequents exactly as they were, as does one with a non-finite TD error.
///
/// ```
/// use rand::SeedableRng;
/// use rand_chacha::ChaCha8Rng;
/// use skfacl_facl::{Facl, FaclCore, FaclParams, Transition};
///
/// // A critic-only learner (policy evaluation): eq. (12)'s second line alone.
/// let params = FaclParams::default().with_critic_rate(0.5).check()?;
/// let mut core = FaclCore::new(Facl::paper_grid());
/// let mut rng = ChaCha8Rng::seed_from_u64(1);
/// let (s, s_next) = ([0.0, 0.0, 0.0], [5.0, 0.0, 0.0]);
/// let action = core.act(&s, params.sigma(), &mut rng)?;
/// let t = Transition::new(&s, action, 1.0, &s_next, false);
/// let mut step = core.td_step(&t, &params)?;
/// assert_eq!(step.delta(), 1.0); // r + gamma V(s') - V(s), critic still zero
/// step.add_scaled(0.0, params.critic_rate() * step.delta())?;
/// core.advance(&t);
/// assert_eq!(core.critic()[13], 0.5); // s fires rule 13 alone
/// assert!(core.actor().iter().all(|&w| w == 0.0));
/// # Ok::<(), skfacl_facl::Error>(())
/// ```
#[derive(Debug, Clone)]
pub struct FaclCore<F: FuzzyInference = RuleGrid> {
    fis: F,
    /// `w_l`, one per rule.
    actor: Vec<f64>,
    /// `theta_l`, one per rule.
    critic: Vec<f64>,
    /// Firing of `cached_state`, valid while `cached` is set.
    firing: Firing,
    cached_state: Vec<f64>,
    cached: bool,
    /// Scratch buffers for `s_{t+1}`, swapped with the cached ones by `advance`.
    next_firing: Firing,
    next_state: Vec<f64>,
    /// `V(s)` of the cached state under the current critic, computed by `act`
    /// together with the greedy action and used by the `td_step` that follows.
    /// Cleared whenever the firing or the critic changes.
    value: Option<f64>,
    guard: Guard,
}

/// The error for a transition with a non-finite reward or action: the first bad
/// field, in the order reward, greedy, explored, `explored - greedy`.
#[cold]
#[inline(never)]
fn invalid_transition(t: &Transition<'_>) -> Error {
    let eps = t.action.exploration();
    if !t.reward.is_finite() {
        Error::InvalidReward { value: t.reward }
    } else if !t.action.greedy.is_finite() {
        Error::InvalidAction {
            field: "greedy",
            value: t.action.greedy,
        }
    } else if !t.action.explored.is_finite() {
        Error::InvalidAction {
            field: "explored",
            value: t.action.explored,
        }
    } else {
        Error::InvalidAction {
            field: "explored - greedy",
            value: eps,
        }
    }
}

/// `eps = a' - a` of a transition whose reward and actions are finite, or the
/// error that names its first bad field (one branch for the usual case).
#[inline(always)]
pub(crate) fn checked_exploration(t: &Transition<'_>) -> Result<f64, Error> {
    let eps = t.action.exploration();
    if t.reward.is_finite()
        & t.action.greedy.is_finite()
        & t.action.explored.is_finite()
        & eps.is_finite()
    {
        Ok(eps)
    } else {
        Err(invalid_transition(t))
    }
}

/// Eq. (4)'s `delta = r + gamma V(s') - V(s)`, `V(s') = 0` at a terminal state:
/// `s'` is fuzzified by `fis` into `next`, `V = critic` there; `V(s)` is `value`,
/// or `value_now()` when none was kept. A non-finite `delta` is a divergence.
#[inline(always)]
pub(crate) fn td_error<F: FuzzyInference + ?Sized>(
    t: &Transition<'_>,
    gamma: f64,
    (fis, next, critic): (&F, &mut Firing, &[f64]),
    value: Option<f64>,
    value_now: impl FnOnce() -> Result<f64, skfacl_fuzzy::Error>,
) -> Result<f64, Error> {
    let value_next = if t.terminal {
        0.0
    } else {
        fis.fire(t.next_state, next)
            .map_err(|source| Error::State {
                which: "next_state",
                source,
            })?;
        next.output(critic)?
    };
    let value = match value {
        Some(value) => value,
        None => value_now()?,
    };
    let delta = t.reward + gamma * value_next - value;
    if !delta.is_finite() {
        return Err(Error::Diverged {
            quantity: Quantity::TdError,
            index: None,
            value: delta,
        });
    }
    Ok(delta)
}

/// The action explored around `greedy` with `sigma` times `rng`'s standard normal
/// (eq. 8), refused when either output is not finite.
#[inline(always)]
pub(crate) fn explored_action<R: Rng + ?Sized>(
    greedy: f64,
    sigma: f64,
    rng: &mut R,
) -> Result<Action, Error> {
    let z: f64 = StandardNormal.sample(rng);
    let explored = greedy + sigma * z;
    for value in [greedy, explored] {
        if !value.is_finite() {
            return Err(Error::Diverged {
                quantity: Quantity::Action,
                index: None,
                value,
            });
        }
    }
    Ok(Action { greedy, explored })
}

/// Same length and same bits (so `-0.0 != 0.0` and NaN never matches by accident).
#[inline]
fn same_bits(a: &[f64], b: &[f64]) -> bool {
    a.len() == b.len() && a.iter().zip(b).all(|(x, y)| x.to_bits() == y.to_bits())
}

fn check_consequents(what: &'static str, values: &[f64], rules: usize) -> Result<(), Error> {
    if values.len() != rules {
        return Err(Error::ConsequentLength {
            what,
            expected: rules,
            got: values.len(),
        });
    }
    if let Some((index, &value)) = values.iter().enumerate().find(|(_, v)| !v.is_finite()) {
        return Err(Error::NonFiniteConsequent { what, index, value });
    }
    Ok(())
}

impl<F: FuzzyInference> FaclCore<F> {
    /// A core over `fis` with all consequents zero (Algorithm 1, line 3, gives no
    /// initial values).
    pub fn new(fis: F) -> Self {
        let rules = fis.num_rules();
        let inputs = fis.num_inputs();
        Self {
            firing: fis.new_firing(),
            next_firing: fis.new_firing(),
            fis,
            actor: vec![0.0; rules],
            critic: vec![0.0; rules],
            cached_state: Vec::with_capacity(inputs),
            cached: false,
            next_state: Vec::with_capacity(inputs),
            value: None,
            guard: Guard::default(),
        }
    }

    /// A core with the given actor and critic consequents.
    ///
    /// # Errors
    /// [`Error::ConsequentLength`] or [`Error::NonFiniteConsequent`].
    pub fn with_consequents(fis: F, actor: &[f64], critic: &[f64]) -> Result<Self, Error> {
        let mut core = Self::new(fis);
        core.set_actor(actor)?;
        core.set_critic(critic)?;
        Ok(core)
    }

    /// The fuzzy inference system shared by actor and critic.
    pub fn fis(&self) -> &F {
        &self.fis
    }

    /// Number of rules (the length of [`FaclCore::actor`] and [`FaclCore::critic`]).
    pub fn num_rules(&self) -> usize {
        self.actor.len()
    }

    /// The actor consequents `w_l` (eq. 5), one per rule.
    pub fn actor(&self) -> &[f64] {
        &self.actor
    }

    /// The critic consequents `theta_l` (eq. 10), one per rule.
    pub fn critic(&self) -> &[f64] {
        &self.critic
    }

    /// Replaces the actor consequents.
    ///
    /// # Errors
    /// [`Error::ConsequentLength`] unless one per rule; [`Error::NonFiniteConsequent`]
    /// for NaN or infinity. The actor is unchanged on error.
    pub fn set_actor(&mut self, actor: &[f64]) -> Result<(), Error> {
        check_consequents("actor", actor, self.fis.num_rules())?;
        self.actor.copy_from_slice(actor);
        self.guard.actor = max_abs(actor);
        Ok(())
    }

    /// Replaces the critic consequents.
    ///
    /// # Errors
    /// As [`FaclCore::set_actor`].
    pub fn set_critic(&mut self, critic: &[f64]) -> Result<(), Error> {
        check_consequents("critic", critic, self.fis.num_rules())?;
        self.critic.copy_from_slice(critic);
        self.guard.critic = max_abs(critic);
        self.value = None;
        Ok(())
    }

    /// Takes the core apart: the system, the actor and the critic consequents.
    pub fn into_parts(self) -> (F, Vec<f64>, Vec<f64>) {
        (self.fis, self.actor, self.critic)
    }

    /// Firing strengths of `state` (from the cache when it is the last state seen).
    ///
    /// # Errors
    /// [`Error::State`] if the state cannot be fuzzified (wrong length, NaN).
    pub fn firing(&mut self, state: &[f64]) -> Result<&Firing, Error> {
        self.fire_cached(state, "state")?;
        Ok(&self.firing)
    }

    /// The critic's value `V(s) = sum phi_l theta_l` (eq. 10).
    ///
    /// # Errors
    /// As [`FaclCore::firing`].
    pub fn value(&mut self, state: &[f64]) -> Result<f64, Error> {
        self.fire_cached(state, "state")?;
        Ok(self.firing.output(&self.critic)?)
    }

    /// The actor's greedy action `a(s) = sum phi_l w_l` (eq. 5), without exploration.
    ///
    /// # Errors
    /// As [`FaclCore::firing`].
    pub fn greedy(&mut self, state: &[f64]) -> Result<f64, Error> {
        self.fire_cached(state, "state")?;
        Ok(self.firing.output(&self.actor)?)
    }

    /// Eq. (5) and eq. (8): the greedy action `a = sum phi_l w_l` and
    /// `a' = a + sigma z` with `z` one [`StandardNormal`] draw from `rng`, consumed
    /// whatever `sigma` (so `sigma = 0` gives `a' = a` and keeps the generator's
    /// stream aligned with `sigma > 0` runs). `V(s)` is computed in the same pass and
    /// kept for the [`FaclCore::td_step`] that usually follows.
    ///
    /// # Errors
    /// As [`FaclCore::firing`]; [`Error::Diverged`] for a non-finite action.
    // Forced, as the other per-step functions here: with two learner types in one
    // binary LLVM keeps them out of line, about 115 instructions more per step.
    #[inline(always)]
    pub fn act<R: Rng + ?Sized>(
        &mut self,
        state: &[f64],
        sigma: f64,
        rng: &mut R,
    ) -> Result<Action, Error> {
        self.fire_cached(state, "state")?;
        let (greedy, value) = self.firing.output_pair(&self.actor, &self.critic)?;
        self.value = Some(value);
        explored_action(greedy, sigma, rng)
    }

    /// The first half of a learning step: validates the transition, makes the cached
    /// firing that of `s_t`, fuzzifies `s_{t+1}` (unless terminal) and computes
    /// eq. (4)'s `delta = r + gamma V(s') - V(s)`, `V(s') = 0` at a terminal state,
    /// with `eps = a' - a`. Returns the [`UpdateStep`] through which an update changes the
    /// consequents; call [`FaclCore::advance`] once that succeeded. Only the caches
    /// change here.
    ///
    /// # Errors
    /// [`Error::InvalidReward`] or [`Error::InvalidAction`] for a non-finite reward
    /// or action, [`Error::State`] for a state that cannot be fuzzified,
    /// [`Error::Diverged`] with [`Quantity::TdError`] for a non-finite `delta`.
    // Forced: see `act`.
    #[inline(always)]
    pub fn td_step<'a>(
        &'a mut self,
        t: &Transition<'_>,
        params: &'a FaclValidParams,
    ) -> Result<UpdateStep<'a>, Error> {
        let eps = checked_exploration(t)?;
        self.fire_cached(t.state, "state")?;
        let (firing, critic) = (&self.firing, &self.critic);
        let delta = td_error(
            t,
            params.gamma(),
            (&self.fis, &mut self.next_firing, critic),
            self.value.take(),
            || firing.output(critic),
        )?;
        // `output(&critic)` (here or in `act`) succeeded on this firing: it has one
        // entry per rule of both consequent vectors, which `UpdateStep` relies on.
        Ok(UpdateStep {
            firing: &self.firing,
            actor: &mut self.actor,
            critic: &mut self.critic,
            guard: &mut self.guard,
            params,
            delta,
            eps,
        })
    }

    /// The last half of a successful learning step: `s_{t+1}` becomes the cached
    /// state, so the next `act` does not fuzzify it (a terminal transition leaves
    /// nothing to cache).
    // Forced: see `act`.
    #[inline(always)]
    pub fn advance(&mut self, t: &Transition<'_>) {
        self.value = None;
        if !t.terminal {
            if self.next_state.len() == t.next_state.len() {
                self.next_state.copy_from_slice(t.next_state);
            } else {
                self.next_state.clear();
                self.next_state.extend_from_slice(t.next_state);
            }
            std::mem::swap(&mut self.firing, &mut self.next_firing);
            std::mem::swap(&mut self.cached_state, &mut self.next_state);
        }
    }

    /// The bounds on `max |w_l|` and `max |theta_l|`, for tests.
    #[cfg(test)]
    pub(crate) fn bounds(&self) -> (f64, f64) {
        (self.guard.actor, self.guard.critic)
    }

    /// Makes `self.firing` the firing of `state`, fuzzifying only on a cache miss.
    #[inline]
    fn fire_cached(&mut self, state: &[f64], which: &'static str) -> Result<(), Error> {
        if self.cached && same_bits(&self.cached_state, state) {
            return Ok(());
        }
        // A failed `fire` may leave the buffer half written.
        self.cached = false;
        self.value = None;
        self.fis
            .fire(state, &mut self.firing)
            .map_err(|source| Error::State { which, source })?;
        self.cached_state.clear();
        self.cached_state.extend_from_slice(state);
        self.cached = true;
        Ok(())
    }
}

#[cfg(test)]
mod tests;
