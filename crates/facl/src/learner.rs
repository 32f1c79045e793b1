//! The narrow interface an agent drives: [`Learner`], with [`Action`] and
//! [`Transition`].

use rand::RngCore;

/// The action chosen for a state: the greedy output `a` of the actor (eq. 5) and the
/// explored action `a' = a + eps` actually sent to the environment (eq. 8).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Action {
    /// `a_t`, the actor's output.
    pub greedy: f64,
    /// `a'_t = a_t + eps`, the action to apply.
    pub explored: f64,
}

impl Action {
    /// An action without exploration (`a' = a`).
    pub fn greedy(value: f64) -> Self {
        Self {
            greedy: value,
            explored: value,
        }
    }

    /// The exploration noise `eps = a' - a` that eq. (12) multiplies in.
    #[inline]
    pub fn exploration(&self) -> f64 {
        self.explored - self.greedy
    }
}

/// One step of experience `(s_t, a_t, r_t, s_{t+1})`.
#[derive(Debug, Clone, Copy)]
pub struct Transition<'a> {
    /// `s_t`, the state the action was chosen in.
    pub state: &'a [f64],
    /// The action returned by [`Learner::act`] for `state`.
    pub action: Action,
    /// `r_t`, the reward received.
    pub reward: f64,
    /// `s_{t+1}`, the state reached. Not read when `terminal` is set.
    pub next_state: &'a [f64],
    /// `s_{t+1}` ends the episode: its value is taken as 0 (eq. 4).
    pub terminal: bool,
}

impl<'a> Transition<'a> {
    /// A transition (all fields in order).
    pub fn new(
        state: &'a [f64],
        action: Action,
        reward: f64,
        next_state: &'a [f64],
        terminal: bool,
    ) -> Self {
        Self {
            state,
            action,
            reward,
            next_state,
            terminal,
        }
    }
}

/// A learner that an agent drives step by step: choose an action for a state, then
/// learn from the transition it led to.
///
/// This is all an SK-FACL agent needs; [`Facl`](crate::Facl) implements it, with or
/// without eligibility traces (it clears them in [`Learner::start_episode`]), and so
/// could a fuzzy Q-learner built on [`FaclCore`](crate::FaclCore) (its "greedy"
/// action is the arg-max, its "explored" one the action taken).
///
/// Randomness is passed in as `&mut dyn RngCore` (any generator, `&mut rng` coerces),
/// so the trait is object safe: `Box<dyn Learner<Error = E>>` is a learner, and a
/// runtime choice between learners needs no closed enum. A learner never uses a
/// global or thread-local generator.
///
/// ```
/// use rand::SeedableRng;
/// use rand_chacha::ChaCha8Rng;
/// use skfacl_facl::{Facl, FaclParams, Learner, Transition};
///
/// fn one_step<L: Learner>(learner: &mut L, rng: &mut ChaCha8Rng) -> Result<f64, L::Error> {
///     let (s, s_next) = ([1.0, 0.2, 0.0], [0.5, 0.1, 0.0]);
///     let action = learner.act(&s, rng)?;
///     let reward = -action.explored.abs();
///     learner.learn(&Transition::new(&s, action, reward, &s_next, false))
/// }
///
/// let mut facl = Facl::new(Facl::paper_grid(), FaclParams::default().check()?);
/// let mut rng = ChaCha8Rng::seed_from_u64(7);
/// let delta = one_step(&mut facl, &mut rng)?;
/// assert!(delta.is_finite());
///
/// // Chosen at run time, behind a box.
/// let mut boxed: Box<dyn Learner<Error = skfacl_facl::Error>> = Box::new(facl);
/// assert!(one_step(&mut boxed, &mut rng)?.is_finite());
/// # Ok::<(), skfacl_facl::Error>(())
/// ```
pub trait Learner {
    /// What can go wrong (bad input, divergence).
    type Error: std::error::Error + Send + Sync + 'static;

    /// Greedy and explored action for `state`.
    ///
    /// # Errors
    /// A state the learner cannot evaluate (wrong length, NaN), or a non-finite
    /// output.
    fn act(&mut self, state: &[f64], rng: &mut dyn RngCore) -> Result<Action, Self::Error>;

    /// Learn from one transition; returns the TD error.
    ///
    /// # Errors
    /// Bad input, or an update that would make a parameter non-finite (the learner
    /// is then left as before the call).
    fn learn(&mut self, transition: &Transition<'_>) -> Result<f64, Self::Error>;

    /// Called at the start of every episode (default: nothing; a traces learner clears
    /// its traces).
    fn start_episode(&mut self) {}

    /// Length of the state vector the learner reads, if it knows it (default:
    /// `None`). A composition checks it against its feature map's dimension when it
    /// is built, so that a mismatch is refused there, naming both dimensions, rather
    /// than at the first action.
    fn num_inputs(&self) -> Option<usize> {
        None
    }

    /// What the learner has learned, to put back later with [`Learner::set_state`]
    /// (default: `None`, the learner cannot save its state). Object safe, so a
    /// `Box<dyn Learner>` can be snapshotted ([`Snapshot`]) where it cannot be
    /// cloned.
    fn state(&self) -> Option<LearnerState> {
        None
    }

    /// Puts back a state saved by [`Learner::state`]; returns false (and changes
    /// nothing) if `state` is not one this learner can take (default: false).
    fn set_state(&mut self, state: &LearnerState) -> bool {
        let _ = state;
        false
    }
}

/// The learned values of a learner, as [`Learner::state`] saves them: a list of
/// vectors whose meaning is the learner's (for [`Facl`](crate::Facl): the actor's
/// and the critic's consequents).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct LearnerState {
    parts: Vec<Vec<f64>>,
}

impl LearnerState {
    /// A state made of `parts`.
    #[must_use]
    pub fn new(parts: Vec<Vec<f64>>) -> Self {
        Self { parts }
    }

    /// The parts, in the order they were given.
    #[must_use]
    pub fn parts(&self) -> &[Vec<f64>] {
        &self.parts
    }
}

/// A learner whose state a guarded trainer can keep and put back (what
/// `sk_facl::train_guarded` asks of a learner instead of `Clone`).
///
/// Every `Clone` learner is one (the snapshot is a clone, put back with
/// `clone_from`, bit for bit); so is a boxed learner `Box<dyn Learner<Error = E>>`,
/// through [`Learner::state`] and [`Learner::set_state`].
pub trait Snapshot {
    /// What a snapshot holds.
    type State;

    /// The current state, or `None` if this learner cannot save it.
    fn snapshot(&self) -> Option<Self::State>;

    /// Puts back a state from [`Snapshot::snapshot`]; false if it could not.
    fn restore(&mut self, state: &Self::State) -> bool;
}

impl<L: Learner + Clone> Snapshot for L {
    type State = L;

    fn snapshot(&self) -> Option<L> {
        Some(self.clone())
    }

    fn restore(&mut self, state: &L) -> bool {
        self.clone_from(state);
        true
    }
}

/// Implements [`Snapshot`] for boxed learners through their saved state.
macro_rules! snapshot_boxed {
    ($($dyn_learner:ty),*) => {
        $(
            impl<'a, E> Snapshot for Box<$dyn_learner>
            where
                E: std::error::Error + Send + Sync + 'static,
            {
                type State = LearnerState;

                fn snapshot(&self) -> Option<LearnerState> {
                    self.state()
                }

                fn restore(&mut self, state: &LearnerState) -> bool {
                    self.set_state(state)
                }
            }
        )*
    };
}

snapshot_boxed!(
    dyn Learner<Error = E> + 'a,
    dyn Learner<Error = E> + Send + 'a,
    dyn Learner<Error = E> + Send + Sync + 'a
);

/// Implements [`Learner`] for pointers to a learner, forwarding every method.
macro_rules! forward_learner {
    ($($pointer:ty),*) => {
        $(
            impl<L: Learner + ?Sized> Learner for $pointer {
                type Error = L::Error;

                fn act(&mut self, state: &[f64], rng: &mut dyn RngCore) -> Result<Action, Self::Error> {
                    (**self).act(state, rng)
                }

                fn learn(&mut self, transition: &Transition<'_>) -> Result<f64, Self::Error> {
                    (**self).learn(transition)
                }

                fn start_episode(&mut self) {
                    (**self).start_episode();
                }

                fn num_inputs(&self) -> Option<usize> {
                    (**self).num_inputs()
                }

                fn state(&self) -> Option<LearnerState> {
                    (**self).state()
                }

                fn set_state(&mut self, state: &LearnerState) -> bool {
                    (**self).set_state(state)
                }
            }
        )*
    };
}

forward_learner!(&mut L, Box<L>);

#[cfg(test)]
#[allow(
    clippy::float_cmp,
    reason = "hand-computed values are exact dyadic rationals"
)]
mod tests {
    use super::*;

    #[test]
    fn exploration_is_the_difference() {
        let a = Action {
            greedy: 0.25,
            explored: 0.75,
        };
        assert_eq!(a.exploration(), 0.5);
        assert_eq!(Action::greedy(0.3).exploration(), 0.0);
    }
}
