//! Invariants of the learner, checked against a dense second derivation of eqs. (4),
//! (5), (10) and (12) built on `RuleGrid::fire_dense`.

use approx::assert_relative_eq;
use proptest::prelude::*;
use rand::SeedableRng;
use rand::distr::Distribution;
use rand_chacha::ChaCha8Rng;
use skfacl_facl::{Action, Error, Facl, Learner, StandardNormal, Transition};

use crate::strategies::{Setup, bits, consequent_bits, params, setup};

fn dot(phi: &[f64], w: &[f64]) -> f64 {
    phi.iter().zip(w).map(|(p, w)| p * w).sum()
}

proptest! {
    #[test]
    fn one_step_matches_the_dense_equations(
        setup in setup(),
        params in params(),
        reward in -10.0..10.0f64,
        greedy in -1.0..1.0f64,
        eps in -0.5..0.5f64,
        terminal in any::<bool>(),
    ) {
        let mut facl = setup.learner(params);
        let Setup { grid, actor, critic, s, s_next } = setup;
        let phi = grid.fire_dense(&s).unwrap();
        let phi_next = grid.fire_dense(&s_next).unwrap();
        let v_next = if terminal { 0.0 } else { dot(&phi_next, &critic) };
        let delta = reward + params.gamma() * v_next - dot(&phi, &critic);
        let action = Action { greedy, explored: greedy + eps };
        let eps = action.exploration();

        prop_assert!((facl.greedy(&s).unwrap() - dot(&phi, &actor)).abs() < 1e-12);
        let got = facl.learn(&Transition::new(&s, action, reward, &s_next, terminal)).unwrap();
        assert_relative_eq!(got, delta, epsilon = 1e-10, max_relative = 1e-10);
        for l in 0..actor.len() {
            let w = actor[l] + params.actor_rate() * delta * eps * phi[l];
            let theta = critic[l] + params.critic_rate() * delta * phi[l];
            assert_relative_eq!(facl.actor()[l], w, epsilon = 1e-10, max_relative = 1e-10);
            assert_relative_eq!(facl.critic()[l], theta, epsilon = 1e-10, max_relative = 1e-10);
            // Rules that do not fire are untouched, bit for bit.
            if phi[l] == 0.0 {
                prop_assert_eq!(facl.actor()[l].to_bits(), actor[l].to_bits());
                prop_assert_eq!(facl.critic()[l].to_bits(), critic[l].to_bits());
            }
        }
    }

    #[test]
    fn the_cache_never_changes_a_result(
        setup in setup(),
        params in params(),
        seed in any::<u64>(),
        reward in -10.0..10.0f64,
    ) {
        let (mut a, mut b) = (setup.learner(params), setup.learner(params));
        let Setup { s, s_next, .. } = setup;
        // A: the usual loop (s cached by act, s_next cached by learn).
        let mut rng_a = ChaCha8Rng::seed_from_u64(seed);
        let act_a = a.act(&s, &mut rng_a).unwrap();
        let delta_a = a.learn(&Transition::new(&s, act_a, reward, &s_next, false)).unwrap();
        let next_a = a.act(&s_next, &mut rng_a).unwrap();

        // B: act on an unrelated state first, so every state of learn is a cache miss.
        let mut rng_b = ChaCha8Rng::seed_from_u64(seed);
        let other: Vec<f64> = s.iter().map(|x| -x + 0.123).collect();
        let _ = b.greedy(&other).unwrap();
        let act_b = b.act(&s, &mut rng_b).unwrap();
        let _ = b.greedy(&other).unwrap();
        let delta_b = b.learn(&Transition::new(&s, act_b, reward, &s_next, false)).unwrap();
        let _ = b.greedy(&other).unwrap();
        let next_b = b.act(&s_next, &mut rng_b).unwrap();

        prop_assert_eq!(act_a, act_b);
        prop_assert_eq!(delta_a.to_bits(), delta_b.to_bits());
        prop_assert_eq!(next_a, next_b);
        prop_assert_eq!(consequent_bits(&a), consequent_bits(&b));
    }

    #[test]
    fn act_adds_sigma_times_one_standard_normal_draw(
        setup in setup(),
        params in params(),
        seed in any::<u64>(),
    ) {
        let mut facl = setup.learner(params);
        let s = setup.s;
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let mut reference = rng.clone();
        for _ in 0..3 {
            let action = facl.act(&s, &mut rng).unwrap();
            let z: f64 = StandardNormal.sample(&mut reference);
            prop_assert_eq!(action.greedy.to_bits(), facl.greedy(&s).unwrap().to_bits());
            prop_assert_eq!(action.explored.to_bits(), (action.greedy + params.sigma() * z).to_bits());
        }
    }

    #[test]
    fn a_terminal_transition_never_reads_the_next_state(
        setup in setup(),
        params in params(),
        reward in -10.0..10.0f64,
        eps in -0.5..0.5f64,
    ) {
        let action = Action { greedy: 0.1, explored: 0.1 + eps };
        let (mut a, mut b) = (setup.learner(params), setup.learner(params));
        let Setup { s, s_next, .. } = setup;
        let garbage = vec![f64::NAN; s_next.len() + 1];
        let da = a.learn(&Transition::new(&s, action, reward, &s_next, true)).unwrap();
        let db = b.learn(&Transition::new(&s, action, reward, &garbage, true)).unwrap();
        prop_assert_eq!(da.to_bits(), db.to_bits());
        prop_assert_eq!(consequent_bits(&a), consequent_bits(&b));
    }

    #[test]
    fn a_nan_state_is_a_typed_error_and_changes_nothing(
        setup in setup(),
        params in params(),
        at in any::<prop::sample::Index>(),
        in_next in any::<bool>(),
    ) {
        let mut facl = setup.learner(params);
        let Setup { actor, critic, s, s_next, .. } = setup;
        let index = at.index(s.len());
        let (mut bad_s, mut bad_next) = (s.clone(), s_next.clone());
        if in_next { bad_next[index] = f64::NAN } else { bad_s[index] = f64::NAN }
        let action = Action { greedy: 0.0, explored: 0.2 };
        let err = facl.learn(&Transition::new(&bad_s, action, 1.0, &bad_next, false)).unwrap_err();
        let expected_which = if in_next { "next_state" } else { "state" };
        match err {
            Error::State { which, source: skfacl_fuzzy::Error::NanInput { index: i } } => {
                prop_assert_eq!(which, expected_which);
                prop_assert_eq!(i, index);
            }
            other => prop_assert!(false, "unexpected {:?}", other),
        }
        prop_assert_eq!(consequent_bits(&facl), (bits(&actor), bits(&critic)));
        if !in_next {
            let mut rng = ChaCha8Rng::seed_from_u64(0);
            let act_err = facl.act(&bad_s, &mut rng).unwrap_err();
            prop_assert!(
                matches!(act_err, Error::State { which: "state", .. }),
                "{:?}", act_err
            );
        }
        // The learner is still usable afterwards.
        prop_assert!(facl.learn(&Transition::new(&s, action, 1.0, &s_next, false)).is_ok());
    }
}

#[test]
fn wrong_state_length_is_a_typed_error() {
    let mut facl = Facl::paper();
    let mut rng = ChaCha8Rng::seed_from_u64(0);
    match facl.act(&[1.0, 2.0], &mut rng) {
        Err(Error::State {
            which: "state",
            source:
                skfacl_fuzzy::Error::InputCount {
                    expected: 3,
                    got: 2,
                },
        }) => {}
        other => panic!("{other:?}"),
    }
}
