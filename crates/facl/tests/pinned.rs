//! Pinned trajectories: a few thousand `act` + `learn` steps of one-step FACL and
//! FACL(lambda) (accumulating and replacing traces, several `lambda`s, two grids),
//! reduced to an FNV-1a digest of the bits of every action, every TD error and the
//! final consequents. The constants were computed by the code as it was before the
//! learners were merged into one implementation; any change to the arithmetic of
//! the update, the firing cache or the exploration noise changes them.
//!
//! The states come from a deterministic recurrence that uses only `+`, `-` and `*`
//! (no platform math), so the digests are the same wherever IEEE-754 is.

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use skfacl_facl::{Facl, FaclLambda, FaclLambdaParams, FaclParams, Learner, TraceKind, Transition};
use skfacl_fuzzy::RuleGrid;

/// FNV-1a over 64-bit words, byte by byte.
struct Fnv(u64);

impl Fnv {
    fn new() -> Self {
        Self(0xcbf2_9ce4_8422_2325)
    }

    fn word(&mut self, word: u64) {
        for byte in word.to_le_bytes() {
            self.0 ^= u64::from(byte);
            self.0 = self.0.wrapping_mul(0x0100_0000_01b3);
        }
    }

    fn values(&mut self, values: &[f64]) {
        for v in values {
            self.word(v.to_bits());
        }
    }
}

/// A uniform number in `[0, 1)` from a counter (a multiplicative hash, exact).
fn unit(k: u64) -> f64 {
    let mut x = k.wrapping_add(1).wrapping_mul(0x9e37_79b9_7f4a_7c15);
    x ^= x >> 31;
    x = x.wrapping_mul(0xbf58_476d_1ce4_e5b9);
    x ^= x >> 29;
    (x >> 11) as f64 * (1.0 / 9_007_199_254_740_992.0)
}

/// The first state of episode `episode`: distance in `[6, 12)`, angles in `[-1, 1)`.
fn start(episode: u64) -> [f64; 3] {
    [
        6.0 + 6.0 * unit(3 * episode),
        2.0 * unit(3 * episode + 1) - 1.0,
        2.0 * unit(3 * episode + 2) - 1.0,
    ]
}

/// `steps` steps of the pursuit-like loop: the distance closes, the angle follows
/// the explored action with a little noise, the third input is its change. An
/// episode ends (terminal) when the distance passes -9, and is cut off (not
/// terminal, just `start_episode`) after 150 steps. Returns the digest of every
/// action and TD error.
fn drive<L: Learner>(learner: &mut L, seed: u64, steps: u64, digest: &mut Fnv)
where
    L::Error: std::fmt::Debug,
{
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut episode = seed * 1000;
    let mut s = start(episode);
    let mut length = 0;
    learner.start_episode();
    for t in 0..steps {
        let action = learner.act(&s, &mut rng).expect("act");
        let a = action.explored;
        let noise = 0.2 * (unit(seed * 1_000_003 + t) - 0.5);
        let angle = 0.9 * s[1] + 0.1 * a + noise;
        let next = [s[0] - 0.15 + 0.05 * a, angle, angle - s[1]];
        let terminal = next[0] < -9.0;
        let reward = if terminal {
            1.0 - s[1] * s[1]
        } else {
            -(a - 0.3 * s[1]) * (a - 0.3 * s[1]) - 0.01 * next[0] * next[0]
        };
        let delta = learner
            .learn(&Transition::new(&s, action, reward, &next, terminal))
            .expect("learn");
        digest.values(&[action.greedy, action.explored, delta]);
        length += 1;
        if terminal || length == 150 {
            episode += 1;
            length = 0;
            s = start(episode);
            learner.start_episode();
        } else {
            s = next;
        }
    }
}

const STEPS: u64 = 3_000;

fn grid(sets: usize) -> RuleGrid {
    RuleGrid::uniform(&[(-10.0, 10.0), (-1.0, 1.0), (-1.0, 1.0)], sets).unwrap()
}

/// Rates large enough that the consequents move visibly in 3,000 steps.
fn one_step(gamma: f64) -> FaclParams {
    FaclParams::default()
        .with_critic_rate(0.05)
        .with_actor_rate(0.02)
        .with_gamma(gamma)
        .with_sigma(0.1)
}

fn facl_digest(sets: usize, params: FaclParams, seed: u64) -> u64 {
    let mut learner = Facl::new(grid(sets), params.check().unwrap());
    let mut digest = Fnv::new();
    drive(&mut learner, seed, STEPS, &mut digest);
    digest.values(learner.actor());
    digest.values(learner.critic());
    digest.0
}

fn lambda_digest(sets: usize, params: FaclParams, lambda: f64, trace: TraceKind, seed: u64) -> u64 {
    let params = FaclLambdaParams::default()
        .with_facl(params)
        .with_lambda(lambda)
        .with_trace(trace)
        .check()
        .unwrap();
    let mut learner = FaclLambda::new(grid(sets), params);
    let mut digest = Fnv::new();
    drive(&mut learner, seed, STEPS, &mut digest);
    digest.values(learner.actor());
    digest.values(learner.critic());
    digest.0
}

#[test]
fn the_digest_sees_every_bit() {
    let (mut a, mut b) = (Fnv::new(), Fnv::new());
    a.values(&[1.0, 2.0]);
    b.values(&[1.0, f64::from_bits(2.0f64.to_bits() ^ 1)]);
    assert_ne!(a.0, b.0);
    assert!((0..1000).map(unit).all(|u| (0.0..1.0).contains(&u)));
}

#[test]
fn one_step_facl_trajectories_are_pinned() {
    let got = [
        facl_digest(3, one_step(0.93), 1),
        facl_digest(7, one_step(0.93), 2),
        facl_digest(3, one_step(0.99).with_sigma(0.0), 3),
        facl_digest(3, FaclParams::paper(), 4),
    ];
    let want = [
        0x2c38_0858_6c29_d75c,
        0x592f_379e_b6b0_87c1,
        0x343c_3e84_ec77_e5c1,
        0x63d9_d332_0261_99e8,
    ];
    assert_eq!(got, want, "{got:#x?}");
}

/// FACL(lambda) cases: `(sets, gamma, lambda, trace, seed, digest)`.
const TRACE_PINS: [(usize, f64, f64, TraceKind, u64, u64); 9] = [
    (
        3,
        0.93,
        0.0,
        TraceKind::Accumulating,
        1,
        0x2c38_0858_6c29_d75c,
    ),
    (
        3,
        0.93,
        0.5,
        TraceKind::Accumulating,
        5,
        0x78e1_5e3c_3d94_c187,
    ),
    (
        3,
        0.93,
        0.9,
        TraceKind::Accumulating,
        6,
        0x2008_e32e_3a38_901a,
    ),
    (
        3,
        0.99,
        1.0,
        TraceKind::Accumulating,
        7,
        0xe259_76f8_fa01_ace6,
    ),
    (
        7,
        0.93,
        0.9,
        TraceKind::Accumulating,
        8,
        0x5d6b_4970_2568_03b2,
    ),
    (3, 0.93, 0.5, TraceKind::Replacing, 9, 0xf22a_e6c5_139e_b4ef),
    (
        3,
        0.93,
        0.9,
        TraceKind::Replacing,
        10,
        0x6135_c7a7_6476_2071,
    ),
    (
        3,
        0.99,
        1.0,
        TraceKind::Replacing,
        11,
        0xe9a8_0789_e38b_c9f0,
    ),
    (
        7,
        0.93,
        0.95,
        TraceKind::Replacing,
        12,
        0x73aa_38b5_7e36_6c28,
    ),
];

#[test]
fn accumulating_and_replacing_trace_trajectories_are_pinned() {
    let got: Vec<u64> = TRACE_PINS
        .iter()
        .map(|&(sets, gamma, lambda, trace, seed, _)| {
            lambda_digest(sets, one_step(gamma), lambda, trace, seed)
        })
        .collect();
    let want: Vec<u64> = TRACE_PINS.iter().map(|pin| pin.5).collect();
    assert_eq!(got, want, "{got:#x?}");
}

/// FACL(0) is one-step FACL: the same configuration and seed give the same digest
/// (a cross-check of the pins above, independent of their values).
#[test]
fn lambda_zero_pins_the_one_step_trajectory() {
    assert_eq!(
        lambda_digest(3, one_step(0.93), 0.0, TraceKind::Replacing, 1),
        facl_digest(3, one_step(0.93), 1)
    );
}
