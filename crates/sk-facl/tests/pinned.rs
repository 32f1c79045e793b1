//! A short training run pinned to committed values: any change of result bits
//! (arithmetic, the math functions, the exploration noise, the order of updates) fails here, so
//! that it is made on purpose, together with regenerating the documented results
//! (docs/data, docs/figures). Every documented number depends on these bits.
//!
//! When a change of bits is intended, run
//! `cargo test --release -p sk-facl --test lib pinned -- --nocapture`, copy the
//! printed values here, and regenerate the documented results.

use crate::support::training;
use sk_facl::{LearningConfig, Method, Mode, apollonius, evaluate, train};
use skfacl_pursuit_game::{PursuitGame, Scenario};

/// FNV-1a over the bits of a sequence of `f64`.
fn digest(values: impl IntoIterator<Item = f64>) -> u64 {
    values.into_iter().fold(0xcbf2_9ce4_8422_2325, |h, v| {
        v.to_bits()
            .to_le_bytes()
            .iter()
            .fold(h, |h, &b| (h ^ u64::from(b)).wrapping_mul(0x0100_0000_01b3))
    })
}

/// What is pinned: the greedy misses after training (exact and sampled, both
/// pursuers), and digests of the learning curve and of the learned consequents.
#[derive(Debug, PartialEq, Eq)]
struct Pinned {
    exact_miss_bits: [u64; 2],
    sampled_miss_bits: [u64; 2],
    curve_digest: u64,
    consequent_digest: u64,
}

fn run(method: Method, episodes: usize, seed: u64) -> Pinned {
    let mut game = PursuitGame::new(Scenario::case2()).expect("case 2 is valid");
    let mut agent = LearningConfig::project_default()
        .build(method, apollonius(), 2, seed)
        .expect("the default configuration is valid");
    let config = training(episodes, 0);
    let report = train(&mut agent, &mut game, &config, |_| {}).expect("training runs");
    let metrics = evaluate(&mut agent, &mut game, 0, Mode::Greedy).expect("evaluation runs");
    let curve = report
        .curve
        .miss
        .iter()
        .chain(&report.curve.miss_exact)
        .flatten()
        .copied();
    let consequents = (0..2).flat_map(|i| {
        let facl = agent
            .learner(i)
            .and_then(|l| l.as_facl())
            .expect("a learning method");
        facl.actor()
            .iter()
            .chain(facl.critic())
            .copied()
            .collect::<Vec<_>>()
    });
    let pinned = Pinned {
        exact_miss_bits: [0, 1].map(|i| metrics.pursuers[i].min_distance_exact.to_bits()),
        sampled_miss_bits: [0, 1].map(|i| metrics.pursuers[i].min_distance.to_bits()),
        curve_digest: digest(curve),
        consequent_digest: digest(consequents),
    };
    println!(
        "{method:?}, {episodes} episodes, seed {seed}: exact misses {:?}, sampled {:?}\n{pinned:#x?}",
        pinned.exact_miss_bits.map(f64::from_bits),
        pinned.sampled_miss_bits.map(f64::from_bits),
    );
    pinned
}

#[test]
fn a_short_sk_facl_training_run_is_pinned() {
    // Greedy misses after 300 episodes: 38.98 / 12.35 exact, 39.49 / 12.45 sampled.
    assert_eq!(
        run(Method::SkFacl, 300, 7),
        Pinned {
            exact_miss_bits: [0x4043_7d50_da75_05a3, 0x4028_b47f_320e_94e8],
            sampled_miss_bits: [0x4043_bf39_4b60_2bbb, 0x4028_e3f0_0333_3348],
            curve_digest: 0xb919_d715_5a8f_7cc7,
            consequent_digest: 0x3c25_1f96_d0cf_d809,
        }
    );
}

#[test]
fn a_short_pure_facl_training_run_is_pinned() {
    // Greedy misses after 300 episodes: 467.9 / 179.5 exact, 468.2 / 180.0 sampled.
    assert_eq!(
        run(Method::Facl(sk_facl::FaclBase::LineOfSight), 300, 7),
        Pinned {
            exact_miss_bits: [0x407d_3e9f_2d49_4b98, 0x4066_6f2c_2fe5_bd52],
            sampled_miss_bits: [0x407d_4289_e600_71c5, 0x4066_7f75_9448_d08e],
            curve_digest: 0xd1dc_41b5_2cd7_a495,
            consequent_digest: 0xa252_9476_cb9e_74e1,
        }
    );
}
