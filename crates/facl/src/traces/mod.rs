//! FACL(lambda): eligibility traces on actor and critic, the default [`Update`] of
//! [`Facl`](crate::Facl). Beyond the paper, which uses one-step TD (eq. 12).

use skfacl_fuzzy::Firing;

use crate::core::{SAFE, total_strength};
use crate::{Error, OneStep, Quantity, TraceKind, Update, UpdateStep};

/// A rule's traces are dropped (set to zero, the rule stops being visited) once both
/// have decayed below this magnitude: `f64::EPSILON`, so what is dropped is below
/// the rounding error of one update by a fully fired rule. The check runs when the
/// decay scale is renormalised (every `32 ln 2 / |ln(gamma lambda)|` steps: about
/// 125 for `gamma lambda = 0.93 * 0.9`), so a rule is dropped within that many steps
/// of falling below the cut-off.
pub const TRACE_CUTOFF: f64 = f64::EPSILON;

/// The update of [`Facl`](crate::Facl): eq. (12) when the parameters ask for no
/// traces ([`TraceKind::None`], exactly [`OneStep`]), otherwise actor–critic with
/// eligibility traces, FACL(lambda) (Sutton and Barto, 2nd ed., §13.5, with FACL's
/// eq. 12 as the eligibility). Beyond the paper: with one-step TD the credit for a
/// reward at the end of a long episode reaches an early action only as the critic
/// learns to propagate it back; a trace hands it over at once.
///
/// With `phi` the firing of `s_t`, `eps = a' - a`, `delta` the TD error of eq. (4)
/// and `d = gamma lambda`, every step
///
/// - accumulating traces ([`TraceKind::Accumulating`]):
///   `z_c = d z_c + phi`, `z_a = d z_a + eps phi` (a rule listed twice by the FIS
///   adds both entries);
/// - replacing traces ([`TraceKind::Replacing`]), for each fired rule: if
///   `phi_l >= d z_c[l]`, `z_c[l] = phi_l` and `z_a[l] = eps phi_l`, else both keep
///   their decayed values (`phi_l` is the rule's total strength in the firing);
///   rules that do not fire decay;
/// - `theta += alpha delta z_c`, `w += beta delta z_a`.
///
/// **Replacing rule for fuzzy features: max, not "soft" `min(1, d z + phi)`.** Both
/// are the classic replacing trace (`z = 1`) for binary features. The max keeps each
/// rule's trace equal to that of its single most eligible visit, so the graded credit
/// of the fuzzy partition survives: a rule revisited at strength 0.5 keeps a trace of
/// 0.5, where the soft rule saturates it at 1 after a few steps, as if it had fired
/// fully. It also reduces to the one-step trace `phi` at `d = 0` for any firing
/// strengths, and it needs no assumption that strengths are at most 1. The actor
/// trace follows the visit that holds the critic trace (`z_a = eps_k z_c` for that
/// visit `k`), the natural analogue: the exploration that is credited is the one of
/// the visit whose eligibility is kept.
///
/// **`gamma lambda = 0` is one-step FACL, bit for bit.** The traces are then the
/// one-step gradients, and a rule without history is updated as
/// `w + (beta delta eps) phi` and `theta + (alpha delta) phi`, [`OneStep`]'s
/// floating-point order: the same transitions and generator give bit-identical
/// consequents (tested for random grids and parameters). With history, accumulating
/// traces apply the step as its history part plus this fresh part.
///
/// **Episodes.** [`Update::start_episode`] clears the traces, and
/// [`Facl`](crate::Facl) calls it after a terminal transition too (after its
/// update): the credit of one episode never leaks into the next. An episode cut off
/// by a time limit (a non-terminal last transition) needs
/// [`Learner::start_episode`](crate::Learner::start_episode).
///
/// **Cost.** Traces are stored divided by a global decay scale, so decaying all of
/// them is one multiplication; a rule with a live trace that does not fire costs two
/// multiply-adds (its consequents' updates). Only live rules are visited
/// ([`Traces::live`], see [`TRACE_CUTOFF`]): a step costs the rules fired in the
/// episode so far (at most the grid), not the grid; once a quarter of the grid is
/// live (always on the paper's 27 rules) one contiguous, vectorised pass over all
/// rules replaces the indexed one. Nothing is allocated per step; the buffers are
/// sized by the first traced step. Without traces a step costs one branch more than
/// [`OneStep`].
///
/// **Divergence.** A non-finite trace or consequent gives [`Error::Diverged`] naming
/// it (the lowest rule index, trace before consequent) and leaves consequents and
/// traces as before the call. Each step first bounds its worst case (traces grow by
/// at most the fired strength, consequents by at most `|step| max |z|`,
/// [`UpdateStep::reserve`]); when that is far from `f64::MAX`, as always in practice,
/// nothing can overflow and the step runs unchecked, otherwise it copies the state,
/// checks every value and restores the copy on failure.
///
/// ```
/// use rand::SeedableRng;
/// use rand_chacha::ChaCha8Rng;
/// use skfacl_facl::{Facl, FaclParams, Learner, TraceKind, Transition};
///
/// let params = FaclParams::default()
///     .with_sigma(0.0)
///     .with_gamma(0.5)
///     .with_trace(TraceKind::Accumulating)
///     .with_lambda(0.5)
///     .check()?;
/// let mut learner = Facl::new(Facl::paper_grid(), params);
/// let mut rng = ChaCha8Rng::seed_from_u64(1);
/// let s = [0.0, 0.0, 0.0]; // fires rule 13 alone
/// let action = learner.act(&s, &mut rng)?;
/// learner.learn(&Transition::new(&s, action, 1.0, &s, false))?;
/// assert_eq!(learner.critic_traces()[13], 1.0);
/// learner.learn(&Transition::new(&s, action, 1.0, &s, false))?;
/// assert_eq!(learner.critic_traces()[13], 1.25); // 0.5 * 0.5 * 1 + 1
/// learner.start_episode();
/// assert!(learner.critic_traces().iter().all(|&z| z == 0.0));
/// # Ok::<(), skfacl_facl::Error>(())
/// ```
#[derive(Debug, Clone)]
pub struct Traces {
    /// `z_a / scale` and `z_c / scale`, one per rule; zero unless live. The only
    /// per-rule data the rules that just decay touch. Empty until the first traced
    /// step.
    stored_actor: Vec<f64>,
    stored_critic: Vec<f64>,
    /// One per rule.
    slots: Vec<Slot>,
    /// The true traces are `scale * stored`. Folded back into the stored values when
    /// it falls below [`RENORMALISE`].
    scale: f64,
    /// The rules with `slots[l].live`, each once.
    active: Vec<usize>,
    /// Traced steps taken; `slots[l].stamp == step` marks the rules fired by this
    /// step (replacing traces only).
    step: u64,
    /// The distinct rules fired by this step (replacing traces only).
    fired: Vec<usize>,
    /// Upper bounds on the true `|z_a|` and `|z_c|`.
    bounds: TraceBounds,
    /// A copy of the traces a step touches, for the checked path.
    backup: Backup,
}

/// One rule's bookkeeping.
#[derive(Debug, Clone, Copy, Default)]
struct Slot {
    /// Total firing of the rule in this step (valid when `stamp` is this step): a
    /// system may list a rule more than once.
    fresh: f64,
    stamp: u64,
    /// In `active`.
    live: bool,
}

#[derive(Debug, Clone, Copy, Default)]
struct TraceBounds {
    actor: f64,
    critic: f64,
}

#[derive(Debug, Clone, Default)]
struct Backup {
    stored_actor: Vec<f64>,
    stored_critic: Vec<f64>,
    slots: Vec<Slot>,
    active: Vec<usize>,
    scale: f64,
    bounds: TraceBounds,
}

/// What one step multiplies in (eq. 12's factors).
#[derive(Debug, Clone, Copy)]
struct Steps {
    eps: f64,
    /// `alpha delta`, `beta delta` and `beta delta eps`, the first and last exactly
    /// as [`OneStep`] computes them.
    critic: f64,
    actor: f64,
    fresh_actor: f64,
    /// `1 / scale`: fresh traces are stored divided by the step's decay scale.
    unscale: f64,
}

/// `scale` is folded back into the stored traces once below `2^-32`.
const RENORMALISE: f64 = 1.0 / 4_294_967_296.0;

/// A decayed scale below `2^-600` (in practice `gamma lambda = 0`) means no history:
/// the traces are cleared instead of divided by it.
const NO_HISTORY: f64 = 2.409_919_865_102_884e-181;

impl Default for Traces {
    fn default() -> Self {
        Self::new()
    }
}

impl Traces {
    /// No traces yet (the buffers are sized by the first traced step).
    pub fn new() -> Self {
        Self {
            stored_actor: Vec::new(),
            stored_critic: Vec::new(),
            slots: Vec::new(),
            scale: 1.0,
            active: Vec::new(),
            step: 0,
            fired: Vec::new(),
            bounds: TraceBounds::default(),
            backup: Backup::default(),
        }
    }

    /// The actor traces `z_a`, one per rule of the last traced step (empty before;
    /// computed from the scaled storage, so this allocates: for inspection, not for
    /// a hot loop).
    pub fn actor(&self) -> Vec<f64> {
        self.stored_actor.iter().map(|z| self.scale * z).collect()
    }

    /// The critic traces `z_c` (allocates, as [`Traces::actor`]).
    pub fn critic(&self) -> Vec<f64> {
        self.stored_critic.iter().map(|z| self.scale * z).collect()
    }

    /// Number of rules with a live trace (at most the rules fired since the traces
    /// were last cleared; negligible traces are dropped, see [`TRACE_CUTOFF`]).
    pub fn live(&self) -> usize {
        self.active.len()
    }

    /// Sets every trace to zero.
    pub fn clear(&mut self) {
        for &l in &self.active {
            self.stored_actor[l] = 0.0;
            self.stored_critic[l] = 0.0;
            self.slots[l].live = false;
        }
        self.active.clear();
        self.scale = 1.0;
        self.bounds = TraceBounds::default();
    }

    /// Sizes the buffers for `rules` rules (once: each rule enters `active` and
    /// `fired` at most once, so these capacities are never exceeded).
    #[cold]
    fn resize(&mut self, rules: usize) {
        self.active.clear();
        self.fired.clear();
        self.stored_actor = vec![0.0; rules];
        self.stored_critic = vec![0.0; rules];
        self.slots = vec![Slot::default(); rules];
        self.active.reserve(rules);
        self.fired.reserve(rules);
        self.scale = 1.0;
        self.bounds = TraceBounds::default();
    }

    /// One traced step: kept only if everything stays finite, else an
    /// [`Error::Diverged`] and nothing changed.
    ///
    /// The worst case of the step is bounded first: a trace grows by at most the
    /// total fired strength (times `|eps|` for the actor), a consequent by at most
    /// `|step| * max |z|`. Below [`SAFE`] nothing can overflow and the passes run
    /// unchecked; otherwise the state is copied, the passes check every value, and a
    /// failure restores the copy.
    #[inline(never)]
    fn traced(&mut self, step: &mut UpdateStep<'_>, replacing: bool) -> Result<(), Error> {
        let (params, firing) = (step.params(), step.firing());
        let (delta, eps) = (step.delta(), step.exploration());
        let gamma_lambda = params.decay();
        let rules = step.actor().len();
        if self.stored_actor.len() != rules {
            self.resize(rules);
        }
        self.step += 1;
        let total_strength = total_strength(firing.rules());
        let decayed_scale = self.scale * gamma_lambda;
        // A NaN scale cannot arise; if it did, it would mean no history.
        let no_history = decayed_scale.is_nan() || decayed_scale < NO_HISTORY;
        let (scale, decay) = if no_history {
            (1.0, 0.0)
        } else {
            (decayed_scale, gamma_lambda)
        };
        let steps = Steps {
            eps,
            critic: params.critic_rate() * delta,
            actor: params.actor_rate() * delta,
            // The same expression as `OneStep`, for bit-identical updates.
            fresh_actor: params.actor_rate() * delta * eps,
            // Divided early: the division overlaps with the history pass.
            unscale: 1.0 / scale,
        };
        let next = TraceBounds {
            actor: decay * self.bounds.actor + steps.eps.abs() * total_strength,
            critic: decay * self.bounds.critic + total_strength,
        };
        // Stored traces are the true ones divided by `scale` (>= 2^-600 here).
        let stored_safe = SAFE * scale;
        let traces_safe = next.actor < stored_safe && next.critic < stored_safe;
        if traces_safe
            && step.reserve(
                steps.actor.abs() * next.actor,
                steps.critic.abs() * next.critic,
            )
        {
            self.passes::<false>(step, steps, replacing, scale, no_history);
            self.bounds = next;
            self.renormalise_if_small();
            return Ok(());
        }
        self.save();
        step.save();
        if self.passes::<true>(step, steps, replacing, scale, no_history) {
            self.bounds = next;
            step.tighten_bounds();
            self.renormalise_if_small();
            return Ok(());
        }
        let error = self.first_bad(step.actor(), step.critic());
        self.restore();
        step.restore();
        Err(error)
    }

    /// Decays the traces to `scale` (`steps.unscale = 1 / scale`) and applies the
    /// step, its history part ([`Traces::history`]) then its fresh part;
    /// returns whether every new value is finite (always true when not `CHECKED`,
    /// which checks nothing).
    ///
    /// A fired rule without history takes exactly [`OneStep`]'s update
    /// (`w + (beta delta eps) phi`), which makes `lambda = 0` bit-identical to it.
    #[inline]
    fn passes<const CHECKED: bool>(
        &mut self,
        step: &mut UpdateStep<'_>,
        steps: Steps,
        replacing: bool,
        scale: f64,
        no_history: bool,
    ) -> bool {
        if no_history {
            self.clear();
        }
        self.scale = scale;
        let firing = step.firing();
        let (actor, critic) = step.consequents_mut();
        let history_finite = self.history::<CHECKED>(actor, critic, steps);
        let fresh_finite = if replacing {
            self.sum_fired(firing);
            self.replacing::<CHECKED>(actor, critic, steps)
        } else {
            self.accumulating::<CHECKED>(firing, actor, critic, steps)
        };
        history_finite & fresh_finite
    }

    /// Every live rule takes its history's step, `step * scale * stored` (fired
    /// rules too: their fresh part follows). The stored traces do not change.
    ///
    /// When at least a quarter of the rules are live (always on the paper's grid,
    /// where 8 of 27 fire), one contiguous, vectorised pass over all rules is
    /// cheaper than the indexed pass over the live ones; the others have stored
    /// traces of zero, so their consequents keep their values.
    #[inline]
    fn history<const CHECKED: bool>(
        &self,
        actor: &mut [f64],
        critic: &mut [f64],
        steps: Steps,
    ) -> bool {
        let mut finite = true;
        let (actor_step, critic_step) = (steps.actor * self.scale, steps.critic * self.scale);
        // The step's firing indexes both consequent vectors, which have one entry per
        // rule, as the stored traces. One length for all four lets the compiler check
        // each index once.
        let rules = self.stored_actor.len();
        let (actor, critic) = (&mut actor[..rules], &mut critic[..rules]);
        let (stored_actor, stored_critic) =
            (&self.stored_actor[..rules], &self.stored_critic[..rules]);
        if 4 * self.active.len() >= rules {
            let consequents = actor.iter_mut().zip(critic.iter_mut());
            let traces = stored_actor.iter().zip(stored_critic);
            for ((w, theta), (za, zc)) in consequents.zip(traces) {
                *w += actor_step * za;
                *theta += critic_step * zc;
                if CHECKED {
                    finite &= w.is_finite() & theta.is_finite();
                }
            }
            return finite;
        }
        for &l in &self.active {
            let w = actor[l] + actor_step * stored_actor[l];
            let theta = critic[l] + critic_step * stored_critic[l];
            actor[l] = w;
            critic[l] = theta;
            if CHECKED {
                finite &= w.is_finite() & theta.is_finite();
            }
        }
        finite
    }

    /// Accumulating traces: the step of rule `l` is `step * (history + fresh)`,
    /// applied as its two parts: the history part by [`Traces::history`], the fresh
    /// part `phi_l` (`eps phi_l`) to the fired rules, in [`OneStep`]'s order.
    /// Repeated entries of a rule simply add.
    #[inline]
    fn accumulating<const CHECKED: bool>(
        &mut self,
        firing: &Firing,
        actor: &mut [f64],
        critic: &mut [f64],
        steps: Steps,
    ) -> bool {
        let mut finite = true;
        for &(l, phi) in firing.rules() {
            let w = actor[l] + steps.fresh_actor * phi;
            let theta = critic[l] + steps.critic * phi;
            let za = self.stored_actor[l] + steps.eps * phi * steps.unscale;
            let zc = self.stored_critic[l] + phi * steps.unscale;
            finite &= self.write_rule::<CHECKED>(l, actor, critic, [w, theta, za, zc]);
            self.make_live(l);
        }
        finite
    }

    /// Replacing traces: every live rule takes its history's step (as for
    /// accumulating traces); then each fired rule, with its total strength, either
    /// keeps that decayed history or has its traces replaced by the fresh ones, its
    /// step becoming `step * fresh` (the history part taken back as
    /// `step * (fresh - history)`; without history, exactly [`OneStep`]'s update).
    ///
    /// The fired rules and their total strengths are those of [`Traces::sum_fired`].
    #[inline]
    fn replacing<const CHECKED: bool>(
        &mut self,
        actor: &mut [f64],
        critic: &mut [f64],
        steps: Steps,
    ) -> bool {
        let scale = self.scale;
        let mut finite = true;
        // By index: `write_rule` and `make_live` borrow all of `self`.
        for i in 0..self.fired.len() {
            let l = self.fired[i];
            let Slot {
                fresh: phi, live, ..
            } = self.slots[l];
            let (history_a, history_c) =
                (scale * self.stored_actor[l], scale * self.stored_critic[l]);
            if live && phi < history_c {
                // The decayed history stays, and so does the step it took.
                continue;
            }
            let fresh_a = steps.eps * phi;
            let (w, theta) = if live {
                (
                    actor[l] + steps.actor * (fresh_a - history_a),
                    critic[l] + steps.critic * (phi - history_c),
                )
            } else {
                // No history: eq. (12)'s one-step update, in `OneStep`'s order.
                self.make_live(l);
                (
                    actor[l] + steps.fresh_actor * phi,
                    critic[l] + steps.critic * phi,
                )
            };
            let (za, zc) = (fresh_a * steps.unscale, phi * steps.unscale);
            finite &= self.write_rule::<CHECKED>(l, actor, critic, [w, theta, za, zc]);
        }
        finite
    }

    /// Lists the distinct rules of `firing` in `fired` and sums each one's
    /// strength into its slot's `fresh` (a system may list a rule more than once).
    #[inline]
    fn sum_fired(&mut self, firing: &Firing) {
        let step = self.step;
        self.fired.clear();
        for &(l, phi) in firing.rules() {
            let slot = &mut self.slots[l];
            if slot.stamp == step {
                slot.fresh += phi;
            } else {
                slot.stamp = step;
                slot.fresh = phi;
                self.fired.push(l);
            }
        }
    }

    /// Stores rule `l`'s new consequents `w`, `theta` and stored traces `za`, `zc`;
    /// returns whether all four are finite (always true when not `CHECKED`).
    #[inline(always)]
    fn write_rule<const CHECKED: bool>(
        &mut self,
        l: usize,
        actor: &mut [f64],
        critic: &mut [f64],
        [w, theta, za, zc]: [f64; 4],
    ) -> bool {
        self.stored_actor[l] = za;
        self.stored_critic[l] = zc;
        actor[l] = w;
        critic[l] = theta;
        !CHECKED || (w.is_finite() & theta.is_finite() & za.is_finite() & zc.is_finite())
    }

    /// Marks rule `l` live (in `active`), if it is not yet.
    #[inline(always)]
    fn make_live(&mut self, l: usize) {
        let slot = &mut self.slots[l];
        if !slot.live {
            slot.live = true;
            self.active.push(l);
        }
    }

    /// Folds a small `scale` into the stored traces and drops the rules whose traces
    /// are both below [`TRACE_CUTOFF`]. Values only shrink: this cannot fail.
    fn renormalise_if_small(&mut self) {
        if self.scale >= RENORMALISE {
            return;
        }
        let scale = self.scale;
        let (mut actor_max, mut critic_max) = (0.0f64, 0.0f64);
        let mut kept = 0;
        for i in 0..self.active.len() {
            let l = self.active[i];
            let (za, zc) = (scale * self.stored_actor[l], scale * self.stored_critic[l]);
            if za.abs() < TRACE_CUTOFF && zc.abs() < TRACE_CUTOFF {
                self.stored_actor[l] = 0.0;
                self.stored_critic[l] = 0.0;
                self.slots[l].live = false;
                continue;
            }
            self.stored_actor[l] = za;
            self.stored_critic[l] = zc;
            actor_max = actor_max.max(za.abs());
            critic_max = critic_max.max(zc.abs());
            self.active[kept] = l;
            kept += 1;
        }
        self.active.truncate(kept);
        self.scale = 1.0;
        self.bounds = TraceBounds {
            actor: actor_max,
            critic: critic_max,
        };
    }

    /// Copies what a step may touch (the checked path only: `O(rules)`).
    fn save(&mut self) {
        let b = &mut self.backup;
        b.stored_actor.clone_from(&self.stored_actor);
        b.stored_critic.clone_from(&self.stored_critic);
        b.slots.clone_from(&self.slots);
        b.active.clone_from(&self.active);
        b.scale = self.scale;
        b.bounds = self.bounds;
    }

    /// Undoes a failed checked step.
    fn restore(&mut self) {
        let b = &self.backup;
        self.stored_actor.copy_from_slice(&b.stored_actor);
        self.stored_critic.copy_from_slice(&b.stored_critic);
        self.slots.copy_from_slice(&b.slots);
        self.active.clear();
        self.active.extend_from_slice(&b.active);
        self.scale = b.scale;
        self.bounds = b.bounds;
    }

    /// The first non-finite value in rule order, trace before consequent.
    fn first_bad(&self, actor: &[f64], critic: &[f64]) -> Error {
        let first_bad = (0..actor.len()).find_map(|l| {
            [
                (Quantity::ActorTrace, self.scale * self.stored_actor[l]),
                (Quantity::CriticTrace, self.scale * self.stored_critic[l]),
                (Quantity::ActorConsequent, actor[l]),
                (Quantity::CriticConsequent, critic[l]),
            ]
            .into_iter()
            .find(|(_, value)| !value.is_finite())
            .map(|(quantity, value)| (quantity, l, value))
        });
        // Only called when some new value is non-finite; the fallback keeps this
        // total.
        let (quantity, index, value) = match first_bad {
            Some((quantity, rule, value)) => (quantity, Some(rule), value),
            None => (Quantity::TdError, None, f64::NAN),
        };
        Error::Diverged {
            quantity,
            index,
            value,
        }
    }
}

impl Update for Traces {
    /// [`OneStep`] for [`TraceKind::None`], the traced step otherwise.
    #[inline]
    fn apply(&mut self, step: &mut UpdateStep<'_>) -> Result<(), Error> {
        match step.params().trace() {
            TraceKind::None => OneStep.apply(step),
            TraceKind::Accumulating => self.traced(step, false),
            TraceKind::Replacing => self.traced(step, true),
        }
    }

    /// Clears the traces.
    #[inline]
    fn start_episode(&mut self) {
        self.clear();
    }
}

#[cfg(test)]
mod tests;
