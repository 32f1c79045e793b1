//! An evader's guide law from the pursuers' Apollonius circles: head for a goal
//! while keeping out of every region a pursuer reaches first.

use std::f64::consts::{FRAC_PI_2, PI};

use crate::angle::wrap_angle;
use crate::error::check_finite_non_negative;
use crate::law::{Context, GuideLaw, PurePursuit, reads_context_law};
use crate::{Engagement, Error, heading_vector};
use nalgebra::Point2;

/// Reach-avoid guidance for an evader: fly to the goal unless the straight course
/// enters a pursuer's (inflated) Apollonius disc; then fly the tangent of that disc
/// nearest to the goal course.
///
/// The law reads several engagements ([`GuideLaw::heading_in_context`]):
///
/// - its own, with the evader as the `pursuer` of the engagement and its goal as the
///   `evader` (a target at rest): the goal course is the line of sight;
/// - one *threat* per pursuer: that pursuer chasing the evader, with the speeds the
///   evader believes (`pursuer_speed` the pursuer's, `evader_speed` its own).
///
/// For a threat with speed ratio `k = v_p / v_e < 1` at distance `d`, the points the
/// pursuer reaches no later than the evader form the Apollonius disc of centre
/// `C = P + (P - E) k^2 / (1 - k^2)` and radius `r = k d / (1 - k^2)` (eqs. 13-15 with
/// the roles of the paper). The law inflates it by [`margin`](Self::margin), a
/// distance: the headings whose ray meets the inflated disc form a cone around the
/// direction `E -> P` of half-width `asin(min(1, k + margin (1 - k^2) / d))`, which
/// is the capture cone of eq. 17 for `margin = 0` and widens as the pursuer closes
/// in. A heading is *safe* from a threat when its course, over the distance to the
/// goal, does not enter the inflated disc (a disc beyond the goal does not block).
///
/// The commanded heading is, among the goal course and the edges of every cone
/// (each turned outwards by 1e-9 rad, so that the tangent itself is safe), the safe
/// one closest to the goal course. When none is safe (the pursuers close the way on
/// both sides, or the evader is inside an inflated disc), the margin is given up in
/// steps (half, a quarter, none); with no margin and still nothing safe, the
/// candidate that lies deepest outside the cones that contain it. A threat with `k >= 1` reaches every
/// point first: it is ignored, as no heading avoids it.
///
/// Without threats it is goal seeking ([`PurePursuit`] on its own engagement), bit
/// for bit.
///
/// ```
/// use skfacl_apollonius::{ApolloniusEvasion, Context, Engagement, GuideLaw, Point2, PurePursuit};
///
/// // The evader at the origin wants to reach (1000, 0); a pursuer sits on the way.
/// let own = Engagement {
///     pursuer: Point2::new(0.0, 0.0),
///     pursuer_heading: 0.0,
///     evader: Point2::new(1000.0, 0.0),
///     evader_heading: 0.0,
///     pursuer_speed: 50.0,
///     evader_speed: 0.0,
///     dt: 1.0,
/// };
/// let threat = Engagement {
///     pursuer: Point2::new(500.0, 10.0),
///     pursuer_heading: 3.0,
///     evader: Point2::new(0.0, 0.0),
///     evader_heading: 0.0,
///     pursuer_speed: 30.0,
///     evader_speed: 50.0,
///     dt: 1.0,
/// };
/// let law = ApolloniusEvasion::new(100.0)?;
/// let (heading, _) = law.heading_in_context(&own, &Context::new(&[threat], None))?;
/// // It turns away from the pursuer (to the right, below it), by more than the cone
/// // of eq. 17 (asin 0.6 about the line of sight).
/// assert!(heading < 10.0_f64.atan2(500.0) - 0.6_f64.asin());
/// // With no threat it seeks the goal.
/// let alone = Context::new(&[], None);
/// assert_eq!(law.heading_in_context(&own, &alone)?.0, PurePursuit.heading(&own)?);
/// # Ok::<(), skfacl_apollonius::Error>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ApolloniusEvasion {
    margin: f64,
    deadline: Option<f64>,
}

/// Outward turn of a cone's edge, so that the tangent course counts as safe.
const EDGE: f64 = 1e-9;

/// One threat's inflated disc seen from the evader.
#[derive(Debug, Clone, Copy)]
struct Disc {
    /// Direction `E -> P` (and `E -> C`).
    direction: f64,
    /// Half-width of the cone of headings that meet the inflated disc.
    half_width: f64,
    /// `|C - E|`, in units of the distance `d` to the pursuer.
    centre: f64,
    /// Inflated radius, in units of `d`.
    radius: f64,
    /// `d`.
    distance: f64,
}

impl Disc {
    /// The inflated disc of `threat`, `None` when the threat is not avoidable
    /// (`k >= 1`) or sits on the evader.
    fn of(threat: &Engagement, margin: f64) -> Result<Option<Self>, Error> {
        threat.check()?;
        if threat.evader_speed == 0.0 || threat.pursuer_speed >= threat.evader_speed {
            return Ok(None);
        }
        let Some(bearing) = threat.bearing()? else {
            return Ok(None);
        };
        let d = bearing.distance();
        let k = threat.pursuer_speed / threat.evader_speed;
        let q = (1.0 - k) * (1.0 + k);
        // In units of d, so that nothing overflows: 1 / q <= 1 / (1 - k) < 1e16.
        let centre = 1.0 / q;
        let radius = k / q + margin / d;
        let sine = k + margin * q / d;
        Ok(Some(Self {
            // beta is the direction P -> E; the pursuer is seen at beta + pi.
            direction: wrap_angle(bearing.beta + PI),
            half_width: if sine >= 1.0 {
                FRAC_PI_2
            } else {
                libm::asin(sine)
            },
            centre,
            radius,
            distance: d,
        }))
    }

    /// Whether the course along `heading`, over `reach`, enters the disc.
    fn blocks(&self, heading: f64, reach: f64) -> bool {
        let off = wrap_angle(heading - self.direction);
        if self.radius >= self.centre {
            // Inside: only headings away from the pursuer leave.
            return off.abs() < self.half_width;
        }
        if off.abs() >= self.half_width {
            return false;
        }
        let (sin, cos) = skfacl_lanes::sin_cos(off);
        let along = self.centre * cos;
        let across = self.centre * sin;
        let chord = (self.radius * self.radius - across * across)
            .max(0.0)
            .sqrt();
        along - chord < reach / self.distance
    }

    /// The length of the course along the edge `heading` to its tangent point,
    /// then straight to `goal` (`from` is the evader).
    fn detour(&self, heading: f64, from: Point2<f64>, goal: Point2<f64>) -> f64 {
        let tangent = if self.radius < self.centre {
            self.distance * ((self.centre - self.radius) * (self.centre + self.radius)).sqrt()
        } else {
            0.0
        };
        let point = from + heading_vector(heading) * tangent;
        tangent + skfacl_lanes::hypot(goal.x - point.x, goal.y - point.y)
    }

    /// How far outside the cone `heading` lies (negative inside).
    fn clearance(&self, heading: f64) -> f64 {
        wrap_angle(heading - self.direction).abs() - self.half_width
    }
}

impl ApolloniusEvasion {
    /// A law that keeps `margin` (a distance, `>= 0`) outside every Apollonius disc.
    ///
    /// # Errors
    /// [`Error::NonFinite`] or [`Error::Negative`] naming `"margin"`.
    pub fn new(margin: f64) -> Result<Self, Error> {
        check_finite_non_negative("margin", margin)?;
        Ok(Self {
            margin,
            deadline: None,
        })
    }

    /// The same law with a deadline: the time (s since the start) by which the
    /// evader must be at its goal. A detour is taken only when flying it (to the
    /// tangent point, then straight to the goal, at the evader's speed) still
    /// arrives by then; otherwise the margin is given up in steps.
    ///
    /// # Errors
    /// [`Error::NonFinite`] or [`Error::Negative`] naming `"deadline"`.
    pub fn with_deadline(mut self, deadline: f64) -> Result<Self, Error> {
        check_finite_non_negative("deadline", deadline)?;
        self.deadline = Some(deadline);
        Ok(self)
    }

    /// The margin kept outside the discs.
    #[must_use]
    pub fn margin(&self) -> f64 {
        self.margin
    }

    /// The deadline, if any.
    #[must_use]
    pub fn deadline(&self) -> Option<f64> {
        self.deadline
    }
}

impl Default for ApolloniusEvasion {
    /// A margin of 250, no deadline. Against the duel's knowledge-control pursuers
    /// (`docs/paper-mapping.md`) the miss grows with the margin until the detour
    /// no longer reaches the goal within the horizon: 250 is the largest margin
    /// tried that reaches it from every held-out start.
    fn default() -> Self {
        Self {
            margin: 250.0,
            deadline: None,
        }
    }
}

reads_context_law!(
    ApolloniusEvasion,
    base: |_law| PurePursuit,
    /// Goal seeking: with no threats to read, the law is [`PurePursuit`].
    ///
    /// # Errors
    /// As [`PurePursuit`].
    heading,
    /// # Errors
    /// [`Engagement::check`]'s errors for the own engagement or any threat;
    /// [`Error::Overflow`] when a difference of positions overflows;
    /// [`Error::Law`] for more than 16 threats.
    in_context: |law, engagement, context| law.evade(engagement, context),
);

impl ApolloniusEvasion {
    /// [`GuideLaw::heading_in_context`]: the goal course, or the safe tangent nearest
    /// to it.
    fn evade(
        &self,
        engagement: &Engagement,
        context: &Context<'_>,
    ) -> Result<(f64, Option<f64>), Error> {
        let (goal, line_of_sight) = PurePursuit.heading_and_line_of_sight(engagement)?;
        let threats = context.threats;
        // At most this many threats are read (no allocation per step); more are
        // an error rather than silently ignored.
        const MAX: usize = 16;
        if threats.len() > MAX {
            return Err(Error::law(
                "apollonius-evasion",
                format!("reads at most {MAX} threats, got {}", threats.len()),
            ));
        }
        let view = View {
            goal,
            from: engagement.pursuer,
            target: engagement.evader,
            reach: engagement.distance(),
            // Seconds the evader may still fly, at its own speed (the engagement's
            // pursuer is the evader itself).
            budget: match (self.deadline, context.time) {
                (Some(deadline), Some(time)) if engagement.pursuer_speed > 0.0 => {
                    (deadline - time) * engagement.pursuer_speed
                }
                _ => f64::INFINITY,
            },
        };
        let mut discs = [None; MAX];
        // The margin is given up in steps when it leaves no safe heading that
        // arrives in time: the largest of margin, 3/4, 1/2, 1/4 of it and 0.
        for (level, fraction) in MARGIN_STEPS.iter().enumerate() {
            for (slot, threat) in discs.iter_mut().zip(threats) {
                *slot = Disc::of(threat, self.margin * fraction)?;
            }
            let last = level + 1 == MARGIN_STEPS.len();
            if let Some(heading) = view.safest(&discs[..threats.len()], last) {
                return Ok((heading, line_of_sight));
            }
        }
        unreachable!("the last level always gives a heading")
    }
}

/// Fractions of the margin tried in turn.
const MARGIN_STEPS: [f64; 5] = [1.0, 0.75, 0.5, 0.25, 0.0];

/// The evader's situation: its goal course, where it is, its goal, the distance to
/// it and the distance it may still fly.
struct View {
    goal: f64,
    from: Point2<f64>,
    target: Point2<f64>,
    reach: f64,
    budget: f64,
}

impl View {
    /// The safe heading that arrives in time closest to the goal course, among the
    /// goal course and the cone edges. When none is: on the `last` level, the
    /// safe one closest to the goal course whatever the time, else the candidate
    /// deepest outside the cones containing it; `None` on the other levels.
    fn safest(&self, discs: &[Option<Disc>], last: bool) -> Option<f64> {
        let safe = |heading: f64| {
            discs
                .iter()
                .flatten()
                .all(|d| !d.blocks(heading, self.reach))
        };
        if safe(self.goal) {
            return Some(self.goal);
        }
        let edges = discs.iter().flatten().flat_map(|d| {
            [
                (d, wrap_angle(d.direction - d.half_width - EDGE)),
                (d, wrap_angle(d.direction + d.half_width + EDGE)),
            ]
        });
        let off_goal = |heading: f64| wrap_angle(heading - self.goal).abs();
        let mut best: Option<f64> = None;
        let mut in_time: Option<f64> = None;
        for (disc, heading) in edges.clone().filter(|&(_, h)| safe(h)) {
            if best.is_none_or(|b| off_goal(heading) < off_goal(b)) {
                best = Some(heading);
            }
            let arrives = disc.detour(heading, self.from, self.target) <= self.budget;
            if arrives && in_time.is_none_or(|b| off_goal(heading) < off_goal(b)) {
                in_time = Some(heading);
            }
        }
        if in_time.is_some() || !last {
            return in_time;
        }
        if best.is_some() {
            return best;
        }
        let depth = |heading: f64| {
            discs
                .iter()
                .flatten()
                .map(|d| d.clearance(heading))
                .fold(f64::INFINITY, f64::min)
        };
        let mut fallback = self.goal;
        for (_, heading) in edges {
            if depth(heading) > depth(fallback) {
                fallback = heading;
            }
        }
        Some(fallback)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::PurePursuit;

    fn own(goal: (f64, f64)) -> Engagement {
        Engagement {
            pursuer: Point2::new(0.0, 0.0),
            pursuer_heading: 0.0,
            evader: Point2::new(goal.0, goal.1),
            evader_heading: 0.0,
            pursuer_speed: 50.0,
            evader_speed: 0.0,
            dt: 1.0,
        }
    }

    fn threat(at: (f64, f64), speed: f64) -> Engagement {
        Engagement {
            pursuer: Point2::new(at.0, at.1),
            pursuer_heading: 0.0,
            evader: Point2::new(0.0, 0.0),
            evader_heading: 0.0,
            pursuer_speed: speed,
            evader_speed: 50.0,
            dt: 1.0,
        }
    }

    /// The heading `law` commands for the evader of `e` among `threats` (no time).
    fn heading_among(law: &ApolloniusEvasion, e: &Engagement, threats: &[Engagement]) -> f64 {
        law.heading_in_context(e, &Context::new(threats, None))
            .unwrap()
            .0
    }

    /// The heading of a law with `margin` for an evader flying to `goal` with one
    /// pursuer at `at` (speed 30, slower than the evader's 50).
    fn one_threat(goal: (f64, f64), at: (f64, f64), margin: f64) -> f64 {
        let law = ApolloniusEvasion::new(margin).unwrap();
        heading_among(&law, &own(goal), &[threat(at, 30.0)])
    }

    #[test]
    fn a_free_course_is_goal_seeking() {
        let law = ApolloniusEvasion::new(200.0).unwrap();
        let e = own((1000.0, 0.0));
        // A pursuer behind, and one far to the side.
        let threats = [threat((-500.0, 0.0), 30.0), threat((0.0, 3000.0), 30.0)];
        let got = law
            .heading_in_context(&e, &Context::new(&threats, None))
            .unwrap();
        assert_eq!(got, PurePursuit.heading_and_line_of_sight(&e).unwrap());
    }

    #[test]
    fn a_blocked_course_turns_to_the_nearest_tangent() {
        let heading = one_threat((2000.0, 0.0), (800.0, 100.0), 0.0);
        // The cone of eq. 17 about the direction to the pursuer, edge on the goal side.
        let direction = libm::atan2(100.0, 800.0);
        let expected = direction - libm::asin(0.6) - EDGE;
        assert!(
            (heading - expected).abs() < 1e-12,
            "{heading} vs {expected}"
        );
        // A margin widens the turn.
        assert!(one_threat((2000.0, 0.0), (800.0, 100.0), 300.0) < heading);
    }

    #[test]
    fn a_disc_beyond_the_goal_does_not_block() {
        assert_eq!(one_threat((300.0, 0.0), (2000.0, 0.0), 0.0), 0.0);
    }

    #[test]
    fn inside_a_disc_it_leaves_it() {
        let heading = one_threat((2000.0, 0.0), (50.0, 0.0), 500.0);
        assert!(heading.abs() >= FRAC_PI_2, "{heading}");
    }

    #[test]
    fn faster_threats_are_ignored_and_bad_input_is_an_error() {
        let e = own((2000.0, 0.0));
        let law = ApolloniusEvasion::default();
        let fast = threat((800.0, 0.0), 60.0);
        assert_eq!(heading_among(&law, &e, &[fast]), 0.0);
        let mut bad = threat((800.0, 0.0), 30.0);
        bad.pursuer.x = f64::NAN;
        assert!(matches!(
            law.heading_in_context(&e, &Context::new(&[bad], None)),
            Err(Error::NonFinite {
                field: "pursuer.x",
                ..
            })
        ));
        assert!(ApolloniusEvasion::new(-1.0).is_err());
        assert!(ApolloniusEvasion::new(f64::INFINITY).is_err());
        let many = vec![threat((800.0, 0.0), 30.0); 17];
        assert!(matches!(
            law.heading_in_context(&e, &Context::new(&many, None)),
            Err(Error::Law { .. })
        ));
    }
}
