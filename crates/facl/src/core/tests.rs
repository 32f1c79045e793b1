//! Unit tests of the core: the firing cache, the bounds and rollback, and agreement
//! with [`Facl`](crate::Facl).

#![allow(
    clippy::float_cmp,
    clippy::disallowed_methods,
    reason = "hand-computed values are exact dyadic rationals; tests make up states with std's math"
)]

use super::*;
use crate::test_systems::{exploring, grid1, half_rates, huge_exploration};
use crate::{FaclParams, Learner};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

/// A state that counts the fuzzifications it causes.
#[derive(Debug)]
struct Counting {
    grid: RuleGrid,
    calls: std::cell::Cell<usize>,
}

impl FuzzyInference for Counting {
    fn num_inputs(&self) -> usize {
        self.grid.num_inputs()
    }
    fn num_rules(&self) -> usize {
        self.grid.num_rules()
    }
    fn max_fired(&self) -> usize {
        self.grid.max_fired()
    }
    fn fire(&self, inputs: &[f64], firing: &mut Firing) -> Result<(), skfacl_fuzzy::Error> {
        self.calls.set(self.calls.get() + 1);
        self.grid.fire(inputs, firing)
    }
}

/// One learning step through the core with eq. (12) (`Facl` without traces).
fn learn<F: FuzzyInference>(
    core: &mut FaclCore<F>,
    params: &FaclValidParams,
    t: &Transition<'_>,
) -> Result<f64, Error> {
    let mut step = core.td_step(t, params)?;
    let delta = step.delta();
    let eps = step.exploration();
    step.add_scaled(
        params.actor_rate() * delta * eps,
        params.critic_rate() * delta,
    )?;
    core.advance(t);
    Ok(delta)
}

#[test]
fn each_state_is_fuzzified_once_in_the_usual_loop() {
    let fis = Counting {
        grid: RuleGrid::uniform(&[(-1.0, 1.0); 3], 3).unwrap(),
        calls: std::cell::Cell::new(0),
    };
    let params = FaclValidParams::default();
    let mut core = FaclCore::new(fis);
    let mut rng = ChaCha8Rng::seed_from_u64(9);
    let states: Vec<[f64; 3]> = (0..50)
        .map(|i| {
            let x = i as f64 * 0.037;
            [x.sin(), x.cos(), (2.0 * x).sin()]
        })
        .collect();
    for w in states.windows(2) {
        let a = core.act(&w[0], params.sigma(), &mut rng).unwrap();
        learn(
            &mut core,
            &params,
            &Transition::new(&w[0], a, -0.1, &w[1], false),
        )
        .unwrap();
    }
    assert_eq!(core.fis().calls.get(), states.len());
    // A state that differs from the cached one is fuzzified (not trusted).
    let a = core.act(&[0.0, 0.0, 0.0], 0.02, &mut rng).unwrap();
    assert_eq!(core.fis().calls.get(), states.len() + 1);
    let t = Transition::new(&[0.1, 0.0, 0.0], a, 0.0, &[0.2, 0.0, 0.0], false);
    learn(&mut core, &params, &t).unwrap();
    assert_eq!(core.fis().calls.get(), states.len() + 3);
}

#[test]
fn buffers_are_not_reallocated_by_steps() {
    let params = FaclValidParams::default();
    let mut core = FaclCore::new(RuleGrid::uniform(&[(-1.0, 1.0); 3], 7).unwrap());
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    let (s0, s1) = ([0.1, 0.2, 0.3], [0.3, 0.2, 0.1]);
    let a = core.act(&s0, 0.02, &mut rng).unwrap();
    learn(
        &mut core,
        &params,
        &Transition::new(&s0, a, 0.5, &s1, false),
    )
    .unwrap();
    let pointers = |c: &FaclCore| {
        let mut p = [
            c.actor.as_ptr() as usize,
            c.critic.as_ptr() as usize,
            c.firing.rules().as_ptr() as usize,
            c.next_firing.rules().as_ptr() as usize,
            c.cached_state.as_ptr() as usize,
            c.next_state.as_ptr() as usize,
        ];
        // Swapped buffers trade places; compare the sets.
        p[2..4].sort_unstable();
        p[4..6].sort_unstable();
        p
    };
    let before = pointers(&core);
    for i in 0..1000 {
        let s = [(i as f64 * 0.01).sin(), 0.3, -0.2];
        let next = [(i as f64 * 0.01 + 0.01).sin(), 0.3, -0.2];
        let a = core.act(&s, 0.02, &mut rng).unwrap();
        let t = Transition::new(&s, a, -s[0].abs(), &next, i % 97 == 0);
        learn(&mut core, &params, &t).unwrap();
    }
    assert_eq!(pointers(&core), before);
    // No checked step was needed, so no copy was ever made.
    assert_eq!(core.guard.saved_actor.capacity(), 0);
}

#[test]
fn the_bounds_hold_the_consequents_and_drift_only_upwards() {
    let params = FaclParams::default()
        .with_critic_rate(0.5)
        .with_actor_rate(0.5)
        .with_sigma(0.5)
        .check()
        .unwrap();
    let mut core =
        FaclCore::with_consequents(grid1(), &[0.5, -2.0, 0.25], &[1.0, 3.0, -4.0]).unwrap();
    assert_eq!((core.guard.actor, core.guard.critic), (2.0, 4.0));
    let mut rng = ChaCha8Rng::seed_from_u64(2);
    let mut s = 0.3f64;
    for i in 0..300 {
        let next = -0.9 * s + 0.05;
        let a = core.act(&[s], params.sigma(), &mut rng).unwrap();
        let (state, next_state) = ([s], [next]);
        let reward = (i % 7) as f64 - 3.0;
        let t = Transition::new(&state, a, reward, &next_state, i % 50 == 49);
        let before = (core.guard.actor, core.guard.critic);
        learn(&mut core, &params, &t).unwrap();
        assert!(core.guard.actor >= max_abs(&core.actor), "step {i}");
        assert!(core.guard.critic >= max_abs(&core.critic), "step {i}");
        assert!(core.guard.actor >= before.0 && core.guard.critic >= before.1);
        s = next;
    }
    // Setting consequents makes the bounds exact again.
    core.set_critic(&[0.0, 0.5, 0.0]).unwrap();
    assert_eq!(core.guard.critic, 0.5);
}

#[test]
fn total_strength_adds_every_entry() {
    assert_eq!(total_strength(&[]), 0.0);
    assert_eq!(total_strength(&[(0, 0.25)]), 0.25);
    assert_eq!(total_strength(&[(0, 0.25), (1, -0.5), (1, 0.125)]), 0.875);
}

#[test]
fn a_failed_update_can_be_retried_from_the_same_caches() {
    let params = half_rates();
    let mut core =
        FaclCore::with_consequents(grid1(), &[1.0, 2.0, 3.0], &[-1.0, 0.0, 1.0]).unwrap();
    let huge = huge_exploration();
    // delta = 1e300 is finite, but beta * delta * eps = 5e599 overflows.
    let t = Transition::new(&[0.3], huge, 1e300, &[0.6], false);
    assert!(matches!(
        learn(&mut core, &params, &t),
        Err(Error::Diverged {
            quantity: Quantity::ActorConsequent,
            index: Some(1),
            ..
        })
    ));
    assert_eq!(core.actor(), &[1.0, 2.0, 3.0]);
    assert_eq!(core.critic(), &[-1.0, 0.0, 1.0]);
    // The same transition with a sane reward and action goes through, as it
    // does on a fresh core.
    let sane = Transition::new(&[0.3], Action::greedy(0.1), 1.0, &[0.6], false);
    let mut fresh =
        FaclCore::with_consequents(grid1(), &[1.0, 2.0, 3.0], &[-1.0, 0.0, 1.0]).unwrap();
    let (a, b) = (
        learn(&mut core, &params, &sane).unwrap(),
        learn(&mut fresh, &params, &sane).unwrap(),
    );
    assert_eq!(a.to_bits(), b.to_bits());
    assert_eq!(core.actor(), fresh.actor());
    assert_eq!(core.critic(), fresh.critic());
    assert_eq!(core.greedy(&[0.6]).unwrap(), fresh.greedy(&[0.6]).unwrap());
}

#[test]
fn the_core_computes_what_facl_computes() {
    // `Facl` is the core plus an update: without traces, the two agree.
    let params = exploring();
    let mut facl = crate::Facl::new(grid1(), params);
    let mut core = FaclCore::new(grid1());
    let (mut rng_a, mut rng_b) = (ChaCha8Rng::seed_from_u64(4), ChaCha8Rng::seed_from_u64(4));
    let mut s = 0.8f64;
    for i in 0..200 {
        let next = 0.95 * s - 0.1 * (i as f64 * 0.3).sin();
        let a = facl.act(&[s], &mut rng_a).unwrap();
        let b = core.act(&[s], params.sigma(), &mut rng_b).unwrap();
        assert_eq!(a, b);
        let r = -a.explored * a.explored;
        let da = facl.learn(&Transition::new(&[s], a, r, &[next], false));
        let db = learn(
            &mut core,
            &params,
            &Transition::new(&[s], b, r, &[next], false),
        );
        assert_eq!(da.unwrap().to_bits(), db.unwrap().to_bits());
        s = next;
    }
    assert_eq!(facl.actor(), core.actor());
    assert_eq!(facl.critic(), core.critic());
}
