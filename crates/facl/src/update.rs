//! How a learning step changes the consequents: the [`Update`] trait and the
//! paper's one-step rule, [`OneStep`].

use crate::{Error, UpdateStep};

/// An update rule for the consequents of a [`FaclCore`](crate::FaclCore): given one
/// learning step (the firing of `s_t`, the TD error, the exploration and the
/// hyperparameters, see [`UpdateStep`]), change the actor and critic.
///
/// [`Facl`](crate::Facl) drives one: `td_step`, then [`Update::apply`], then
/// `advance`; [`Update::start_episode`] at the start of every episode and after a
/// terminal transition. [`OneStep`] is the paper's eq. (12), [`Traces`](crate::Traces)
/// adds eligibility traces (and is [`OneStep`] when the parameters ask for none).
///
/// **Contract.** If `apply` fails, the consequents and the update's own state must
/// be as before the call: [`UpdateStep::add_scaled`] keeps this by itself, and [`UpdateStep`]
/// has what an update that writes directly needs.
///
/// A closure `FnMut(&mut UpdateStep<'_>) -> Result<(), Error>` is an update, so a new rule is
/// one line. A critic that learns while the actor stays fixed (evaluating a given
/// policy):
///
/// ```
/// use rand::SeedableRng;
/// use rand_chacha::ChaCha8Rng;
/// use skfacl_facl::{Facl, FaclParams, Learner, UpdateStep, Transition};
///
/// let params = FaclParams::default().with_critic_rate(0.5).check()?;
/// let critic_only = |step: &mut UpdateStep<'_>| {
///     let alpha_delta = step.params().critic_rate() * step.delta();
///     step.add_scaled(0.0, alpha_delta)
/// };
/// let mut learner = Facl::with_update(Facl::paper_grid(), params, critic_only);
/// let mut rng = ChaCha8Rng::seed_from_u64(3);
/// let s = [0.0, 0.0, 0.0];
/// let action = learner.act(&s, &mut rng)?;
/// learner.learn(&Transition::new(&s, action, 1.0, &s, true))?;
/// assert_eq!(learner.critic()[13], 0.5);
/// assert!(learner.actor().iter().all(|&w| w == 0.0));
/// # Ok::<(), skfacl_facl::Error>(())
/// ```
pub trait Update {
    /// Changes the consequents for one learning step.
    ///
    /// # Errors
    /// Typically [`Error::Diverged`] for a value that would become non-finite; the
    /// consequents and the update are then as before the call.
    fn apply(&mut self, step: &mut UpdateStep<'_>) -> Result<(), Error>;

    /// Forgets what the update carries from step to step within an episode (the
    /// traces of [`Traces`](crate::Traces)). Default: nothing.
    fn start_episode(&mut self) {}
}

impl<G: FnMut(&mut UpdateStep<'_>) -> Result<(), Error>> Update for G {
    #[inline]
    fn apply(&mut self, step: &mut UpdateStep<'_>) -> Result<(), Error> {
        self(step)
    }
}

/// The paper's TD(0) update, eq. (12): `w_l += beta delta eps phi_l(s)` and
/// `theta_l += alpha delta phi_l(s)` over the rules fired by `s_t`, with the same
/// `delta` and the consequents before the step for both (so the order of lines
/// 14–15 of Algorithm 1 does not matter). Keeps no state; `lambda` and the trace
/// kind of the parameters are not read.
///
/// [`Facl`](crate::Facl) takes this path whenever its parameters ask for no traces;
/// `Facl<F, OneStep>` is one-step FACL without even the branch.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct OneStep;

impl Update for OneStep {
    #[inline]
    fn apply(&mut self, step: &mut UpdateStep<'_>) -> Result<(), Error> {
        let params = step.params();
        let (delta, eps) = (step.delta(), step.exploration());
        step.add_scaled(
            params.actor_rate() * delta * eps,
            params.critic_rate() * delta,
        )
    }
}
