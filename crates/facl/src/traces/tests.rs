//! Unit tests of the traces: hand-computed steps, episodes, the live set, the
//! careful path and rollback, and `gamma lambda = 0` against one-step FACL.

#![allow(
    clippy::float_cmp,
    clippy::disallowed_methods,
    reason = "hand-computed values are exact dyadic rationals; tests make up states with std's math"
)]

use super::*;
use crate::test_systems::{Doubled, assert_diverged_to_infinity, exploring, grid1};
use crate::{Action, Facl, FaclLambdaParams, FaclParams, FaclValidParams, Learner, Transition};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use skfacl_fuzzy::RuleGrid;

/// alpha = 1/2, beta = 1/4, gamma = 1/2, lambda = 1/2: decay 1/4.
fn hand_params(trace: TraceKind) -> FaclValidParams {
    FaclLambdaParams::default()
        .with_facl(
            FaclParams::default()
                .with_critic_rate(0.5)
                .with_actor_rate(0.25)
                .with_gamma(0.5),
        )
        .with_lambda(0.5)
        .with_trace(trace)
        .check()
        .unwrap()
}

fn hand_learner(trace: TraceKind) -> Facl {
    Facl::with_consequents(
        grid1(),
        hand_params(trace),
        &[0.5, 0.5, 0.5],
        &[1.0, 2.0, 4.0],
    )
    .unwrap()
}

fn explore(eps: f64) -> Action {
    Action {
        greedy: 0.0,
        explored: eps,
    }
}

/// Step 1: s = 0.5 fires rules 1, 2 at 0.5 each; s' = -0.25 fires rule 0 at 0.25
/// and rule 1 at 0.75. V(s) = 0.5*2 + 0.5*4 = 3, V(s') = 0.25*1 + 0.75*2 = 1.75,
/// delta = 1 + 0.5*1.75 - 3 = -1.125, eps = 0.5. No history: z_c = (0, .5, .5),
/// z_a = eps z_c = (0, .25, .25); theta += 0.5*(-1.125)*z_c: -0.28125 on rules
/// 1, 2; w += 0.25*(-1.125)*z_a: -0.0703125 on rules 1, 2.
fn step_one(learner: &mut Facl) {
    let delta = learner
        .learn(&Transition::new(&[0.5], explore(0.5), 1.0, &[-0.25], false))
        .unwrap();
    assert_eq!(delta, -1.125);
    assert_eq!(learner.critic_traces(), &[0.0, 0.5, 0.5]);
    assert_eq!(learner.actor_traces(), &[0.0, 0.25, 0.25]);
    assert_eq!(learner.critic(), &[1.0, 1.71875, 3.71875]);
    assert_eq!(learner.actor(), &[0.5, 0.4296875, 0.4296875]);
}

/// Step 2: s = -0.9375 fires rule 0 at 0.9375 and rule 1 at 0.0625; s'' = -1
/// fires rule 0 alone. V(s) = 0.9375*1 + 0.0625*1.71875 = 1.044921875,
/// V(s'') = 1, delta = 0.5 + 0.5*1 - 1.044921875 = -0.044921875, eps = -0.25.
/// Decayed history (x 1/4): z_c = 0.125 and z_a = 0.0625 on rules 1 and 2.
/// alpha delta = -0.0224609375, beta delta = -0.01123046875.
fn step_two(learner: &mut Facl) -> f64 {
    learner
        .learn(&Transition::new(
            &[-0.9375],
            explore(-0.25),
            0.5,
            &[-1.0],
            false,
        ))
        .unwrap()
}

/// What [`two_steps`] checks after step 2.
struct AfterTwo {
    critic_traces: [f64; 3],
    actor_traces: [f64; 3],
    critic: [f64; 3],
    actor: [f64; 3],
}

/// A fresh [`hand_learner`] through [`step_one`] and [`step_two`], checked against
/// `expected`; returned for further steps.
#[track_caller]
fn two_steps(trace: TraceKind, expected: &AfterTwo) -> Facl {
    let mut learner = hand_learner(trace);
    step_one(&mut learner);
    assert_eq!(step_two(&mut learner), -0.044921875);
    assert_eq!(learner.critic_traces(), &expected.critic_traces);
    assert_eq!(learner.actor_traces(), &expected.actor_traces);
    assert_eq!(learner.critic(), &expected.critic);
    assert_eq!(learner.actor(), &expected.actor);
    learner
}

#[test]
fn two_accumulating_steps_match_the_hand_computation() {
    two_steps(
        TraceKind::Accumulating,
        &AfterTwo {
            // Rule 0, fresh: z_c = 0.9375, z_a = -0.25*0.9375 = -0.234375.
            // Rule 1: z_c = 0.125 + 0.0625 = 0.1875, z_a = 0.0625 - 0.25*0.0625 = 0.046875.
            // Rule 2, history only: z_c = 0.125, z_a = 0.0625.
            critic_traces: [0.9375, 0.1875, 0.125],
            actor_traces: [-0.234375, 0.046875, 0.0625],
            // theta: 1 - 0.0224609375*0.9375, 1.71875 - 0.0224609375*0.1875,
            // 3.71875 - 0.0224609375*0.125.
            critic: [0.97894287109375, 1.71453857421875, 3.7159423828125],
            // w: 0.5 + 0.01123046875*0.234375 = 65881/2^17,
            // 0.4296875 - 0.01123046875*0.046875, 0.4296875 - 0.01123046875*0.0625.
            actor: [65881.0 / 131072.0, 0.42916107177734375, 0.428985595703125],
        },
    );
}

#[test]
fn two_replacing_steps_match_the_hand_computation() {
    let mut learner = two_steps(
        TraceKind::Replacing,
        &AfterTwo {
            // Rule 0: no history, replaced. Rule 1: phi = 0.0625 < 0.125, the history
            // wins and both traces just decay. Rule 2: decays.
            critic_traces: [0.9375, 0.125, 0.125],
            actor_traces: [-0.234375, 0.0625, 0.0625],
            critic: [0.97894287109375, 1.7159423828125, 3.7159423828125],
            actor: [65881.0 / 131072.0, 0.428985595703125, 0.428985595703125],
        },
    );
    // A third step at s = 0.5 fires rules 1, 2 at 0.5 > 0.25 * 0.125: both are
    // replaced by the fresh eligibility, rule 0 decays.
    learner
        .learn(&Transition::new(&[0.5], explore(0.125), 0.0, &[0.5], false))
        .unwrap();
    assert_eq!(learner.critic_traces(), &[0.234375, 0.5, 0.5]);
    assert_eq!(learner.actor_traces(), &[-0.05859375, 0.0625, 0.0625]);
}

#[test]
fn a_terminal_transition_ignores_the_next_state_and_clears_the_traces() {
    let params = hand_params(TraceKind::Accumulating);
    let mut learner = Facl::with_consequents(grid1(), params, &[0.0; 3], &[5.0; 3]).unwrap();
    // V(s') would be 5 if read; NaN would be an error if fuzzified.
    let delta = learner
        .learn(&Transition::new(
            &[0.0],
            explore(0.25),
            2.0,
            &[f64::NAN],
            true,
        ))
        .unwrap();
    assert_eq!(delta, 2.0 - 5.0);
    // Rule 1 alone fires at s = 0: theta += 0.5*(-3), w += 0.25*(-3)*0.25.
    assert_eq!(learner.critic(), &[5.0, 3.5, 5.0]);
    assert_eq!(learner.actor(), &[0.0, -0.1875, 0.0]);
    assert!(learner.critic_traces().iter().all(|&z| z == 0.0));
    assert!(learner.actor_traces().iter().all(|&z| z == 0.0));
    assert!(learner.update().active.is_empty());
    // A fresh episode starts without history: the next step is a one-step update.
    learner
        .learn(&Transition::new(&[0.0], explore(0.0), 0.0, &[0.0], false))
        .unwrap();
    assert_eq!(learner.critic_traces(), &[0.0, 1.0, 0.0]);
}

#[test]
fn start_episode_clears_the_traces_only() {
    let mut learner = hand_learner(TraceKind::Accumulating);
    step_one(&mut learner);
    let (actor, critic) = (learner.actor().to_vec(), learner.critic().to_vec());
    learner.start_episode();
    assert_eq!(learner.critic_traces(), &[0.0; 3]);
    assert_eq!(learner.actor_traces(), &[0.0; 3]);
    assert_eq!(learner.actor(), actor.as_slice());
    assert_eq!(learner.critic(), critic.as_slice());
    assert!(learner.update().active.is_empty() && learner.update().slots.iter().all(|s| !s.live));
    // Without history, step two is a pure one-step update: rule 1 keeps only its
    // fresh trace 0.0625 and rule 2 is untouched.
    step_two(&mut learner);
    assert_eq!(learner.critic_traces(), &[0.9375, 0.0625, 0.0]);
    assert_eq!(learner.critic()[2], 3.71875);
}

#[test]
fn negligible_traces_leave_the_active_set() {
    let params = FaclLambdaParams::default()
        .with_facl(FaclParams::default().with_gamma(0.5))
        .with_lambda(0.5)
        .check()
        .unwrap();
    let mut learner = Facl::new(grid1(), params);
    learner
        .learn(&Transition::new(&[-1.0], explore(0.1), 1.0, &[1.0], false))
        .unwrap();
    assert_eq!(learner.update().active, vec![0]);
    // Rule 0's trace 1 decays by 1/4 per step while rule 2 fires. The scale,
    // 4^-(k+1) (the first step decayed it too), drops below 2^-32 at k = 16 and
    // is folded in (trace 2^-32 >= EPSILON = 2^-52: kept); 17 steps later, at
    // k = 33, the trace 2^-66 is below the cut-off: dropped.
    for k in 1..=40 {
        learner
            .learn(&Transition::new(&[1.0], explore(0.1), 0.0, &[1.0], false))
            .unwrap();
        let expected = if k < 33 { 0.25f64.powi(k) } else { 0.0 };
        assert_eq!(learner.critic_traces()[0], expected, "step {k}");
        assert_eq!(learner.update().slots[0].live, k < 33, "step {k}");
        if k == 16 || k == 33 {
            assert_eq!(learner.update().scale, 1.0, "step {k}");
        }
    }
    assert_eq!(learner.update().active, vec![2]);
    assert_eq!(learner.actor_traces()[0], 0.0);
    assert!(!learner.update().slots[0].live);
}

#[test]
fn a_rule_listed_twice_counts_with_its_total_strength() {
    for trace in [TraceKind::Accumulating, TraceKind::Replacing] {
        let params = hand_params(trace);
        let mut doubled =
            Facl::with_consequents(Doubled(grid1()), params, &[0.5, 0.5, 0.5], &[1.0, 2.0, 4.0])
                .unwrap();
        let mut single = hand_learner(trace);
        step_one(&mut single);
        step_two(&mut single);
        for (s, eps, r, s_next) in [(0.5, 0.5, 1.0, -0.25), (-0.9375, -0.25, 0.5, -1.0)] {
            doubled
                .learn(&Transition::new(&[s], explore(eps), r, &[s_next], false))
                .unwrap();
        }
        // Halves of dyadic strengths sum exactly.
        assert_eq!(doubled.critic_traces(), single.critic_traces(), "{trace:?}");
        assert_eq!(doubled.actor_traces(), single.actor_traces(), "{trace:?}");
        assert_eq!(doubled.critic(), single.critic(), "{trace:?}");
        assert_eq!(doubled.actor(), single.actor(), "{trace:?}");
    }
}

#[test]
fn an_overflowing_trace_is_an_error_and_nothing_changes() {
    // gamma = lambda = 1: traces never decay. Critic zero and reward zero give
    // delta = 0, so the consequents stay 0 while the actor trace grows by eps.
    let params = FaclLambdaParams::default()
        .with_facl(FaclParams::default().with_gamma(1.0))
        .with_lambda(1.0)
        .check()
        .unwrap();
    let mut learner = Facl::new(grid1(), params);
    let t = Transition::new(&[0.0], explore(1e308), 0.0, &[0.5], false);
    learner.learn(&t).unwrap();
    assert_eq!(learner.actor_traces(), &[0.0, 1e308, 0.0]);
    let (traces, active) = (
        learner.actor_traces().to_vec(),
        learner.update().active.clone(),
    );
    assert_diverged_to_infinity(learner.learn(&t), Quantity::ActorTrace, Some(1));
    assert_eq!(learner.actor_traces(), traces.as_slice());
    assert_eq!(learner.critic_traces(), &[0.0, 1.0, 0.0]);
    assert_eq!(learner.actor(), &[0.0; 3]);
    assert_eq!(learner.critic(), &[0.0; 3]);
    assert_eq!(learner.update().active, active);
}

#[test]
fn an_overflowing_consequent_restores_consequents_traces_and_active_set() {
    let params = FaclLambdaParams::default()
        .with_facl(
            FaclParams::default()
                .with_critic_rate(0.5)
                .with_actor_rate(0.5),
        )
        .with_lambda(0.9)
        .check()
        .unwrap();
    let mut learner =
        Facl::with_consequents(grid1(), params, &[0.0, 0.0, 1.7e308], &[0.0; 3]).unwrap();
    // Build history on rules 1 and 2, then one on rule 0 only.
    learner
        .learn(&Transition::new(&[0.5], explore(1.0), 0.0, &[-1.0], false))
        .unwrap();
    learner
        .learn(&Transition::new(&[-1.0], explore(0.0), 0.0, &[-1.0], false))
        .unwrap();
    let before = (
        learner.actor().to_vec(),
        learner.critic().to_vec(),
        learner.actor_traces().to_vec(),
        learner.critic_traces().to_vec(),
    );
    let mut active_before = learner.update().active.clone();
    active_before.sort_unstable();
    assert_eq!(active_before, vec![0, 1, 2]);
    // A huge delta on rule 0's state: rule 2's history (actor trace > 0) pushes
    // w_2 = 1.7e308 past f64::MAX, while rule 0 (eps = 0) and rule 1 stay finite.
    let err = learner
        .learn(&Transition::new(
            &[-1.0],
            explore(0.0),
            1e308,
            &[-1.0],
            true,
        ))
        .unwrap_err();
    match err {
        Error::Diverged {
            quantity: Quantity::ActorConsequent,
            index: Some(2),
            value,
        } => assert_eq!(value, f64::INFINITY),
        other => panic!("{other:?}"),
    }
    let after = (
        learner.actor().to_vec(),
        learner.critic().to_vec(),
        learner.actor_traces().to_vec(),
        learner.critic_traces().to_vec(),
    );
    assert_eq!(after, before);
    let mut active_after = learner.update().active.clone();
    active_after.sort_unstable();
    assert_eq!(active_after, active_before);
    assert!(learner.update().slots.iter().all(|s| s.live));
}

#[test]
fn the_careful_path_computes_the_same_bits_as_the_fast_one() {
    // Rule 0 never fires for states in [0, 1]; its critic consequent 1e308 keeps
    // the bound above SAFE, so `careful` takes the checked, backed-up path on
    // every step while `fast` never does.
    for trace in [TraceKind::Accumulating, TraceKind::Replacing] {
        let params = FaclLambdaParams::default()
            .with_facl(
                FaclParams::default()
                    .with_critic_rate(0.3)
                    .with_actor_rate(0.2)
                    .with_gamma(0.9),
            )
            .with_lambda(0.8)
            .with_trace(trace)
            .check()
            .unwrap();
        let learner = |theta0: f64| {
            Facl::with_consequents(grid1(), params, &[0.0, 0.1, -0.1], &[theta0, 0.5, -0.5])
                .unwrap()
        };
        let (mut careful, mut fast) = (learner(1e308), learner(0.0));
        let mut rng = ChaCha8Rng::seed_from_u64(17);
        let mut s = 0.3f64;
        for i in 0..400 {
            let next = (s + rng.random_range(-0.2..0.2)).clamp(0.0, 1.0);
            let action = explore(rng.random_range(-0.3..0.3));
            let r = rng.random_range(-1.0..1.0);
            let (state, next_state) = ([s], [next]);
            let t = Transition::new(&state, action, r, &next_state, i % 100 == 99);
            let (a, b) = (careful.learn(&t).unwrap(), fast.learn(&t).unwrap());
            assert_eq!(a.to_bits(), b.to_bits(), "step {i}");
            s = next;
        }
        let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(&careful.actor()[1..]), bits(&fast.actor()[1..]));
        assert_eq!(bits(&careful.critic()[1..]), bits(&fast.critic()[1..]));
        assert_eq!(bits(&careful.actor_traces()), bits(&fast.actor_traces()));
        assert_eq!(careful.critic()[0], 1e308);
        assert!(careful.core().bounds().1 >= 1e308);
        assert!(fast.core().bounds().1 < 1e3);
        // Every careful step copied the traces; no fast one did.
        assert!(careful.update().backup.slots.capacity() > 0);
        assert_eq!(fast.update().backup.slots.capacity(), 0);
    }
}

#[test]
fn buffers_are_not_reallocated_by_steps() {
    let params = FaclLambdaParams::default()
        .with_lambda(0.99)
        .with_facl(FaclParams::default().with_gamma(0.99))
        .check()
        .unwrap();
    for trace in [TraceKind::Accumulating, TraceKind::Replacing] {
        let mut learner = Facl::new(
            RuleGrid::uniform(&[(-1.0, 1.0); 3], 7).unwrap(),
            params.params().with_trace(trace).check().unwrap(),
        );
        let mut rng = ChaCha8Rng::seed_from_u64(5);
        let pointers = |l: &Facl| {
            let t = l.update();
            [
                t.stored_actor.as_ptr() as usize,
                t.stored_critic.as_ptr() as usize,
                t.slots.as_ptr() as usize,
                t.active.as_ptr() as usize,
                t.fired.as_ptr() as usize,
            ]
        };
        // The first traced step sizes the buffers.
        let s = [0.1, 0.2, 0.3];
        let a = learner.act(&s, &mut rng).unwrap();
        learner
            .learn(&Transition::new(&s, a, 0.0, &s, false))
            .unwrap();
        let before = pointers(&learner);
        // Jumping states: most of the 343 rules get a live trace.
        for i in 0..2000 {
            let x = i as f64 * 0.7;
            let s = [x.sin(), (1.3 * x).cos(), (0.7 * x).sin()];
            let next = [
                (x + 0.7).sin(),
                (1.3 * x + 0.91).cos(),
                (0.7 * x + 0.49).sin(),
            ];
            let a = learner.act(&s, &mut rng).unwrap();
            learner
                .learn(&Transition::new(&s, a, -s[0].abs(), &next, i % 500 == 100))
                .unwrap();
        }
        assert!(learner.update().live() > 100, "{}", learner.update().live());
        assert_eq!(pointers(&learner), before);
    }
}

#[test]
fn lambda_zero_is_facl_bit_for_bit_on_the_paper_grid() {
    for trace in [TraceKind::Accumulating, TraceKind::Replacing] {
        let one_step = exploring();
        let mut facl = Facl::new(Facl::paper_grid(), one_step);
        let zero_lambda = one_step.params().with_lambda(0.0).with_trace(trace);
        let mut lambda = Facl::new(Facl::paper_grid(), zero_lambda.check().unwrap());
        let (mut rng_a, mut rng_b) = (ChaCha8Rng::seed_from_u64(3), ChaCha8Rng::seed_from_u64(3));
        let mut s: [f64; 3] = [4.0, 0.3, -0.2];
        for step in 0..500 {
            let next = [s[0] - 0.05, (s[1] * 1.7).sin(), s[1] - s[2]];
            let a = facl.act(&s, &mut rng_a).unwrap();
            let b = lambda.act(&s, &mut rng_b).unwrap();
            assert_eq!(a, b);
            let r = -(a.explored - 0.1 * s[1]).powi(2);
            let terminal = step % 50 == 49;
            let da = facl
                .learn(&Transition::new(&s, a, r, &next, terminal))
                .unwrap();
            let db = lambda
                .learn(&Transition::new(&s, b, r, &next, terminal))
                .unwrap();
            assert_eq!(da.to_bits(), db.to_bits());
            s = if terminal { [4.0, 0.3, -0.2] } else { next };
        }
        let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(facl.actor()), bits(lambda.actor()), "{trace:?}");
        assert_eq!(bits(facl.critic()), bits(lambda.critic()), "{trace:?}");
    }
}
