//! Invariants of the game, by proptest.

use proptest::prelude::*;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use skfacl_pursuit_game::{Environment, Point2, PursuitGame, Scenario, Trajectory, Vector2};

use crate::strategies::{pure_pursuit, run, scenario};

fn angle_diff(a: f64, b: f64) -> f64 {
    let d = (a - b).rem_euclid(std::f64::consts::TAU);
    d.min(std::f64::consts::TAU - d)
}

proptest! {
    /// Eq. (1): every agent moves exactly v dt per step (v its *true* speed), along
    /// the heading it flew; pursuers along their commanded heading.
    #[test]
    fn each_step_moves_every_agent_v_dt(s in scenario(), seed in any::<u64>()) {
        let speeds = s.pursuer_speeds().unwrap();
        let ve = s.evader.speed;
        let dt = s.dt;
        let mut game = PursuitGame::new(s).unwrap();
        game.reset(seed).unwrap();
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let n = game.num_actions();
        loop {
            let before = game.observation().clone();
            let actions: Vec<f64> = (0..n).map(|_| rng.random_range(-20.0..20.0)).collect();
            let step = game.step(&actions).unwrap();
            let after = step.observation;
            let tol = |x: Point2<f64>| 1e-9 * (1.0 + x.coords.norm());
            for i in 0..n {
                let d = after.pursuers[i].position - before.pursuers[i].position;
                let expected = Vector2::new(actions[i].cos(), actions[i].sin()) * speeds[i].true_speed * dt;
                prop_assert!((d - expected).norm() <= tol(after.pursuers[i].position),
                    "pursuer {i}: moved {d:?}, expected {expected:?}");
                prop_assert!(angle_diff(after.pursuers[i].heading, actions[i]) < 1e-12);
                prop_assert!((after.pursuers[i].distance - (after.pursuers[i].position - after.evader.position).norm()).abs() < 1e-9);
            }
            let d = after.evader.position - before.evader.position;
            prop_assert!((d.norm() - ve * dt).abs() <= tol(after.evader.position));
            let h = after.evader.heading;
            prop_assert!((d - Vector2::new(h.cos(), h.sin()) * ve * dt).norm() <= tol(after.evader.position));
            prop_assert_eq!(after.step, before.step + 1);
            prop_assert_eq!(after.time, after.step as f64 * dt);
            if step.done() {
                break;
            }
        }
    }

    /// The same seed gives the same trajectory, from a fresh game or a reused one;
    /// with start noise the start lies within the noise box.
    #[test]
    fn same_seed_same_trajectory(s in scenario(), seed in any::<u64>()) {
        let mut a = PursuitGame::new(s.clone()).unwrap();
        let mut b = PursuitGame::new(s.clone()).unwrap();
        run(&mut a, seed, pure_pursuit);
        run(&mut b, seed.wrapping_add(1), pure_pursuit); // another episode first
        run(&mut b, seed, pure_pursuit);
        let (ta, tb) = (a.trajectory().unwrap(), b.trajectory().unwrap());
        prop_assert_eq!(ta, tb);
        prop_assert_eq!(a.metrics(), b.metrics());
        let (p, h) = s.start_noise.map_or((0.0, 0.0), |n| (n.position, n.heading));
        let e0 = ta.evader[0];
        prop_assert!((e0.position - s.evader.position).abs().max() <= p);
        prop_assert!(angle_diff(e0.heading, s.evader.heading) <= h + 1e-12);
        for (track, spec) in ta.pursuers.iter().zip(&s.pursuers) {
            prop_assert!((track[0].position - spec.position).abs().max() <= p);
            prop_assert!(angle_diff(track[0].heading, spec.heading) <= h + 1e-12);
        }
        if s.start_noise.is_none() {
            // Without noise, reset does not depend on the seed.
            let mut c = PursuitGame::new(s).unwrap();
            run(&mut c, seed ^ 0xdead_beef, pure_pursuit);
            prop_assert_eq!(ta, c.trajectory().unwrap());
        }
    }

    /// Rotating and translating the scenario rotates and translates the chase
    /// (straight and smart evaders are rotation-invariant; pure pursuit is
    /// rotation-covariant).
    #[test]
    fn rigid_motion_moves_the_trajectory(
        mut s in scenario(),
        theta in -std::f64::consts::PI..std::f64::consts::PI,
        shift in (-1e4..1e4f64, -1e4..1e4f64),
    ) {
        s.start_noise = None;
        let (sin, cos) = theta.sin_cos();
        let rotate = |p: Point2<f64>| Point2::new(cos * p.x - sin * p.y + shift.0, sin * p.x + cos * p.y + shift.1);
        let mut moved = s.clone();
        moved.evader.position = rotate(s.evader.position);
        moved.evader.heading += theta;
        for p in &mut moved.pursuers {
            p.position = rotate(p.position);
            p.heading += theta;
        }
        let mut a = PursuitGame::new(s.clone()).unwrap();
        let mut b = PursuitGame::new(moved).unwrap();
        run(&mut a, 0, pure_pursuit);
        run(&mut b, 0, pure_pursuit);
        let (ta, tb) = (a.trajectory().unwrap(), b.trajectory().unwrap());
        prop_assert_eq!(ta.len(), tb.len());
        // Upper bound on one step's relative motion (true speeds are <= v_p here).
        let max_step = s.pursuers.iter().map(|p| p.speed).fold(s.evader.speed, f64::max) * 2.0 * s.dt;
        for k in 0..ta.len() {
            let tol = 1e-6 * (1.0 + 2e4);
            prop_assert!((rotate(ta.evader[k].position) - tb.evader[k].position).norm() < tol, "step {k}");
            prop_assert!(angle_diff(ta.evader[k].heading + theta, tb.evader[k].heading) < 1e-6);
            let mut near = false;
            for (pa, pb) in ta.pursuers.iter().zip(&tb.pursuers) {
                prop_assert!((rotate(pa[k].position) - pb[k].position).norm() < tol, "step {k}");
                prop_assert!(angle_diff(pa[k].heading + theta, pb[k].heading) < 1e-6);
                // Near the evader, pure pursuit amplifies rounding: stop comparing there
                // (about a quarter of the cases stop early, after 18 of 24 instants on average).
                near |= (pa[k].position - ta.evader[k].position).norm() < 2.0 * max_step;
            }
            if near {
                break;
            }
        }
    }

    /// The exact closest approach is never above the sampled minimum, and agrees
    /// with a brute-force search along the recorded straight segments; the sampled
    /// minimum is the minimum over the recorded instants.
    #[test]
    fn exact_closest_approach_bounds(s in scenario(), seed in any::<u64>()) {
        let mut game = PursuitGame::new(s).unwrap();
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        game.set_recording(true);
        game.reset(seed).unwrap();
        // Random headings, so segments pass the evader at every angle.
        let n = game.num_actions();
        loop {
            let actions: Vec<f64> = (0..n).map(|_| rng.random_range(-4.0..4.0)).collect();
            if game.step(&actions).unwrap().done() {
                break;
            }
        }
        let t: &Trajectory = game.trajectory().unwrap();
        const SUB: usize = 64;
        for (i, m) in game.metrics().pursuers.iter().enumerate() {
            prop_assert!(m.min_distance_exact <= m.min_distance);
            let track = &t.pursuers[i];
            let (mut sampled, mut sampled_t) = (f64::INFINITY, 0.0);
            let (mut brute, mut bound) = (f64::INFINITY, 0.0f64);
            for k in 0..t.len() {
                let d = (track[k].position - t.evader[k].position).norm();
                if d < sampled {
                    sampled = d;
                    sampled_t = t.times[k];
                }
                if k + 1 < t.len() {
                    let (d0, d1) = (track[k].position - t.evader[k].position, track[k + 1].position - t.evader[k + 1].position);
                    bound = bound.max((d1 - d0).norm() / (2.0 * SUB as f64));
                    for j in 0..=SUB {
                        let u = j as f64 / SUB as f64;
                        brute = brute.min((d0 + (d1 - d0) * u).norm());
                    }
                }
            }
            prop_assert!((m.min_distance - sampled).abs() <= 1e-9 * (1.0 + sampled));
            prop_assert_eq!(m.time_of_min, sampled_t);
            let eps = 1e-7 * (1.0 + sampled);
            prop_assert!(m.min_distance_exact <= brute + eps, "exact {} brute {}", m.min_distance_exact, brute);
            prop_assert!(brute - m.min_distance_exact <= bound + eps, "exact {} brute {} bound {}", m.min_distance_exact, brute, bound);
            prop_assert!(m.time_of_min_exact >= 0.0 && m.time_of_min_exact <= *t.times.last().unwrap());
        }
    }
}

/// A proptest-free sanity check that the scenario strategy is not degenerate.
#[test]
fn case_presets_step_to_the_horizon() {
    // The paper's cases (the duel ends when the evader reaches its goal).
    for name in skfacl_pursuit_game::PRESETS
        .iter()
        .filter(|n| n.starts_with("case"))
    {
        let mut g = PursuitGame::new(Scenario::preset(name).unwrap()).unwrap();
        run(&mut g, 0, pure_pursuit);
        assert_eq!(g.trajectory().unwrap().len(), 201, "{name}");
        assert_eq!(g.observation().time, 200.0);
    }
}
