//! [`UpdateStep`]: one learning step as an [`Update`](crate::Update) sees it, with the
//! divergence checks and the rollback, and the eq. (12)-shaped pass it applies.

use skfacl_fuzzy::Firing;

use super::guard::{Guard, SAFE};
use crate::{Error, FaclValidParams, Quantity};

/// One learning step as an [`Update`](crate::Update) sees it: the firing of `s_t`,
/// the TD error `delta` and exploration `eps` of eq. (4), the hyperparameters, and
/// the consequents to change. Made by [`FaclCore::td_step`](crate::FaclCore::td_step).
///
/// An update must leave the consequents as before if it fails. The simple way is
/// [`UpdateStep::add_scaled`], which does eq. (12)-shaped steps with that guarantee. An
/// update that touches more than the fired rules (eligibility traces) writes
/// through [`UpdateStep::consequents_mut`] and keeps the guarantee itself:
///
/// - [`UpdateStep::reserve`] the step's worst case first; if it is granted, nothing can
///   overflow and the writes need no checks;
/// - otherwise [`UpdateStep::save`], write and check every value, then
///   [`UpdateStep::tighten_bounds`] on success or [`UpdateStep::restore`] on failure (with the
///   error of [`UpdateStep::divergence`], or its own).
#[derive(Debug)]
pub struct UpdateStep<'a> {
    pub(super) firing: &'a Firing,
    pub(super) actor: &'a mut [f64],
    pub(super) critic: &'a mut [f64],
    pub(super) guard: &'a mut Guard,
    pub(super) params: &'a FaclValidParams,
    pub(super) delta: f64,
    pub(super) eps: f64,
}

impl<'a> UpdateStep<'a> {
    /// The firing of `s_t`: `(rule, phi_l)` pairs, every rule a valid index of both
    /// consequent vectors (a system may list a rule more than once).
    #[inline]
    pub fn firing(&self) -> &'a Firing {
        self.firing
    }

    /// The TD error `delta` (eq. 4), finite.
    #[inline]
    pub fn delta(&self) -> f64 {
        self.delta
    }

    /// The exploration `eps = a' - a` of the transition (eq. 8), finite.
    #[inline]
    pub fn exploration(&self) -> f64 {
        self.eps
    }

    /// The learner's hyperparameters.
    #[inline]
    pub fn params(&self) -> &'a FaclValidParams {
        self.params
    }

    /// The actor consequents `w_l`.
    #[inline]
    pub fn actor(&self) -> &[f64] {
        self.actor
    }

    /// The critic consequents `theta_l`.
    #[inline]
    pub fn critic(&self) -> &[f64] {
        self.critic
    }

    /// `w_l += actor_scale phi_l` and `theta_l += critic_scale phi_l` for every
    /// fired rule (eq. 12 with `actor_scale = beta delta eps`,
    /// `critic_scale = alpha delta`), each entry computed as `x + scale * phi`.
    ///
    /// The step moves a consequent by at most `|scale| sum |phi_l|`; while the
    /// bounds plus that stay far from `f64::MAX` it runs without checks. Otherwise
    /// the consequents are copied, every touched value is checked, and the copy is
    /// restored on failure (once a value is non-finite, adding to it keeps it so,
    /// so the final values show every rule that went bad).
    ///
    /// # Errors
    /// [`Error::Diverged`] naming the first non-finite consequent
    /// ([`UpdateStep::divergence`]); the consequents are then unchanged.
    // Forced: see `FaclCore::act`.
    #[inline(always)]
    pub fn add_scaled(&mut self, actor_scale: f64, critic_scale: f64) -> Result<(), Error> {
        let rules = self.firing.rules();
        let strength = total_strength(rules);
        if self.reserve(actor_scale.abs() * strength, critic_scale.abs() * strength) {
            add_scaled::<false>(rules, self.actor, self.critic, actor_scale, critic_scale);
            return Ok(());
        }
        self.checked_add_scaled(actor_scale, critic_scale)
    }

    /// The checked half of [`UpdateStep::add_scaled`], out of line.
    #[cold]
    #[inline(never)]
    fn checked_add_scaled(&mut self, actor_scale: f64, critic_scale: f64) -> Result<(), Error> {
        self.save();
        let rules = self.firing.rules();
        if add_scaled::<true>(rules, self.actor, self.critic, actor_scale, critic_scale) {
            self.tighten_bounds();
            return Ok(());
        }
        let error = self.divergence();
        self.restore();
        Err(error.unwrap_or(Error::Diverged {
            // Unreachable: a non-finite value was seen; this keeps the call total.
            quantity: Quantity::TdError,
            index: None,
            value: self.delta,
        }))
    }

    /// Asks whether moving every actor consequent by at most `actor_move` and every
    /// critic consequent by at most `critic_move` (magnitudes, before rounding) is
    /// safe: if the bounds on `|w_l|` and `|theta_l|` grown by these (with room for
    /// rounding) stay below `f64::MAX / 4`, no such step can produce a non-finite
    /// consequent; the bounds are raised to account for it and the answer is `true`.
    /// Otherwise (or for a NaN or infinite move) the bounds are first tightened to
    /// the exact maxima once, and if that is not enough the answer is `false` and
    /// the step must be checked.
    // Forced: see `FaclCore::act`.
    #[inline(always)]
    pub fn reserve(&mut self, actor_move: f64, critic_move: f64) -> bool {
        // A rounded add moves a value by at most (1 + eps/2) times the exact move,
        // and the bound itself is rounded: the factors keep it an upper bound.
        let grow = |bound: f64, by: f64| bound * (1.0 + 4.0 * f64::EPSILON) + 2.0 * by;
        let guard = &mut *self.guard;
        let (actor, critic) = (
            grow(guard.actor, actor_move),
            grow(guard.critic, critic_move),
        );
        if actor < SAFE && critic < SAFE {
            guard.actor = actor;
            guard.critic = critic;
            return true;
        }
        self.reserve_tightened(actor_move, critic_move)
    }

    /// The bounds only drift upwards between tightenings: retry with exact ones.
    #[cold]
    #[inline(never)]
    fn reserve_tightened(&mut self, actor_move: f64, critic_move: f64) -> bool {
        self.tighten_bounds();
        let grow = |bound: f64, by: f64| bound * (1.0 + 4.0 * f64::EPSILON) + 2.0 * by;
        let guard = &mut *self.guard;
        let (actor, critic) = (
            grow(guard.actor, actor_move),
            grow(guard.critic, critic_move),
        );
        let safe = actor < SAFE && critic < SAFE;
        if safe {
            guard.actor = actor;
            guard.critic = critic;
        }
        safe
    }

    /// The consequent vectors, to write to directly. Writes must have been
    /// [`UpdateStep::reserve`]d, or be checked and undone with [`UpdateStep::save`] and
    /// [`UpdateStep::restore`] (otherwise the bounds no longer hold and a later step may
    /// overflow unnoticed).
    #[inline]
    pub fn consequents_mut(&mut self) -> (&mut [f64], &mut [f64]) {
        (self.actor, self.critic)
    }

    /// Copies the consequents, for [`UpdateStep::restore`] (`O(rules)`; the first call
    /// allocates the copy, later ones reuse it).
    pub fn save(&mut self) {
        let guard = &mut *self.guard;
        guard.saved_actor.clear();
        guard.saved_actor.extend_from_slice(self.actor);
        guard.saved_critic.clear();
        guard.saved_critic.extend_from_slice(self.critic);
    }

    /// Puts back the consequents copied by [`UpdateStep::save`] (and the exact bounds).
    pub fn restore(&mut self) {
        let guard = &mut *self.guard;
        if guard.saved_actor.len() == self.actor.len() {
            self.actor.copy_from_slice(&guard.saved_actor);
        }
        if guard.saved_critic.len() == self.critic.len() {
            self.critic.copy_from_slice(&guard.saved_critic);
        }
        self.tighten_bounds();
    }

    /// Sets the bounds to the exact maxima of the consequents (`O(rules)`), e.g.
    /// after a checked step that was not [`UpdateStep::reserve`]d.
    pub fn tighten_bounds(&mut self) {
        self.guard.tighten(self.actor, self.critic);
    }

    /// The [`Error::Diverged`] for the first non-finite consequent, in rule order,
    /// actor before critic; `None` if all are finite.
    pub fn divergence(&self) -> Option<Error> {
        self.actor
            .iter()
            .zip(self.critic.iter())
            .enumerate()
            .find_map(|(l, (&w, &theta))| {
                [
                    (Quantity::ActorConsequent, w),
                    (Quantity::CriticConsequent, theta),
                ]
                .into_iter()
                .find(|(_, value)| !value.is_finite())
                .map(|(quantity, value)| Error::Diverged {
                    quantity,
                    index: Some(l),
                    value,
                })
            })
    }
}

/// `sum |phi_l|` over the fired entries: what a step scaled by `s` can move one
/// consequent by, at most `|s|` times this (a rule listed twice counts twice).
#[inline]
pub(crate) fn total_strength(rules: &[(usize, f64)]) -> f64 {
    // Two sums, as a bound needs no particular order: half the dependency chain.
    let (mut even, mut odd) = (0.0f64, 0.0f64);
    let mut pairs = rules.chunks_exact(2);
    for pair in &mut pairs {
        even += pair[0].1.abs();
        odd += pair[1].1.abs();
    }
    for &(_, phi) in pairs.remainder() {
        even += phi.abs();
    }
    even + odd
}

/// The entries of [`UpdateStep::add_scaled`]; returns whether every new value is finite
/// (always true when not `CHECKED`, which checks nothing). Each value is read as the
/// pass goes, so a rule listed twice takes both entries.
#[inline]
fn add_scaled<const CHECKED: bool>(
    rules: &[(usize, f64)],
    actor: &mut [f64],
    critic: &mut [f64],
    actor_scale: f64,
    critic_scale: f64,
) -> bool {
    let mut finite = true;
    for &(l, phi) in rules {
        let (w, theta) = (actor[l] + actor_scale * phi, critic[l] + critic_scale * phi);
        actor[l] = w;
        critic[l] = theta;
        if CHECKED {
            finite &= w.is_finite() & theta.is_finite();
        }
    }
    finite
}
