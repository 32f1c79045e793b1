//! One step of the loop every FACL bench runs (`step`, `interleaved` and
//! `instructions`), so that their figures describe the same work.

use rand_chacha::ChaCha8Rng;
use skfacl_facl::{Learner, Transition};
use std::hint::black_box;

/// `act` on `states[*i]`, then `learn` from it to the next state (wrapping
/// around), and advances `*i`. With `episodic`, each pass through `states` is an
/// episode: started at the first state, terminal at the last and rewarded `-|d'|`
/// there only; otherwise the states are a cycle that never ends, rewarded
/// `-0.01 |d'|`. Returns the TD error.
#[inline(always)]
pub fn step<L: Learner>(
    learner: &mut L,
    states: &[[f64; 3]],
    i: &mut usize,
    episodic: bool,
    rng: &mut ChaCha8Rng,
) -> f64
where
    L::Error: std::fmt::Debug,
{
    let at = *i;
    if episodic && at == 0 {
        learner.start_episode();
    }
    let terminal = episodic && at + 1 == states.len();
    let (s, next) = (&states[at], &states[(at + 1) % states.len()]);
    *i = (at + 1) % states.len();
    let action = learner.act(black_box(s), rng).expect("act");
    let reward = match (episodic, terminal) {
        (true, true) => -next[0].abs(),
        (true, false) => 0.0,
        (false, _) => -0.01 * next[0].abs(),
    };
    let t = Transition::new(s, action, reward, black_box(next), terminal);
    learner.learn(&t).expect("learn")
}
