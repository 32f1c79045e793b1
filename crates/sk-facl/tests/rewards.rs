//! Rewards and features against hand-computed values.

use approx::assert_relative_eq;
use sk_facl::{
    AngleFeature, BonusTerm, FeatureMap, FeatureParams, GlobalTiming, LocalTerm, MissMeasure,
    MissPotential, PaperReward, PaperRewardParams, Reward, RewardParams, TerminalMiss, ZemShaping,
    zero_effort_miss,
};
use skfacl_pursuit_game::{Observation, Vector2};

/// An observation with one pursuer at `p` (heading `hp`) and the evader at `e`
/// (heading `he`).
fn obs(p: (f64, f64), hp: f64, e: (f64, f64), he: f64) -> Observation {
    crate::support::observation::one_pursuer(p, hp, e, he, 1.0)
}

/// Observations at the given distances along the x axis (evader at the origin).
fn at_distances(ds: &[f64]) -> Vec<Observation> {
    ds.iter()
        .map(|&d| obs((d, 0.0), 0.0, (0.0, 0.0), 0.0))
        .collect()
}

/// Runs one episode of `reward` along `path` (started at its first observation,
/// done at its last); returns the rewards of the steps.
fn rewards_along(
    reward: &mut (impl Reward<Observation> + ?Sized),
    path: &[Observation],
) -> Vec<f64> {
    reward.start_episode(&path[0], 0);
    (1..path.len())
        .map(|t| reward.reward(&path[t], 0, t + 1 == path.len()))
        .collect()
}

/// Runs one episode of `reward` over the distances; returns the rewards.
fn episode(reward: &mut impl Reward<Observation>, ds: &[f64]) -> Vec<f64> {
    rewards_along(reward, &at_distances(ds))
}

/// A pursuer on `steps` points of an ellipse around the evader fixed at `(5, -3)`:
/// point `k` at angle `turn * k`, semi-axes `radii`, centred at `(centre_x, 0)`.
fn orbit(steps: i32, turn: f64, centre_x: f64, (rx, ry): (f64, f64)) -> Vec<Observation> {
    (0..steps)
        .map(|k| {
            let a = turn * f64::from(k);
            obs(
                (rx * a.cos() + centre_x, ry * a.sin()),
                0.0,
                (5.0, -3.0),
                0.0,
            )
        })
        .collect()
}

#[test]
fn eq25_first_episode_pays_only_the_bonus() {
    let mut r = PaperReward::new(PaperRewardParams::default());
    let got = episode(&mut r, &[100.0, 90.0, 70.0]);
    // No predecessor: local and v2 terms are 0. Running minima 90 (>= v4: no bonus)
    // and 70 (bonus 1.05^(80 - 70)).
    assert_relative_eq!(got[0], 0.0);
    assert_relative_eq!(got[1], 1.05f64.powf(10.0), max_relative = 1e-12);
}

#[test]
fn eq25_second_episode_by_hand_for_each_reading() {
    let first = [100.0, 90.0, 70.0];
    let second = [100.0, 80.0, 75.0];
    let cases = [
        (
            LocalTerm::Corrected,
            BonusTerm::Exponential,
            GlobalTiming::EveryStep,
        ),
        (
            LocalTerm::Printed,
            BonusTerm::Exponential,
            GlobalTiming::EveryStep,
        ),
        (
            LocalTerm::Corrected,
            BonusTerm::Printed,
            GlobalTiming::EveryStep,
        ),
        (
            LocalTerm::Corrected,
            BonusTerm::Exponential,
            GlobalTiming::EpisodeEnd,
        ),
    ];
    for (local, bonus, global) in cases {
        let params = PaperRewardParams {
            local,
            bonus,
            global,
            ..PaperRewardParams::default()
        };
        let mut r = PaperReward::new(params);
        episode(&mut r, &first);
        let got = episode(&mut r, &second);
        let sign = if local == LocalTerm::Corrected {
            1.0
        } else {
            -1.0
        };
        // Step 1: closed 20 now vs 10 then; step 2: 5 now vs 20 then.
        let local1 = sign * 10.0 * (20.0 - 10.0);
        let local2 = sign * 10.0 * (5.0 - 20.0);
        let b = |m: f64| match bonus {
            BonusTerm::Exponential if m < 80.0 => 1.05f64.powf(80.0 - m),
            BonusTerm::Exponential => 0.0,
            BonusTerm::Printed => 1.05 * (80.0 - m),
        };
        // Previous minimum 70; running minima 80 then 75.
        let (g1, g2) = (1.0 * (70.0 - 80.0) + b(80.0), 1.0 * (70.0 - 75.0) + b(75.0));
        let (e1, e2) = match global {
            GlobalTiming::EveryStep => (local1 + g1, local2 + g2),
            GlobalTiming::EpisodeEnd => (local1, local2 + g2),
        };
        assert_relative_eq!(got[0], e1, max_relative = 1e-12);
        assert_relative_eq!(got[1], e2, max_relative = 1e-12);
    }
}

#[test]
fn eq25_local_term_stops_where_the_previous_episode_ended() {
    let mut r = PaperReward::new(PaperRewardParams {
        v2: 0.0,
        v3: 1.0,
        v4: 0.0,
        ..PaperRewardParams::default()
    });
    episode(&mut r, &[100.0, 90.0]);
    let got = episode(&mut r, &[100.0, 95.0, 60.0]);
    assert_relative_eq!(got[0], 10.0 * (5.0 - 10.0));
    assert_relative_eq!(got[1], 0.0);
}

#[test]
fn terminal_miss_pays_minus_the_miss_at_the_end_only() {
    let mut r = TerminalMiss::new(0.5, MissMeasure::Sampled);
    let got = episode(&mut r, &[100.0, 40.0, 60.0]);
    assert_relative_eq!(got[0], 0.0);
    assert_relative_eq!(got[1], -0.5 * 40.0);
}

#[test]
fn exact_terminal_miss_sees_a_pass_between_samples() {
    // The pursuer passes through the evader between two samples: sampled miss 10,
    // exact miss 0.
    let o = [
        obs((10.0, 0.0), 0.0, (0.0, 0.0), 0.0),
        obs((-10.0, 0.0), 0.0, (0.0, 0.0), 0.0),
    ];
    for (measure, expected) in [(MissMeasure::Sampled, -10.0), (MissMeasure::Exact, 0.0)] {
        let mut r = TerminalMiss::new(1.0, measure);
        r.start_episode(&o[0], 0);
        assert_relative_eq!(r.reward(&o[1], 0, true), expected, epsilon = 1e-12);
    }
}

#[test]
fn zem_shaping_telescopes() {
    // Pursuer on a curved path around a fixed evader.
    let path = orbit(8, 0.3, 20.0, (100.0, 60.0));
    let total: f64 = rewards_along(&mut ZemShaping::new(2.0), &path).iter().sum();
    let zem = |t: usize| {
        let o = &path[t];
        let vp = o.pursuers[0].position - path[t - 1].pursuers[0].position;
        zero_effort_miss(o.pursuers[0].position - o.evader.position, vp)
    };
    assert_relative_eq!(
        total,
        2.0 * (zem(1) - zem(path.len() - 1)),
        max_relative = 1e-9
    );
}

#[test]
fn miss_potential_ends_at_the_miss_where_zem_shaping_ends_at_the_horizon() {
    // A straight pass 30 to the side of a fixed evader, then receding.
    let path: Vec<Observation> = [400.0, 250.0, 100.0, -50.0, -200.0, -350.0]
        .iter()
        .map(|&x| obs((x, 30.0), 0.0, (0.0, 0.0), 0.0))
        .collect();
    let run = |reward: &mut dyn Reward<Observation>| rewards_along(reward, &path);
    let d = |x: f64| (x * x + 900.0f64).sqrt();
    // Approaching, ZEM = 30 (the pass ahead); at x = -50 it is receding and ZEM = d.
    // Sampled: the potential becomes the sampled miss d(-50) there and stays.
    let sampled = run(&mut MissPotential::new(1.0, MissMeasure::Sampled));
    let expected = [0.0, 0.0, 30.0 - d(-50.0), 0.0, 0.0];
    for (got, want) in sampled.iter().zip(expected) {
        assert_relative_eq!(*got, want, epsilon = 1e-9);
    }
    // Exact: the segment from 100 to -50 passes at 30, so the potential never moves.
    let exact = run(&mut MissPotential::new(1.0, MissMeasure::Exact));
    assert!(exact.iter().all(|r| r.abs() < 1e-9), "{exact:?}");
    // ZEM shaping keeps paying for the growing distance after the pass: its return
    // is 30 - d(-350), the distance at the horizon, not the miss.
    let zem: f64 = run(&mut ZemShaping::new(1.0)).iter().sum();
    assert_relative_eq!(zem, 30.0 - d(-350.0), epsilon = 1e-9);
}

#[test]
fn miss_potential_telescopes_to_the_miss() {
    // A curved path around a fixed evader that comes close, leaves and comes back.
    let path = orbit(12, 0.6, 40.0, (100.0, 70.0));
    let mut r = MissPotential::new(0.5, MissMeasure::Sampled);
    let total: f64 = rewards_along(&mut r, &path).iter().sum();
    let distance = |o: &Observation| o.pursuers[0].distance;
    let miss = path.iter().map(distance).fold(f64::INFINITY, f64::min);
    let first = {
        let v = path[1].pursuers[0].position - path[0].pursuers[0].position;
        let zem = zero_effort_miss(path[1].pursuers[0].position - path[1].evader.position, v);
        distance(&path[0]).min(distance(&path[1])).min(zem)
    };
    assert_relative_eq!(total, 0.5 * (first - miss), max_relative = 1e-9);
}

#[test]
fn zero_effort_miss_by_hand() {
    // Passing 3 to the side at constant velocity.
    let zem = zero_effort_miss(Vector2::new(-10.0, 3.0), Vector2::new(1.0, 0.0));
    assert_relative_eq!(zem, 3.0);
    // Moving away: the miss is the current distance.
    let away = zero_effort_miss(Vector2::new(3.0, 4.0), Vector2::new(1.0, 0.0));
    assert_relative_eq!(away, 5.0);
}

#[test]
fn invalid_rewards_are_typed_errors() {
    let bad = RewardParams::Paper(PaperRewardParams {
        v3: -1.0,
        ..PaperRewardParams::default()
    });
    let err = bad.check().expect_err("v3 < 0");
    assert!(err.to_string().contains("reward.v3"), "{err}");
    let nan = RewardParams::TerminalMiss {
        scale: f64::NAN,
        miss: MissMeasure::Exact,
    };
    assert!(nan.check().is_err());
    let infinite = RewardParams::MissPotential {
        scale: f64::INFINITY,
        miss: MissMeasure::Exact,
    };
    assert!(
        infinite
            .check()
            .unwrap_err()
            .to_string()
            .contains("reward.scale")
    );
}

#[test]
fn paper_features_by_hand() {
    let mut f = FeatureParams::default()
        .check()
        .expect("defaults are valid");
    // Distance 1250 -> s1 = (1250 - 1000) / 100 = 2.5; heading difference 0.5 rad.
    let o0 = obs((1250.0, 0.0), 0.75, (0.0, 0.0), 0.25);
    let mut s = [0.0; 3];
    f.reset(&o0, 0);
    f.features(&o0, 0, &mut s);
    assert_relative_eq!(s[0], 2.5);
    assert_relative_eq!(s[1], 0.5 / std::f64::consts::PI);
    assert_relative_eq!(s[2], 0.0);
    // Next step: difference 0.6 rad -> rate 0.1 / 0.2 = 0.5; far away saturates.
    let o1 = obs((9000.0, 0.0), 0.85, (0.0, 0.0), 0.25);
    f.features(&o1, 0, &mut s);
    assert_relative_eq!(s[0], 10.0);
    assert_relative_eq!(s[2], 0.5, max_relative = 1e-12);
}

#[test]
fn line_of_sight_features_ignore_the_pursuers_heading() {
    let params = FeatureParams {
        angle: AngleFeature::LineOfSight,
        ..FeatureParams::default()
    };
    let mut f = params.check().expect("valid");
    let mut a = [0.0; 3];
    let mut b = [0.0; 3];
    let o = obs((0.0, 0.0), 0.1, (100.0, 100.0), 0.25);
    f.reset(&o, 0);
    f.features(&o, 0, &mut a);
    let turned = obs((0.0, 0.0), 2.0, (100.0, 100.0), 0.25);
    f.reset(&turned, 0);
    f.features(&turned, 0, &mut b);
    assert_eq!(a, b);
    assert_relative_eq!(
        a[1],
        (std::f64::consts::FRAC_PI_4 - 0.25) / std::f64::consts::PI
    );
}

#[test]
fn invalid_features_are_typed_errors() {
    let bad = FeatureParams {
        rate_scale: 0.0,
        ..FeatureParams::default()
    };
    let err = bad.check().expect_err("zero scale");
    assert!(err.to_string().contains("features.rate_scale"), "{err}");
}

#[test]
fn zem_shaping_can_stop_learning_at_the_pass() {
    // Approach from 1000 to 100, then recede: the pass is the first step that recedes.
    let ds = [1000.0, 600.0, 300.0, 100.0, 150.0, 400.0];
    for stop in [false, true] {
        let mut r = ZemShaping::new(1.0).with_stop_at_pass(stop);
        let o = at_distances(&ds);
        r.start_episode(&o[0], 0);
        let over: Vec<bool> = (1..o.len())
            .map(|t| {
                r.reward(&o[t], 0, t + 1 == o.len());
                r.learning_over()
            })
            .collect();
        let expected = if stop {
            vec![false, false, false, true, true]
        } else {
            vec![false; 5]
        };
        assert_eq!(over, expected, "stop_at_pass = {stop}");
    }
}

proptest::proptest! {
    /// The guide's line of sight gives the features computed without it, bit for bit,
    /// for both readings of s2 and over consecutive steps (the rate uses the previous
    /// angle).
    #[test]
    fn the_guides_line_of_sight_gives_the_same_features(
        steps in proptest::collection::vec(
            ((-3e3..3e3f64, -3e3..3e3f64), -4.0..4.0f64, (-3e3..3e3f64, -3e3..3e3f64), -4.0..4.0f64),
            1..6,
        ),
        line_of_sight in proptest::bool::ANY,
    ) {
        use skfacl_apollonius::GuideLaw;
        let angle = if line_of_sight { AngleFeature::LineOfSight } else { AngleFeature::Heading };
        let params = FeatureParams { angle, ..FeatureParams::default() };
        let (mut plain, mut hinted) = (params.check().expect("valid"), params.check().expect("valid"));
        let first = obs(steps[0].0, steps[0].1, steps[0].2, steps[0].3);
        plain.reset(&first, 0);
        hinted.reset(&first, 0);
        for &(p, hp, e, he) in &steps {
            let o = obs(p, hp, e, he);
            let (_, sight) = sk_facl::apollonius()
                .heading_and_line_of_sight(&sk_facl::engagement(&o, 0))
                .expect("finite engagement");
            let (mut a, mut b) = ([0.0; 3], [0.0; 3]);
            plain.features(&o, 0, &mut a);
            hinted.features_with_line_of_sight(&o, 0, sight, &mut b);
            proptest::prop_assert_eq!(a.map(f64::to_bits), b.map(f64::to_bits));
        }
    }
}
