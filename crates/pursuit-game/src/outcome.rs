//! What one step decides, from the straight segments the agents fly over it: each
//! pursuer's sampled and exact closest approach, its capture, the evader's arrival
//! at its goal and the payoff that arrival settles. The game moves the agents; this
//! module only reads their segments and writes the metrics.

use nalgebra::{Point2, Vector2};

use crate::metrics::{EvaderMetrics, PursuerMetrics, closest_approach, first_contact};
use crate::rules::{CaptureCheck, Goal};

/// The time span `[t0, t1]` of one step, of length `dt`.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Span {
    /// Start instant `t_k`.
    pub(crate) t0: f64,
    /// End instant `t_(k+1) = (k + 1) dt`.
    pub(crate) t1: f64,
    /// Time step.
    pub(crate) dt: f64,
}

impl Span {
    /// The instant `s` into the step: `t0 + s` may round above `t1 = (k + 1) dt`.
    #[inline]
    fn at(self, s: f64) -> f64 {
        (self.t0 + s).min(self.t1)
    }
}

/// The evader's arrival at `goal` during the step in which it flies at `velocity`
/// from `e0` to `e1`, if any; a contact later in the step never happens.
pub(crate) fn goal_arrival(
    goal: &Goal,
    check: CaptureCheck,
    e0: Point2<f64>,
    e1: Point2<f64>,
    velocity: Vector2<f64>,
    span: Span,
) -> Option<f64> {
    let at_end = ((e1 - goal.position).norm() <= goal.radius).then_some(span.t1);
    match check {
        CaptureCheck::Sampled => at_end,
        CaptureCheck::Continuous => {
            first_contact(e0 - goal.position, velocity, span.dt, goal.radius)
                .map(|s| span.at(s))
                .or(at_end)
        }
    }
}

/// What the step has decided so far, one pursuer after the other.
#[derive(Debug)]
pub(crate) struct StepOutcome {
    check: CaptureCheck,
    span: Span,
    /// The evader's arrival at its goal during this step, if any; a capture at the
    /// same instant or earlier wins.
    arrival: Option<f64>,
    any_capture: bool,
    /// Earliest capture of the step.
    first_capture: f64,
    /// Under the continuous check, the exact miss up to the arrival.
    miss_to_arrival: f64,
}

impl StepOutcome {
    pub(crate) fn new(check: CaptureCheck, span: Span, arrival: Option<f64>) -> Self {
        Self {
            check,
            span,
            arrival,
            any_capture: false,
            first_capture: f64::INFINITY,
            miss_to_arrival: f64::INFINITY,
        }
    }

    /// One pursuer's segment: relative position `dp` and velocity `dv` to the evader
    /// at the start of the step, distance `d1` at its end. Updates its metrics `m`
    /// and records its capture within `capture`, if any.
    #[inline]
    pub(crate) fn pursuer(
        &mut self,
        m: &mut PursuerMetrics,
        dp: Vector2<f64>,
        dv: Vector2<f64>,
        d1: f64,
        capture: Option<f64>,
    ) {
        let Span { t0, t1, dt } = self.span;
        // Moving apart (or level) over the step, `dp . dv >= 0`: the segment is
        // closest at its start, `|dp|`, which is the previous sample bit for bit
        // (the same difference) and so not below the running minimum. The
        // division and the square root are only needed when closing.
        if dp.dot(&dv) < 0.0 {
            let (s, d_segment) = closest_approach(dp, dv, dt);
            if d_segment < m.min_distance_exact {
                m.min_distance_exact = d_segment;
                m.time_of_min_exact = self.span.at(s);
            }
        }
        // The end point is part of the segment; taking it from the sampled value
        // too keeps `exact <= sampled` even under rounding.
        if d1 < m.min_distance_exact {
            m.min_distance_exact = d1;
            m.time_of_min_exact = t1;
        }
        if d1 < m.min_distance {
            m.min_distance = d1;
            m.time_of_min = t1;
        }
        if let Some(arrived) = self.arrival
            && self.check == CaptureCheck::Continuous
        {
            self.miss_to_arrival = self
                .miss_to_arrival
                .min(closest_approach(dp, dv, arrived - t0).1);
        }
        if let Some(dc) = capture {
            let contact = match self.check {
                CaptureCheck::Sampled => (d1 <= dc).then_some(t1),
                CaptureCheck::Continuous => first_contact(dp, dv, dt, dc)
                    .map(|s| self.span.at(s))
                    .or((d1 <= dc).then_some(t1)),
            };
            let arrival = self.arrival;
            if let Some(t) = contact.filter(|&t| arrival.is_none_or(|arrived| t <= arrived)) {
                m.captured_at.get_or_insert(t);
                self.any_capture = true;
                self.first_capture = self.first_capture.min(t);
            }
        }
    }

    /// Whether the evader reached its goal in this step: it must arrive uncaptured.
    pub(crate) fn at_goal(&self) -> bool {
        self.arrival.is_some() && !self.any_capture
    }

    /// Whether the step ends the episode: a capture, or the evader at its goal.
    pub(crate) fn terminated(&self) -> bool {
        self.any_capture || self.at_goal()
    }

    /// The evader's metrics after the step, from the pursuers' (already updated).
    pub(crate) fn settle(&self, ev: &mut EvaderMetrics, pursuers: &[PursuerMetrics]) {
        let exact_before = ev.min_distance_exact;
        ev.min_distance = pursuers
            .iter()
            .map(|m| m.min_distance)
            .fold(f64::INFINITY, f64::min);
        ev.min_distance_exact = pursuers
            .iter()
            .map(|m| m.min_distance_exact)
            .fold(f64::INFINITY, f64::min);
        if self.any_capture {
            ev.captured_at = Some(self.first_capture);
        }
        if self.at_goal() {
            ev.reached_goal_at = self.arrival;
            ev.payoff = Some(match self.check {
                CaptureCheck::Sampled => ev.min_distance,
                CaptureCheck::Continuous => exact_before.min(self.miss_to_arrival),
            });
        }
    }
}
