//! Guide laws as a runtime choice, and the engagement a pursuer believes in.

use skfacl_apollonius::{
    Apollonius, Engagement, Error as GuideError, Fixed, GuideLaw, ParallelNavigation,
    ProportionalNavigation, PurePursuit,
};
use skfacl_pursuit_game::{Observation, Vector2};

/// The engagement as pursuer `pursuer` believes it: true positions and headings (the
/// paper's assumption 1: positions are known), believed speeds (the model error).
#[inline]
pub fn engagement(obs: &Observation, pursuer: usize) -> Engagement {
    let p = &obs.pursuers[pursuer];
    Engagement {
        pursuer: p.position,
        pursuer_heading: p.heading,
        evader: obs.evader.position,
        evader_heading: obs.evader.heading,
        pursuer_speed: p.believed_speed,
        evader_speed: p.believed_evader_speed,
        dt: obs.dt,
    }
}

/// The engagement of a controlled evader: itself as the one that steers (`pursuer`
/// fields: its position, heading and true speed) and its goal as the target
/// (`evader` fields), a point at rest (speed 0, heading 0). Every pursuit law then
/// seeks the goal: [`PurePursuit`] heads straight for it, and so does
/// [`Apollonius`], for which a target at rest is inside the capture cone.
///
/// Without a goal the target is the point one step ahead on the evader's course, so
/// that the guide flies straight on.
#[inline]
pub fn evader_engagement(obs: &Observation) -> Engagement {
    let e = &obs.evader;
    let target = match &obs.goal {
        Some(goal) => goal.position,
        None => {
            let (sin, cos) = libm::sincos(e.heading);
            e.position + Vector2::new(cos, sin) * (e.speed * obs.dt)
        }
    };
    Engagement {
        pursuer: e.position,
        pursuer_heading: e.heading,
        evader: target,
        evader_heading: 0.0,
        pursuer_speed: e.speed,
        evader_speed: 0.0,
        dt: obs.dt,
    }
}

/// An observation from which each agent's [`Engagement`] can be read: what
/// [`SkFacl`](crate::SkFacl) needs of an environment's observation to run a guide
/// law for every agent it controls.
///
/// The pursuit game's [`Observation`] implements it: agent `i < n` is pursuer `i`,
/// with its believed speeds ([`engagement`]); when the evader is controlled it is
/// agent `n`, with its goal as the target ([`evader_engagement`]). A user's
/// environment implements it for its own observation type to be trained with
/// [`train`](crate::train).
pub trait Engagements {
    /// Number of agents the observation describes.
    fn num_agents(&self) -> usize;
    /// Agent `agent`'s engagement as it believes it (`agent < num_agents()`).
    fn engagement(&self, agent: usize) -> Engagement;
}

impl Engagements for Observation {
    fn num_agents(&self) -> usize {
        self.pursuers.len() + usize::from(self.evader_controlled)
    }

    #[inline]
    fn engagement(&self, agent: usize) -> Engagement {
        if agent < self.pursuers.len() {
            engagement(self, agent)
        } else {
            evader_engagement(self)
        }
    }
}

/// Every built-in guide law, chosen at run time (from a configuration file or the
/// command line). Any other [`GuideLaw`] composes with [`SkFacl`](crate::SkFacl)
/// directly.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Guide {
    /// The Apollonius-circle law, eq. (24): the paper's knowledge controller.
    Apollonius(Apollonius),
    /// Head at the evader's current position (the line-of-sight base of pure FACL).
    PurePursuit,
    /// Constant-bearing collision course.
    Parallel,
    /// Proportional navigation with the given law.
    Proportional(ProportionalNavigation),
    /// A constant heading (`Fixed::zero()`: the absolute base of pure FACL).
    Fixed(Fixed),
}

impl Default for Guide {
    fn default() -> Self {
        Guide::Apollonius(Apollonius::default())
    }
}

impl Guide {
    /// Short name, as used on the command line.
    pub fn name(&self) -> &'static str {
        match self {
            Guide::Apollonius(_) => "apollonius",
            Guide::PurePursuit => "pure-pursuit",
            Guide::Parallel => "parallel",
            Guide::Proportional(_) => "pn",
            Guide::Fixed(_) => "zero",
        }
    }
}

impl GuideLaw for Guide {
    #[inline]
    fn heading(&self, e: &Engagement) -> Result<f64, GuideError> {
        match self {
            Guide::Apollonius(g) => g.heading(e),
            Guide::PurePursuit => PurePursuit.heading(e),
            Guide::Parallel => ParallelNavigation.heading(e),
            Guide::Proportional(g) => g.heading(e),
            Guide::Fixed(g) => g.heading(e),
        }
    }

    #[inline]
    fn heading_and_line_of_sight(&self, e: &Engagement) -> Result<(f64, Option<f64>), GuideError> {
        match self {
            Guide::Apollonius(g) => g.heading_and_line_of_sight(e),
            Guide::PurePursuit => PurePursuit.heading_and_line_of_sight(e),
            Guide::Parallel => ParallelNavigation.heading_and_line_of_sight(e),
            Guide::Proportional(g) => g.heading_and_line_of_sight(e),
            Guide::Fixed(g) => g.heading_and_line_of_sight(e),
        }
    }

    #[inline]
    fn headings_and_lines_of_sight(
        &self,
        engagements: &[Engagement],
        out: &mut [(f64, Option<f64>)],
    ) -> Result<(), (usize, GuideError)> {
        match self {
            Guide::Apollonius(g) => g.headings_and_lines_of_sight(engagements, out),
            Guide::PurePursuit => PurePursuit.headings_and_lines_of_sight(engagements, out),
            Guide::Parallel => ParallelNavigation.headings_and_lines_of_sight(engagements, out),
            Guide::Proportional(g) => g.headings_and_lines_of_sight(engagements, out),
            Guide::Fixed(g) => g.headings_and_lines_of_sight(engagements, out),
        }
    }
}
