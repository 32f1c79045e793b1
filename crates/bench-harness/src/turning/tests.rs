use super::comparison::KINDS;
use super::diagnose::{decompose, observations};
use super::search::{objective_variants, search_candidates};
use super::*;
use super::{TEST_SEED, behaviour_kind, kc_agent};
use sk_facl::{LearningConfig, Mode, evaluate_with_trajectory, zero_effort_miss};
use skfacl_pursuit_game::PursuitGame;

#[test]
fn the_decomposition_adds_up_to_the_zem_return() {
    let mut game = PursuitGame::new(two_turns()).unwrap();
    let mut kc = kc_agent(2, "test").unwrap();
    let (m, t) = evaluate_with_trajectory(&mut kc, &mut game, 0, Mode::Greedy).unwrap();
    for i in 0..2 {
        let d = decompose("two turns", "kc", &t, 1.0, i);
        assert_eq!(d.turns.turn_times, vec![35.0, 60.0]);
        assert!((d.miss - m.pursuers[i].min_distance).abs() < 1e-9);
        let s = d.split;
        let parts = s.reward_at_turns + s.reward_before_pass + s.reward_after_pass;
        assert!((parts - s.zem_return).abs() < 1e-9, "{d:?}");
        // Receding at the horizon: ZEM_T is the distance there.
        let obs = observations(&t, 1.0);
        let (a, b) = (&obs[1], &obs[0]);
        let v = (a.pursuers[i].position - b.pursuers[i].position)
            - (a.evader.position - b.evader.position);
        let zem_1 = zero_effort_miss(a.pursuers[i].position - a.evader.position, v);
        assert!(
            (d.split.zem_return - 0.05 * (zem_1 - d.final_distance)).abs() < 1e-6,
            "{d:?}"
        );
    }
}

#[test]
fn held_out_kinds_are_the_draws() {
    let kinds: Vec<&str> = (0..60).map(|k| behaviour_kind(TEST_SEED + k)).collect();
    for kind in KINDS {
        assert!(kinds.contains(&kind), "{kind} missing in {kinds:?}");
    }
    // The same seed, the same kind.
    assert_eq!(behaviour_kind(TEST_SEED + 3), kinds[3]);
}

#[test]
fn candidates_start_with_the_fixed_ones_and_are_reproducible() {
    let a = search_candidates(5, 9);
    assert_eq!(a, search_candidates(5, 9));
    assert_eq!(a[0], LearningConfig::paper());
    assert_eq!(a[1], LearningConfig::project_default());
    assert_eq!(a.len(), 2 + 1 + 5);
    for variant in objective_variants() {
        assert!(a[..3].contains(&variant));
    }
}
