//! Learning on tasks with a known best action, and determinism.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use skfacl_facl::{Facl, FaclParams, FaclValidParams, Learner, Transition};
use skfacl_fuzzy::RuleGrid;

use crate::strategies::bits;

/// The best correction of both tasks below.
const BEST: f64 = 0.37;

/// Rates suited to the tests (the paper's 0.001 would need millions of steps).
fn test_params(actor_rate: f64) -> FaclValidParams {
    FaclParams::default()
        .with_critic_rate(0.3)
        .with_actor_rate(actor_rate)
        .with_gamma(0.9)
        .with_sigma(0.1)
        .check()
        .unwrap()
}

/// Worst distance of the greedy action from `BEST` over a sweep of states
/// (including saturated ones).
fn worst_error(facl: &mut Facl, lo: f64, hi: f64) -> f64 {
    (0..=40)
        .map(|i| {
            let s = lo + (hi - lo) * i as f64 / 40.0;
            (facl.greedy(&[s]).unwrap() - BEST).abs()
        })
        .fold(0.0, f64::max)
}

/// One-step task: the state is drawn uniformly, the episode ends after one action,
/// reward `-(a' - c)^2`. The best action is `c` in every state, so every consequent
/// must converge to `c`.
fn bandit(seed: u64, steps: usize) -> Facl {
    let grid = RuleGrid::uniform(&[(-1.0, 1.0)], 3).unwrap();
    // A slow actor: low stationary noise around c.
    let mut facl = Facl::new(grid, test_params(0.1));
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    for _ in 0..steps {
        let s = [rng.random_range(-1.2..1.2)];
        let action = facl.act(&s, &mut rng).unwrap();
        let reward = -(action.explored - BEST).powi(2);
        facl.learn(&Transition::new(&s, action, reward, &s, true))
            .unwrap();
    }
    facl
}

#[test]
fn one_step_task_converges_to_the_best_action_for_several_seeds() {
    for seed in 0..6 {
        let mut facl = bandit(seed, 20_000);
        let err = worst_error(&mut facl, -1.5, 1.5);
        assert!(err < 0.05, "seed {seed}: worst |a(s) - c| = {err}");
        for &w in facl.actor() {
            assert!(
                (w - BEST).abs() < 0.05,
                "seed {seed}: actor {:?}",
                facl.actor()
            );
        }
    }
}

#[test]
fn the_actor_starts_far_from_the_best_action() {
    // The convergence test is not trivially met: early on the actor is still far off.
    let mut facl = bandit(0, 20);
    assert!(worst_error(&mut facl, -1.5, 1.5) > 0.2);
}

/// A continuing tracking task: a heading error drifts around a circle of states
/// (two inputs, independent of the action), the pursuer's correction `a'` is scored
/// `-(a' - c)^2`: the target's constant turn rate `c` is the best correction. The
/// transitions are not terminal, so `V(s')` and the swapped firing are exercised.
fn tracking(seed: u64, steps: usize) -> Facl {
    let grid = RuleGrid::uniform(&[(-1.0, 1.0), (-1.0, 1.0)], 3).unwrap();
    // A faster actor: the rules at the circle's edges fire weakly.
    let mut facl = Facl::new(grid, test_params(0.3));
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut phase: f64 = rng.random_range(0.0..std::f64::consts::TAU);
    let mut state = [phase.cos(), phase.sin()];
    for _ in 0..steps {
        let action = facl.act(&state, &mut rng).unwrap();
        let reward = -(action.explored - BEST).powi(2);
        phase += rng.random_range(0.0..0.3);
        let next = [phase.cos(), phase.sin()];
        facl.learn(&Transition::new(&state, action, reward, &next, false))
            .unwrap();
        state = next;
    }
    facl
}

#[test]
fn continuing_tracking_task_converges_for_several_seeds() {
    for seed in 10..15 {
        let mut facl = tracking(seed, 40_000);
        for i in 0..32 {
            let phase = i as f64 * std::f64::consts::TAU / 32.0;
            let err = (facl.greedy(&[phase.cos(), phase.sin()]).unwrap() - BEST).abs();
            assert!(err < 0.05, "seed {seed}, phase {phase}: |a(s) - c| = {err}");
        }
        // The critic learned the discounted return of the best policy's reward,
        // about -sigma^2 / (1 - gamma) = -0.1, not zero.
        let v = facl.value(&[1.0, 0.0]).unwrap();
        assert!(v < -0.02 && v > -0.5, "seed {seed}: V = {v}");
    }
}

#[test]
fn same_seed_gives_bit_identical_parameters() {
    let a = tracking(77, 3_000);
    let b = tracking(77, 3_000);
    assert_eq!(bits(a.actor()), bits(b.actor()));
    assert_eq!(bits(a.critic()), bits(b.critic()));
    let c = tracking(78, 3_000);
    assert_ne!(bits(a.actor()), bits(c.actor()));
}

#[test]
fn paper_defaults_run_on_the_paper_grid() {
    // The paper's rates are slow: after a short run the actor has moved, stays finite
    // and small.
    let mut facl = Facl::paper();
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    let mut s = [8.0, 0.5, -0.2];
    for t in 0..5_000 {
        let action = facl.act(&s, &mut rng).unwrap();
        let next = [
            s[0] * 0.999,
            (t as f64 * 0.01).sin(),
            (t as f64 * 0.01).cos() * 0.01,
        ];
        let reward = -(action.explored - 0.1).abs();
        facl.learn(&Transition::new(&s, action, reward, &next, false))
            .unwrap();
        s = next;
    }
    assert!(facl.actor().iter().any(|&w| w != 0.0));
    assert!(facl.actor().iter().all(|w| w.is_finite() && w.abs() < 1.0));
}
