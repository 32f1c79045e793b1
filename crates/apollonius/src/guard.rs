//! A pursuer's guide law against an evader with a goal: intercept the evader's
//! course to its goal, or wait at the goal when that course cannot be intercepted.

use crate::apollonius::Apollonius;
use crate::law::{GuideLaw, PurePursuit, reads_context_law};
use crate::{Engagement, Error};

/// Goal guarding: the Apollonius law (eq. 24) aimed at the evader's *goal course*
/// instead of its current heading.
///
/// The law reads one threat ([`GuideLaw::heading_in_context`]): the evader's own
/// engagement with its goal (the evader as the `pursuer` of that engagement, the
/// goal as its `evader`). An evader that must reach its goal can detour, but its
/// goal course is where it has to go; the law flies the Apollonius intercept of the
/// evader flying that course from where it is now. When no intercept lies before the
/// goal (the evader would get there first), it heads for the goal itself, where the
/// evader must come.
///
/// Without a threat (no goal) it is the Apollonius law, bit for bit. The line of
/// sight it reports is the one to the evader, as the Apollonius law's.
///
/// ```
/// use skfacl_apollonius::{Apollonius, Context, Engagement, GoalGuard, GuideLaw, Point2};
///
/// let pursuer = Engagement {
///     pursuer: Point2::new(1000.0, 500.0),
///     pursuer_heading: 0.0,
///     evader: Point2::new(0.0, 0.0),
///     evader_heading: 1.0, // detouring, away from its goal
///     pursuer_speed: 45.0,
///     evader_speed: 50.0,
///     dt: 1.0,
/// };
/// let goal_course = Engagement {
///     pursuer: Point2::new(0.0, 0.0), // the evader ...
///     pursuer_heading: 1.0,
///     evader: Point2::new(3000.0, 0.0), // ... and its goal
///     evader_heading: 0.0,
///     pursuer_speed: 50.0,
///     evader_speed: 0.0,
///     dt: 1.0,
/// };
/// let law = GoalGuard::default();
/// let (heading, _) = law.heading_in_context(&pursuer, &Context::new(&[goal_course], None))?;
/// let mut on_course = pursuer;
/// on_course.evader_heading = 0.0;
/// assert_eq!(heading, Apollonius::default().heading(&on_course)?);
/// # Ok::<(), skfacl_apollonius::Error>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct GoalGuard {
    /// The intercept law.
    pub apollonius: Apollonius,
}

reads_context_law!(
    GoalGuard,
    base: |law| law.apollonius,
    /// The Apollonius law (no goal to read).
    ///
    /// # Errors
    /// As [`Apollonius`].
    heading,
    /// # Errors
    /// [`Engagement::check`]'s errors for either engagement; the Apollonius law's.
    in_context: |law, engagement, context| law.guard_goal(engagement, context.threats.first()),
);

impl GoalGuard {
    /// [`GuideLaw::heading_in_context`] with the evader's `goal` course (the first
    /// threat): the intercept of that course, or the goal.
    fn guard_goal(
        &self,
        engagement: &Engagement,
        goal: Option<&Engagement>,
    ) -> Result<(f64, Option<f64>), Error> {
        let Some(goal) = goal else {
            return self.apollonius.heading_and_line_of_sight(engagement);
        };
        goal.check()?;
        let Some(course) = goal.bearing()? else {
            // The evader is on its goal.
            return self.apollonius.heading_and_line_of_sight(engagement);
        };
        let mut on_course = *engagement;
        on_course.evader_heading = course.beta;
        let before_goal = on_course
            .intercept()?
            .is_some_and(|hit| hit.time * engagement.evader_speed <= course.distance());
        if before_goal {
            return self.apollonius.heading_and_line_of_sight(&on_course);
        }
        let to_goal = Engagement {
            evader: goal.evader,
            evader_heading: 0.0,
            evader_speed: 0.0,
            ..*engagement
        };
        let heading = PurePursuit.heading(&to_goal)?;
        let line_of_sight = PurePursuit.heading_and_line_of_sight(engagement)?.1;
        Ok((heading, line_of_sight))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::law::Context;
    use nalgebra::Point2;

    fn pursuer(at: (f64, f64)) -> Engagement {
        Engagement {
            pursuer: Point2::new(at.0, at.1),
            pursuer_heading: 0.0,
            evader: Point2::new(0.0, 0.0),
            evader_heading: 2.0,
            pursuer_speed: 30.0,
            evader_speed: 50.0,
            dt: 1.0,
        }
    }

    fn goal_course(goal: (f64, f64)) -> Engagement {
        Engagement {
            pursuer: Point2::new(0.0, 0.0),
            pursuer_heading: 2.0,
            evader: Point2::new(goal.0, goal.1),
            evader_heading: 0.0,
            pursuer_speed: 50.0,
            evader_speed: 0.0,
            dt: 1.0,
        }
    }

    #[test]
    fn without_a_goal_it_is_the_apollonius_law() {
        let e = pursuer((800.0, 300.0));
        let law = GoalGuard::default();
        assert_eq!(
            law.heading_in_context(&e, &Context::default()).unwrap(),
            Apollonius::default().heading_and_line_of_sight(&e).unwrap()
        );
    }

    #[test]
    fn it_intercepts_the_goal_course_or_waits_at_the_goal() {
        let law = GoalGuard::default();
        // Beside the course, near enough: the intercept of the goal course.
        let e = pursuer((1500.0, 200.0));
        let (heading, sight) = law
            .heading_in_context(&e, &Context::new(&[goal_course((3000.0, 0.0))], None))
            .unwrap();
        let mut on_course = e;
        on_course.evader_heading = 0.0;
        let expected = Apollonius::default()
            .heading_and_line_of_sight(&on_course)
            .unwrap();
        assert_eq!((heading, sight), expected);
        // Far behind the evader: it cannot cut the course before the goal, and
        // heads for the goal.
        let e = pursuer((-2000.0, 0.0));
        let goal = (3000.0, 400.0);
        let (heading, _) = law
            .heading_in_context(&e, &Context::new(&[goal_course(goal)], None))
            .unwrap();
        let expected = libm::atan2(goal.1, goal.0 + 2000.0);
        assert!(
            (heading - expected).abs() < 1e-12,
            "{heading} vs {expected}"
        );
        let mut bad = goal_course(goal);
        bad.evader.y = f64::INFINITY;
        assert!(
            law.heading_in_context(&e, &Context::new(&[bad], None))
                .is_err()
        );
    }
}
