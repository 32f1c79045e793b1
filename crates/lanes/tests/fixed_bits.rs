//! The results' bits are fixed: a hash of every function's outputs on a fixed
//! input stream, computed once and written here, must come out the same in
//! every build (debug or release, any `-C target-cpu`, any lane width). Run
//! `RUSTFLAGS="-C target-cpu=native" cargo test --release -p skfacl-lanes` to
//! check a CPU's wider vectors against these values.

use skfacl_lanes::{atan2_lanes, exp_lanes, hypot_lanes, ln_lanes, sin_cos_lanes};

use crate::support::{SPECIAL, SplitMix};

const INPUTS: usize = 1 << 14;

/// FNV-1a over the bits of `values`, continuing from `hash`.
fn fnv(hash: u64, values: &[f64]) -> u64 {
    values.iter().fold(hash, |h, v| {
        (h ^ v.to_bits()).wrapping_mul(0x0000_0100_0000_01b3)
    })
}

/// The hash of the five functions over `INPUTS` lanes (random moderate,
/// random wide and special inputs), evaluated `N` lanes at a time.
fn hash_outputs<const N: usize>() -> u64 {
    let mut rng = SplitMix(26);
    let mut draw = |i: usize| match i % 4 {
        0 => rng.uniform(-800.0, 800.0),
        1 => f64::from_bits(rng.next_u64()),
        2 => rng.uniform(-4.0, 4.0),
        _ => SPECIAL[(rng.next_u64() % SPECIAL.len() as u64) as usize],
    };
    let a: Vec<f64> = (0..INPUTS).map(&mut draw).collect();
    let b: Vec<f64> = (0..INPUTS).map(&mut draw).collect();
    // One output column per function, so that the hash does not depend on N.
    let mut columns: Vec<Vec<f64>> = (0..6).map(|_| Vec::with_capacity(INPUTS)).collect();
    for (x, y) in a.chunks_exact(N).zip(b.chunks_exact(N)) {
        let x: [f64; N] = x.try_into().unwrap();
        let y: [f64; N] = y.try_into().unwrap();
        let (s, c) = sin_cos_lanes(x);
        let outputs = [
            exp_lanes(x),
            ln_lanes(x),
            s,
            c,
            atan2_lanes(x, y),
            hypot_lanes(x, y),
        ];
        for (column, out) in columns.iter_mut().zip(outputs) {
            column.extend_from_slice(&out);
        }
    }
    columns
        .iter()
        .fold(0xcbf2_9ce4_8422_2325, |hash, column| fnv(hash, column))
}

/// Computed by this test's first run (x86-64, SSE2 baseline, debug).
const EXPECTED: u64 = 0x7e4e_8c17_e495_ed7e;

#[test]
fn output_bits_are_the_recorded_ones_for_every_width() {
    let hashes = [
        hash_outputs::<1>(),
        hash_outputs::<2>(),
        hash_outputs::<4>(),
        hash_outputs::<8>(),
    ];
    println!("hashes: {hashes:#018x?}");
    assert!(
        hashes.iter().all(|&h| h == EXPECTED),
        "{hashes:#018x?}, want {EXPECTED:#018x}"
    );
}
