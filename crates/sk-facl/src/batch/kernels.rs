//! The composition's arithmetic over lanes: plain loops over arrays, written so
//! that every lane computes what the scalar code computes, in the same order
//! (common cases as selects, rare ones handed to the scalar code lane by lane).

use crate::features::{ANGLE_UNIVERSE, DISTANCE_UNIVERSE};
use crate::reward::zero_effort_miss;
use skfacl_apollonius::{Engagement, GuideLaw};
use skfacl_pursuit_game::{Point2, Vector2, wrap_angle};
use std::f64::consts::{PI, TAU};
use std::ops::Range;

/// `wrap_angle`'s folding of a value within one turn of `(-pi, pi]`.
#[inline(always)]
fn fold(w: f64) -> f64 {
    let up = if w > PI { w - TAU } else { w };
    if w <= -PI { w + TAU } else { up }
}

/// `wrap_angle` of every value: the cases within 2.5 pi of zero as selects, the
/// others by `wrap_angle` itself.
#[inline(always)]
pub(super) fn wrap_all(values: &mut [f64]) {
    for v in values.iter_mut() {
        let a = *v;
        let high = fold(a - TAU);
        let low = fold(a + TAU);
        let r = if a > PI && a <= 2.5 * PI { high } else { a };
        *v = if (-2.5 * PI..=-PI).contains(&a) {
            low
        } else {
            r
        };
    }
    for v in values.iter_mut() {
        if !(*v > -PI && *v <= PI) {
            *v = wrap_angle(*v);
        }
    }
}

/// The pursuers' and evaders' positions and headings at one observation, lane by
/// lane (the evader of a lane's run repeated on each of its lanes).
#[derive(Debug, Clone, Default)]
pub(super) struct Seen {
    pub(super) px: Vec<f64>,
    pub(super) py: Vec<f64>,
    pub(super) heading: Vec<f64>,
    pub(super) distance: Vec<f64>,
    pub(super) speed: Vec<f64>,
    pub(super) evader_speed: Vec<f64>,
    pub(super) ex: Vec<f64>,
    pub(super) ey: Vec<f64>,
    pub(super) evader_heading: Vec<f64>,
    pub(super) dt: Vec<f64>,
}

impl Seen {
    pub(super) fn with_lanes(m: usize) -> Self {
        let v = || vec![0.0; m];
        Self {
            px: v(),
            py: v(),
            heading: v(),
            distance: v(),
            speed: v(),
            evader_speed: v(),
            ex: v(),
            ey: v(),
            evader_heading: v(),
            dt: v(),
        }
    }

    /// Lane `j`'s engagement (as `guide::engagement`).
    pub(super) fn engagement(&self, j: usize) -> Engagement {
        Engagement {
            pursuer: Point2::new(self.px[j], self.py[j]),
            pursuer_heading: self.heading[j],
            evader: Point2::new(self.ex[j], self.ey[j]),
            evader_heading: self.evader_heading[j],
            pursuer_speed: self.speed[j],
            evader_speed: self.evader_speed[j],
            dt: self.dt[j],
        }
    }
}

/// Scratch arrays of the kernels.
#[derive(Debug, Clone, Default)]
pub(super) struct Scratch {
    a: Vec<f64>,
    b: Vec<f64>,
    c: Vec<f64>,
    d: Vec<f64>,
    e: Vec<f64>,
}

impl Scratch {
    pub(super) fn with_lanes(m: usize) -> Self {
        Self {
            a: vec![0.0; m],
            b: vec![0.0; m],
            c: vec![0.0; m],
            d: vec![0.0; m],
            e: vec![0.0; m],
        }
    }
}

/// Lanes `lanes` of `v`, known to be `n` long.
#[inline(always)]
fn part<'a>(v: &'a [f64], lanes: &Range<usize>, n: usize) -> &'a [f64] {
    &v[lanes.clone()][..n]
}

/// `atan2(y[j], x[j])` into `out[j]` (skfacl-lanes', four lanes at a time: the
/// bits of the scalar `skfacl_lanes::atan2` the single run calls).
#[inline(always)]
fn atan2_all(y: &[f64], x: &[f64], out: &mut [f64]) {
    let n = out.len().min(y.len()).min(x.len());
    let (y, x, out) = (&y[..n], &x[..n], &mut out[..n]);
    let mut chunks = out
        .chunks_exact_mut(4)
        .zip(y.chunks_exact(4).zip(x.chunks_exact(4)));
    for (o, (y, x)) in &mut chunks {
        let y4 = [y[0], y[1], y[2], y[3]];
        let x4 = [x[0], x[1], x[2], x[3]];
        o.copy_from_slice(&skfacl_lanes::atan2_lanes(y4, x4));
    }
    let done = n - n % 4;
    for k in done..n {
        out[k] = skfacl_lanes::atan2(y[k], x[k]);
    }
}

/// `sin_cos(theta[j])` into `(sin[j], cos[j])` (skfacl-lanes', four lanes at a
/// time: the bits of the scalar `skfacl_lanes::sin_cos`).
#[inline(always)]
fn sin_cos_all(theta: &[f64], sin: &mut [f64], cos: &mut [f64]) {
    let n = theta.len().min(sin.len()).min(cos.len());
    let (theta, sin, cos) = (&theta[..n], &mut sin[..n], &mut cos[..n]);
    let done = n - n % 4;
    for k in (0..done).step_by(4) {
        let t = [theta[k], theta[k + 1], theta[k + 2], theta[k + 3]];
        let (s, c) = skfacl_lanes::sin_cos_lanes(t);
        sin[k..k + 4].copy_from_slice(&s);
        cos[k..k + 4].copy_from_slice(&c);
    }
    for k in done..n {
        (sin[k], cos[k]) = skfacl_lanes::sin_cos(theta[k]);
    }
}

/// The features of every lane (as `Features` with the lanes' parameters and no
/// line of sight from the guide): `previous_angle` is updated, the states are
/// written three per lane into `out`.
#[inline(always)]
pub(super) fn features<'a>(
    lanes: Range<usize>,
    seen: &'a Seen,
    line_of_sight: &[bool],
    scales: &[(f64, f64, f64)],
    previous_angle: &mut [f64],
    scratch: &mut Scratch,
    out: &mut [f64],
) {
    let n = lanes.len();
    let Scratch { a, b, c, .. } = scratch;
    let (dx, dy, angle) = (&mut a[..n], &mut b[..n], &mut c[..n]);
    let at = |v: &'a [f64]| part(v, &lanes, n);
    let (px, py, ex, ey) = (at(&seen.px), at(&seen.py), at(&seen.ex), at(&seen.ey));
    let (heading, evader_heading, distance) = (
        at(&seen.heading),
        at(&seen.evader_heading),
        at(&seen.distance),
    );
    let line_of_sight = &line_of_sight[lanes.clone()][..n];
    let scales = &scales[lanes.clone()][..n];
    let previous = &mut previous_angle[lanes.clone()][..n];
    let out = &mut out[lanes.start * 3..lanes.end * 3][..3 * n];
    for k in 0..n {
        dx[k] = ex[k] - px[k];
        dy[k] = ey[k] - py[k];
    }
    atan2_all(dy, dx, angle);
    for k in 0..n {
        let reference = if line_of_sight[k] {
            angle[k]
        } else {
            heading[k]
        };
        angle[k] = reference - evader_heading[k];
    }
    wrap_all(angle);
    let rate = dx;
    for k in 0..n {
        rate[k] = angle[k] - previous[k];
        previous[k] = angle[k];
    }
    wrap_all(rate);
    for (k, row) in out.chunks_exact_mut(3).enumerate().take(n) {
        let (offset, distance_scale, rate_scale) = scales[k];
        row[0] = ((distance[k] - offset) / distance_scale)
            .clamp(DISTANCE_UNIVERSE.0, DISTANCE_UNIVERSE.1);
        row[1] = (angle[k] / PI).clamp(ANGLE_UNIVERSE.0, ANGLE_UNIVERSE.1);
        row[2] = (rate[k] / rate_scale).clamp(ANGLE_UNIVERSE.0, ANGLE_UNIVERSE.1);
    }
}

/// The ZEM-shaping state of the lanes (as `ZemShaping`).
#[derive(Debug, Clone, Default)]
pub(super) struct Shaping {
    pub(super) scale: Vec<f64>,
    pub(super) stop_at_pass: Vec<bool>,
    pub(super) tracked: Vec<(f64, f64, f64, f64)>,
    pub(super) previous_zem: Vec<Option<f64>>,
    pub(super) start_distance: Vec<f64>,
    pub(super) previous_distance: Vec<f64>,
    pub(super) passed: Vec<bool>,
}

impl Shaping {
    /// Starts lane `j`'s episode at `seen`.
    pub(super) fn start(&mut self, seen: &Seen, j: usize) {
        self.tracked[j] = (seen.px[j], seen.py[j], seen.ex[j], seen.ey[j]);
        self.previous_zem[j] = None;
        self.start_distance[j] = seen.distance[j];
        self.previous_distance[j] = seen.distance[j];
        self.passed[j] = false;
    }

    /// The rewards of the lanes where `learning` holds, into `reward`.
    #[inline(always)]
    pub(super) fn rewards(
        &mut self,
        lanes: Range<usize>,
        seen: &Seen,
        learning: &[bool],
        reward: &mut [f64],
    ) {
        for j in lanes {
            if !learning[j] {
                continue;
            }
            let (tpx, tpy, tex, tey) = self.tracked[j];
            let position = Point2::new(seen.px[j], seen.py[j]);
            let evader = Point2::new(seen.ex[j], seen.ey[j]);
            let moved_p: Vector2<f64> = position - Point2::new(tpx, tpy);
            let moved_e: Vector2<f64> = evader - Point2::new(tex, tey);
            let dt = seen.dt[j];
            self.tracked[j] = (seen.px[j], seen.py[j], seen.ex[j], seen.ey[j]);
            let (vp, ve) = (moved_p / dt, moved_e / dt);
            let zem = zero_effort_miss(position - evader, vp - ve);
            let scale = self.scale[j];
            reward[j] = self.previous_zem[j].map_or(0.0, |before| scale * (before - zem));
            self.previous_zem[j] = Some(zem);
            let distance = seen.distance[j];
            if self.stop_at_pass[j]
                && distance > self.previous_distance[j]
                && self.previous_distance[j] < 0.5 * self.start_distance[j]
            {
                self.passed[j] = true;
            }
            self.previous_distance[j] = distance;
        }
    }
}

/// The Apollonius headings (eq. 24, as `Apollonius::headings_and_lines_of_sight`)
/// of the lanes where `due` holds, into `heading`; `lead[j]` is lane `j`'s lead
/// time, if any. A lane off the common case (a coincident or degenerate
/// engagement, a non-finite value) goes through `law` itself; its error is
/// passed to `failed` with the lane.
#[allow(clippy::too_many_arguments, reason = "the kernel's arrays")]
#[inline(always)]
pub(super) fn apollonius<'a, L: GuideLaw>(
    lanes: Range<usize>,
    seen: &'a Seen,
    laws: &[L],
    lead: &[Option<f64>],
    due: &[bool],
    scratch: &mut Scratch,
    heading: &mut [f64],
    mut failed: impl FnMut(usize, skfacl_apollonius::Error),
) {
    let Scratch { a, b, c, d, e } = scratch;
    let r = lanes.clone();
    let (dir_x, dir_y, odd) = (&mut a[r.clone()], &mut b[r.clone()], &mut c[r.clone()]);
    let sin_cos = (d, e);
    let n = lanes.len();
    let (dir_x, dir_y, odd) = (&mut dir_x[..n], &mut dir_y[..n], &mut odd[..n]);
    let at = |v: &'a [f64]| part(v, &lanes, n);
    let (pxs, pys, exs, eys) = (at(&seen.px), at(&seen.py), at(&seen.ex), at(&seen.ey));
    let (headings, evader_headings) = (at(&seen.heading), at(&seen.evader_heading));
    let (speeds, evader_speeds, dts) = (at(&seen.speed), at(&seen.evader_speed), at(&seen.dt));
    let lead = &lead[lanes.clone()][..n];
    let (ux_all, uy_all) = (&mut sin_cos.0[..n], &mut sin_cos.1[..n]);
    // `heading_vector` of the evaders' headings: angles beyond `SIN_COS_MAX`
    // wrapped first, then `sin_cos` four lanes at a time.
    let theta = &mut odd[..n];
    for k in 0..n {
        let t = evader_headings[k];
        theta[k] = if t.abs() <= skfacl_lanes::SIN_COS_MAX {
            t
        } else {
            0.0
        };
    }
    for k in 0..n {
        let t = evader_headings[k];
        let near = t.abs() <= skfacl_lanes::SIN_COS_MAX;
        if !near {
            theta[k] = wrap_angle(t);
        }
    }
    sin_cos_all(theta, uy_all, ux_all);
    for k in 0..n {
        let (px, py, ex, ey) = (pxs[k], pys[k], exs[k], eys[k]);
        let (v_p, v_e, dt) = (speeds[k], evader_speeds[k], dts[k]);
        let theta_e = evader_headings[k];
        let probe = (px * 0.0 + py * 0.0)
            + (headings[k] * 0.0 + ex * 0.0)
            + (ey * 0.0 + theta_e * 0.0)
            + (v_p * 0.0 + v_e * 0.0)
            + dt * 0.0;
        let (rx, ry) = (ex - px, ey - py);
        let larger = rx.abs().max(ry.abs());
        let common = probe == 0.0
            && v_p >= 0.0
            && v_e >= 0.0
            && dt >= 0.0
            && v_p != 0.0
            && (1e-150..=1e150).contains(&larger);
        odd[k] = if common { 0.0 } else { 1.0 };
        let distance = (rx * rx + ry * ry).sqrt();
        let (lx, ly) = (rx / distance, ry / distance);
        let (ux, uy) = (ux_all[k], uy_all[k]);
        let sin_alpha = lx * uy - ly * ux;
        let cos_alpha = -(lx * ux + ly * uy);
        let intercept = v_p >= v_e || (cos_alpha >= 0.0 && v_e * sin_alpha.abs() <= v_p);
        let sin_phi = (v_e * sin_alpha / v_p).clamp(-1.0, 1.0);
        let cos_phi = ((1.0 - sin_phi) * (1.0 + sin_phi)).sqrt();
        let (ix, iy) = (lx * cos_phi + -ly * sin_phi, ly * cos_phi + lx * sin_phi);
        let s = v_e * lead[k].unwrap_or(dt);
        let (near_x, near_y) = (lx + ux * (s / distance), ly + uy * (s / distance));
        let (far_x, far_y) = (lx * (distance / s) + ux, ly * (distance / s) + uy);
        let (escape_x, escape_y) = if s <= distance {
            (near_x, near_y)
        } else {
            (far_x, far_y)
        };
        dir_x[k] = if intercept { ix } else { escape_x };
        dir_y[k] = if intercept { iy } else { escape_y };
    }
    let heading = &mut heading[r];
    atan2_all(dir_y, dir_x, heading);
    wrap_all(heading);
    for (k, j) in lanes.enumerate() {
        if due[j] && odd[k] != 0.0 {
            let mut out = [(0.0, None)];
            match laws[j].headings_and_lines_of_sight(&[seen.engagement(j)], &mut out) {
                Ok(()) => heading[k] = out[0].0,
                Err((_, e)) => failed(j, e),
            }
        }
    }
}

/// A piece of work over lanes, run by [`Isa::run`]: its `run` must be
/// `#[inline(always)]`, so that it is compiled into the instruction set's copy.
pub(super) trait Kernel {
    type Output;
    fn run(self) -> Self::Output;
}

#[cfg(feature = "simd")]
struct Dispatched<K>(K);

#[cfg(feature = "simd")]
impl<K: Kernel> pulp::WithSimd for Dispatched<K> {
    type Output = K::Output;

    #[inline(always)]
    fn with_simd<S: pulp::Simd>(self, _simd: S) -> K::Output {
        self.0.run()
    }
}

/// Runs kernels compiled for the best instruction set the CPU has (with the
/// `simd` feature), or for the target's baseline: the same bits either way.
#[derive(Debug, Clone, Copy)]
pub(super) struct Isa {
    #[cfg(feature = "simd")]
    arch: pulp::Arch,
}

impl Isa {
    pub(super) fn detect() -> Self {
        Self {
            #[cfg(feature = "simd")]
            arch: pulp::Arch::new(),
        }
    }

    #[inline(always)]
    pub(super) fn run<K: Kernel>(self, kernel: K) -> K::Output {
        #[cfg(feature = "simd")]
        {
            self.arch.dispatch(Dispatched(kernel))
        }
        #[cfg(not(feature = "simd"))]
        {
            kernel.run()
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::features::{AngleFeature, FeatureMap, FeatureParams};
    use proptest::prelude::*;
    use skfacl_apollonius::Apollonius;
    use skfacl_pursuit_game::{AgentState, Observation, PursuerObservation};

    /// Angles near every case of `wrap_angle`: inside, within one and 2.5 turns,
    /// far, and the special values.
    fn angle() -> impl Strategy<Value = f64> {
        prop_oneof![
            -4.0 * PI..4.0 * PI,
            -1e6..1e6f64,
            prop::sample::select(vec![
                PI,
                -PI,
                2.5 * PI,
                -2.5 * PI,
                3.0 * PI,
                0.0,
                -0.0,
                f64::NAN,
                f64::INFINITY,
                1e300,
            ]),
        ]
    }

    proptest! {
        #[test]
        fn wrap_all_is_wrap_angle(values in prop::collection::vec(angle(), 0..20)) {
            let mut wrapped = values.clone();
            wrap_all(&mut wrapped);
            for (w, v) in wrapped.iter().zip(&values) {
                prop_assert_eq!(w.to_bits(), wrap_angle(*v).to_bits(), "{}", v);
            }
        }

        #[test]
        fn the_apollonius_kernel_is_the_law(
            lanes in prop::collection::vec(
                (
                    (-3e3..3e3f64, -3e3..3e3f64, -4.0..4.0f64),
                    (-3e3..3e3f64, -3e3..3e3f64, prop_oneof![angle(), -1e7..1e7f64]),
                    (0.0..80.0f64, 0.0..80.0f64, prop::option::of(0.0..5.0f64)),
                    any::<bool>(),
                ),
                1..9,
            ),
        ) {
            let m = lanes.len();
            let mut seen = Seen::with_lanes(m);
            let mut laws = Vec::new();
            let mut lead = Vec::new();
            for (j, ((px, py, ph), (ex, ey, eh), (vp, ve, t), same)) in lanes.iter().enumerate() {
                // Some lanes coincide with their evader (the scalar fallback).
                let (ex, ey) = if *same { (*px, *py) } else { (*ex, *ey) };
                seen.px[j] = *px;
                seen.py[j] = *py;
                seen.heading[j] = *ph;
                seen.ex[j] = ex;
                seen.ey[j] = ey;
                seen.evader_heading[j] = *eh;
                seen.speed[j] = *vp;
                seen.evader_speed[j] = *ve;
                seen.dt[j] = 0.1;
                let law = match t {
                    Some(t) => Apollonius::with_lead_time(*t).unwrap(),
                    None => Apollonius::default(),
                };
                laws.push(law);
                lead.push(*t);
            }
            let due = vec![true; m];
            let mut heading = vec![0.0; m];
            let mut scratch = Scratch::with_lanes(m);
            let mut failures = Vec::new();
            apollonius(0..m, &seen, &laws, &lead, &due, &mut scratch, &mut heading, |j, e| {
                failures.push((j, e.to_string()));
            });
            for j in 0..m {
                let law = laws[j];
                match law.heading(&seen.engagement(j)) {
                    Ok(h) => prop_assert_eq!(heading[j].to_bits(), h.to_bits(), "lane {}", j),
                    Err(e) => prop_assert!(failures.contains(&(j, e.to_string()))),
                }
            }
        }

        #[test]
        fn the_features_kernel_is_the_feature_map(
            lanes in prop::collection::vec(
                (
                    (-3e3..3e3f64, -3e3..3e3f64, -4.0..4.0f64, 0.0..3e3f64),
                    (-3e3..3e3f64, -3e3..3e3f64, -4.0..4.0f64),
                    -4.0..4.0f64,
                    any::<bool>(),
                ),
                1..9,
            ),
        ) {
            let m = lanes.len();
            let mut seen = Seen::with_lanes(m);
            let mut previous = vec![0.0; m];
            let mut line_of_sight = Vec::new();
            let mut scales = Vec::new();
            let mut expected = Vec::new();
            for (j, ((px, py, ph, d), (ex, ey, eh), before, los)) in lanes.iter().enumerate() {
                seen.px[j] = *px;
                seen.py[j] = *py;
                seen.heading[j] = *ph;
                seen.distance[j] = *d;
                seen.ex[j] = *ex;
                seen.ey[j] = *ey;
                seen.evader_heading[j] = *eh;
                let params = FeatureParams {
                    angle: if *los { AngleFeature::LineOfSight } else { AngleFeature::Heading },
                    ..FeatureParams::default()
                };
                line_of_sight.push(*los);
                scales.push((params.distance_offset, params.distance_scale, params.rate_scale));
                // The feature map after a reset at an observation whose angle was
                // `before`, then at this one.
                let obs = |ex: f64, ey: f64, eh: f64| Observation {
                    step: 0,
                    time: 0.0,
                    dt: 0.1,
                    evader: AgentState {
                        position: Point2::new(ex, ey),
                        heading: eh,
                        speed: 1.0,
                    },
                    pursuers: vec![PursuerObservation {
                        position: Point2::new(*px, *py),
                        heading: *ph,
                        true_speed: 1.0,
                        believed_speed: 1.0,
                        believed_evader_speed: 1.0,
                        distance: *d,
                    }],
                    goal: None,
                    evader_controlled: false,
                    goal_reached: false,
                };
                let mut map = params.check().unwrap();
                // An evader heading that makes the reset's angle `before` (within
                // the scalar arithmetic), so that both start from the same angle.
                map.reset(&obs(*ex, *ey, *eh + *before), 0);
                let mut reset_seen = Seen::with_lanes(1);
                reset_seen.px[0] = *px;
                reset_seen.py[0] = *py;
                reset_seen.heading[0] = *ph;
                reset_seen.distance[0] = *d;
                reset_seen.ex[0] = *ex;
                reset_seen.ey[0] = *ey;
                reset_seen.evader_heading[0] = *eh + *before;
                let mut p = [0.0];
                let mut scratch = Scratch::with_lanes(1);
                let mut out = [0.0; 3];
                features(0..1, &reset_seen, &[*los], &[scales[j]], &mut p, &mut scratch, &mut out);
                previous[j] = p[0];
                let mut row = [0.0; 3];
                map.features(&obs(*ex, *ey, *eh), 0, &mut row);
                expected.push(row);
            }
            let mut scratch = Scratch::with_lanes(m);
            let mut out = vec![0.0; 3 * m];
            features(0..m, &seen, &line_of_sight, &scales, &mut previous, &mut scratch, &mut out);
            for (j, row) in expected.iter().enumerate() {
                for q in 0..3 {
                    prop_assert_eq!(out[3 * j + q].to_bits(), row[q].to_bits(), "lane {} input {}", j, q);
                }
            }
        }
    }
}
