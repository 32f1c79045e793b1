//! Nanoseconds per element: `libm` scalar, `skfacl-lanes` scalar, and
//! `skfacl-lanes` over `[f64; 4]` and `[f64; 8]`, for every function.
//!
//! ```text
//! cargo bench -p skfacl-lanes --bench lanes
//! ```
//!
//! Each iteration maps 1024 inputs; criterion's throughput line gives elements
//! per second (1 / ns per element). The lane widths are whatever the build
//! targets (x86-64's baseline is SSE2: two `f64` per register);
//! `RUSTFLAGS="-C target-cpu=native"` lets the same code use AVX2 or AVX-512,
//! with the same bits.

use std::hint::black_box;
use std::time::Duration;

use criterion::measurement::WallTime;
use criterion::{BenchmarkGroup, Criterion, Throughput, criterion_group, criterion_main};
use skfacl_lanes::{
    atan2, atan2_lanes, exp, exp_lanes, hypot, hypot_lanes, ln, ln_lanes, sin_cos, sin_cos_lanes,
};

const LEN: usize = 1024;

/// `LEN` inputs in `[lo, hi)` from a fixed SplitMix64 stream.
fn inputs(seed: u64, lo: f64, hi: f64) -> Vec<f64> {
    let mut state = seed;
    (0..LEN)
        .map(|_| {
            state = state.wrapping_add(0x9e37_79b9_7f4a_7c15);
            let mut z = state;
            z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
            z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
            z ^= z >> 31;
            lo + (hi - lo) * ((z >> 11) as f64 / (1u64 << 53) as f64)
        })
        .collect()
}

/// One scalar variant: `f` on every pair of inputs, one call per element.
fn bench_scalar(
    group: &mut BenchmarkGroup<'_, WallTime>,
    label: &str,
    a: &[f64],
    b: &[f64],
    f: impl Fn(f64, f64) -> f64,
) {
    group.bench_function(label, |bench| {
        bench.iter(|| {
            let mut out = [0.0; LEN];
            for (o, (&x, &y)) in out.iter_mut().zip(a.iter().zip(b)) {
                *o = f(x, y);
            }
            black_box(out)
        })
    });
}

/// Benches a function four ways over the inputs `a` and `b` (the second
/// argument of two-argument functions, ignored by one-argument ones).
macro_rules! bench_four {
    ($c:expr, $name:expr, $a:expr, $b:expr,
     libm: |$x:ident, $y:ident| $libm:expr,
     scalar: |$sx:ident, $sy:ident| $scalar:expr,
     lanes: |$lx:ident, $ly:ident| $lanes:expr) => {{
        let (a, b): (&[f64], &[f64]) = (&$a, &$b);
        let mut group = $c.benchmark_group($name);
        group.throughput(Throughput::Elements(LEN as u64));
        bench_scalar(&mut group, "libm", a, b, |$x: f64, $y: f64| $libm);
        bench_scalar(&mut group, "lanes-scalar", a, b, |$sx: f64, $sy: f64| {
            $scalar
        });
        bench_width!(group, "lanes-x4", 4, a, b, |$lx, $ly| $lanes);
        bench_width!(group, "lanes-x8", 8, a, b, |$lx, $ly| $lanes);
        group.finish();
    }};
}

/// One lane-wise variant: chunks of `N` lanes.
macro_rules! bench_width {
    ($group:expr, $label:expr, $n:literal, $a:expr, $b:expr, |$lx:ident, $ly:ident| $lanes:expr) => {
        $group.bench_function($label, |bench| {
            bench.iter(|| {
                let mut out = [0.0; LEN];
                for ((o, x), y) in out
                    .chunks_exact_mut($n)
                    .zip($a.chunks_exact($n))
                    .zip($b.chunks_exact($n))
                {
                    let $lx: [f64; $n] = x.try_into().unwrap();
                    let $ly: [f64; $n] = y.try_into().unwrap();
                    o.copy_from_slice(&$lanes);
                }
                black_box(out)
            })
        });
    };
}

fn lanes(c: &mut Criterion) {
    let angles = inputs(1, -std::f64::consts::PI, std::f64::consts::PI);
    let moderate = inputs(2, -10.0, 10.0);
    let positive = inputs(3, 1e-3, 1e3);
    let (xs, ys) = (inputs(4, -1e3, 1e3), inputs(5, -1e3, 1e3));

    bench_four!(c, "exp", moderate, moderate,
        libm: |x, _y| libm::exp(x), scalar: |x, _y| exp(x), lanes: |x, _y| exp_lanes(x));
    bench_four!(c, "ln", positive, positive,
        libm: |x, _y| libm::log(x), scalar: |x, _y| ln(x), lanes: |x, _y| ln_lanes(x));
    // sin_cos: both results are used (summed) so that neither is dead code.
    bench_four!(c, "sin_cos", angles, angles,
    libm: |x, _y| { let (s, c) = libm::sincos(x); s + c },
    scalar: |x, _y| { let (s, c) = sin_cos(x); s + c },
    lanes: |x, _y| {
        let (mut s, c) = sin_cos_lanes(x);
        s.iter_mut().zip(c).for_each(|(s, c)| *s += c);
        s
    });
    bench_four!(c, "atan2", ys, xs,
        libm: |x, y| libm::atan2(x, y), scalar: |x, y| atan2(x, y), lanes: |x, y| atan2_lanes(x, y));
    bench_four!(c, "hypot", xs, ys,
        libm: |x, y| libm::hypot(x, y), scalar: |x, y| hypot(x, y), lanes: |x, y| hypot_lanes(x, y));
}

criterion_group! {
    name = benches;
    // Short runs: the machine is shared.
    config = Criterion::default()
        .sample_size(20)
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(2));
    targets = lanes
}
criterion_main!(benches);
