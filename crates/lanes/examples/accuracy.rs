//! Measures the maximum error in ulp of every function of `skfacl-lanes`, and of
//! the `libm` crate on the same inputs, against a 128-bit reference computed by
//! `astro-float-num` (the core of `astro-float`); prints a Markdown table (the one in the README).
//!
//! ```text
//! cargo run --release -p skfacl-lanes --example accuracy [-- --scale 0.01]
//! ```
//!
//! Each function gets 10,000,000 inputs (times `--scale`), split over the
//! domains of its rows; the inputs come from a fixed SplitMix64 stream, so a
//! run is repeatable (`--only` runs one function, on its own stream). About 27 µs
//! of CPU per reference value: some 30 minutes of one idle core for the full run.

use astro_float_num::{BigFloat, Consts, RoundingMode};
use skfacl_lanes::{SIN_COS_MAX, atan2, exp, hypot, ln, sin_cos};

/// The reference precision in bits.
const P: usize = 128;
const RM: RoundingMode = RoundingMode::ToEven;

/// SplitMix64: the input stream.
struct SplitMix(u64);

impl SplitMix {
    fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }

    fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        let unit = (self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64);
        lo + (hi - lo) * unit
    }

    /// `±2^e * m` with `e` uniform in `[lo, hi)`, `m` in `[1, 2)`, a random sign.
    fn log_uniform(&mut self, lo: f64, hi: f64) -> f64 {
        let sign = if self.next_u64() & 1 == 0 { 1.0 } else { -1.0 };
        sign * self.uniform(lo, hi).exp2() * self.uniform(1.0, 2.0)
    }
}

/// The error of `value` in units in the last place of the exact `reference`
/// (the ulp of the binade that holds the reference, never below `2^-1074`). An
/// infinity is exact where the reference itself rounds to it (magnitude at
/// least `2^1024 - 2^970`, the overflow threshold of round-to-nearest).
fn ulp_error(value: f64, reference: &BigFloat) -> f64 {
    if value.is_infinite() {
        let threshold = big(f64::MAX).add(&big(2f64.powi(970)), P, RM);
        let overflows = reference.abs_cmp(&threshold).is_some_and(|c| c >= 0);
        let same_sign = reference.is_negative() == value.is_sign_negative();
        return if overflows && same_sign {
            0.0
        } else {
            f64::INFINITY
        };
    }
    if value.is_nan() {
        return f64::INFINITY;
    }
    let diff = big(value).sub_full_prec(reference);
    if diff.is_zero() {
        return 0.0;
    }
    let (words, _, _, diff_exp, _) = diff.as_raw_parts().expect("a finite difference");
    let top = *words.last().expect("a mantissa word") as f64;
    let ref_exp = reference.exponent().unwrap_or(-1074 + 53);
    let ulp_exp = (ref_exp as i64 - 53).max(-1074);
    // diff = 0.m * 2^diff_exp, m's top word read as an integer over 2^64.
    top * 2f64.powi((diff_exp as i64 - 64 - ulp_exp) as i32)
}

/// One row of the table: the worst and mean errors of ours and libm's.
#[derive(Default)]
struct Row {
    inputs: usize,
    ours_max: f64,
    ours_sum: f64,
    ours_at: (f64, Option<f64>),
    libm_max: f64,
    correctly_rounded: usize,
}

impl Row {
    fn add(&mut self, input: (f64, Option<f64>), ours: f64, libm: f64, reference: &BigFloat) {
        let (e_ours, e_libm) = (ulp_error(ours, reference), ulp_error(libm, reference));
        self.inputs += 1;
        self.ours_sum += e_ours;
        if e_ours > self.ours_max {
            self.ours_max = e_ours;
            self.ours_at = input;
        }
        self.libm_max = self.libm_max.max(e_libm);
        self.correctly_rounded += usize::from(e_ours <= 0.5);
    }

    fn print(&self, function: &str, domain: &str) {
        println!(
            "| {function} | {domain} | {} | {:.3} | {:.4} | {:.2} % | {:.3} | {:e}{} |",
            self.inputs,
            self.ours_max,
            self.ours_sum / self.inputs as f64,
            100.0 * self.correctly_rounded as f64 / self.inputs as f64,
            self.libm_max,
            self.ours_at.0,
            self.ours_at
                .1
                .map(|b| format!(", {b:e}"))
                .unwrap_or_default(),
        );
    }
}

/// `x` as a 128-bit float. `BigFloat::from_f64` misreads subnormals, so they
/// come in scaled by `2^600` and are scaled back exactly.
fn big(x: f64) -> BigFloat {
    if x != 0.0 && x.abs() < f64::MIN_POSITIVE {
        let scale = 2f64.powi(600);
        BigFloat::from_f64(x * scale, P).div(&BigFloat::from_f64(scale, P), P, RM)
    } else {
        BigFloat::from_f64(x, P)
    }
}

/// The rows of a two-argument function: for each `(domain, wide)`, `inputs`
/// pairs both uniform in `[-1e3, 1e3]` (`wide = None`) or both `±2^[lo, hi)`
/// (`wide = Some((lo, hi))`), drawn from `rng` in that order.
fn two_argument_rows(
    function: &str,
    rows: &[(&str, Option<(f64, f64)>)],
    rng: &mut SplitMix,
    inputs: usize,
    ours: impl Fn(f64, f64) -> f64,
    libm: impl Fn(f64, f64) -> f64,
    mut reference: impl FnMut(f64, f64) -> BigFloat,
) {
    for &(domain, wide) in rows {
        let mut row = Row::default();
        for _ in 0..inputs {
            let (a, b) = match wide {
                Some((lo, hi)) => (rng.log_uniform(lo, hi), rng.log_uniform(lo, hi)),
                None => (rng.uniform(-1e3, 1e3), rng.uniform(-1e3, 1e3)),
            };
            row.add((a, Some(b)), ours(a, b), libm(a, b), &reference(a, b));
        }
        row.print(function, domain);
    }
}

fn main() {
    let mut scale = 1.0;
    let mut only: Option<String> = None;
    let mut args = std::env::args().skip(1);
    while let Some(arg) = args.next() {
        match (arg.as_str(), args.next()) {
            ("--scale", Some(v)) if v.parse::<f64>().is_ok_and(|v| v > 0.0) => {
                scale = v.parse().unwrap_or(1.0);
            }
            ("--only", Some(v)) => only = Some(v),
            _ => {
                eprintln!("usage: accuracy [--scale FACTOR] [--only exp|ln|sin_cos|atan2|hypot]");
                std::process::exit(2);
            }
        }
    }
    let wanted = |function: &str| only.as_deref().is_none_or(|o| o == function);
    let count = |millions: f64| ((millions * 1e6 * scale) as usize).max(1);
    let mut cc = Consts::new().expect("astro-float's constant cache");
    let pi = cc.pi(P * 2, RM);

    println!(
        "| function | domain | inputs | max ulp | mean ulp | correctly rounded | libm max ulp | worst input |"
    );
    println!("| --- | --- | ---: | ---: | ---: | ---: | ---: | --- |");

    // Each function draws from its own stream, so `--only` repeats its rows.
    let mut rng = SplitMix(0x5eed_1a90);
    let exp_rows: [(&str, f64, f64, f64); 2] = [
        ("[-745.13, 709.78]", -745.13, 709.78, 5.0),
        ("[-1, 1]", -1.0, 1.0, 5.0),
    ];
    for (domain, lo, hi, millions) in exp_rows.into_iter().filter(|_| wanted("exp")) {
        let mut row = Row::default();
        for _ in 0..count(millions) {
            let x = rng.uniform(lo, hi);
            row.add((x, None), exp(x), libm::exp(x), &big(x).exp(P, RM, &mut cc));
        }
        row.print("exp", domain);
    }

    // Each function draws from its own stream, so `--only` repeats its rows.
    let mut rng = SplitMix(0x5eed_1a91);
    let ln_rows = [("all positive floats", 5.0, false), ("[0.5, 2]", 5.0, true)];
    for (domain, millions, near_one) in ln_rows.into_iter().filter(|_| wanted("ln")) {
        let mut row = Row::default();
        for _ in 0..count(millions) {
            let x = if near_one {
                rng.uniform(0.5, 2.0)
            } else {
                // A positive finite float from its bits: exponents uniform.
                f64::from_bits(rng.next_u64() % 0x7ff0_0000_0000_0000)
            };
            row.add((x, None), ln(x), libm::log(x), &big(x).ln(P, RM, &mut cc));
        }
        row.print("ln", domain);
    }

    // Each function draws from its own stream, so `--only` repeats its rows.
    let mut rng = SplitMix(0x5eed_1a92);
    let trig_rows = [
        ("[-pi, pi]", std::f64::consts::PI, 5.0),
        ("[-1e5, 1e5]", 1e5, 4.0),
        ("[-2^20, 2^20]", SIN_COS_MAX, 1.0),
    ];
    let mut sin_rows = Vec::new();
    let mut cos_rows = Vec::new();
    for (domain, range, millions) in trig_rows.into_iter().filter(|_| wanted("sin_cos")) {
        let (mut sin_row, mut cos_row) = (Row::default(), Row::default());
        for _ in 0..count(millions) {
            let x = rng.uniform(-range, range);
            let (s, c) = sin_cos(x);
            sin_row.add((x, None), s, libm::sin(x), &big(x).sin(P, RM, &mut cc));
            cos_row.add((x, None), c, libm::cos(x), &big(x).cos(P, RM, &mut cc));
        }
        sin_rows.push((domain, sin_row));
        cos_rows.push((domain, cos_row));
    }
    for (domain, row) in &sin_rows {
        row.print("sin (sin_cos)", domain);
    }
    for (domain, row) in &cos_rows {
        row.print("cos (sin_cos)", domain);
    }

    if wanted("atan2") {
        let rows = [
            ("[-1e3, 1e3]^2", None),
            ("±2^[-600, 600], both", Some((-600.0, 600.0))),
        ];
        let reference = |y: f64, x: f64| {
            let ratio = big(y).div(&big(x), 2 * P, RM);
            let angle = ratio.atan(2 * P, RM, &mut cc);
            match (x < 0.0, y >= 0.0) {
                (false, _) => angle,
                (true, true) => angle.add(&pi, 2 * P, RM),
                (true, false) => angle.sub(&pi, 2 * P, RM),
            }
        };
        let mut rng = SplitMix(0x5eed_1a93);
        two_argument_rows(
            "atan2",
            &rows,
            &mut rng,
            count(5.0),
            atan2,
            libm::atan2,
            reference,
        );
    }
    if wanted("hypot") {
        let rows = [
            ("[-1e3, 1e3]^2", None),
            ("±2^[-1074, 1023], both", Some((-1074.0, 1023.0))),
        ];
        let reference = |x: f64, y: f64| {
            let square = |v: f64| big(v).mul_full_prec(&big(v));
            square(x).add_full_prec(&square(y)).sqrt(P, RM)
        };
        let mut rng = SplitMix(0x5eed_1a94);
        two_argument_rows(
            "hypot",
            &rows,
            &mut rng,
            count(5.0),
            hypot,
            libm::hypot,
            reference,
        );
    }
}
