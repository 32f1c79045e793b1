//! Guide laws as a runtime choice, and the engagement a pursuer believes in.

use skfacl_apollonius::{
    Apollonius, ApolloniusEvasion, Context, Engagement, Error as GuideError, Fixed, GoalGuard,
    GuideLaw, ParallelNavigation, ProportionalNavigation, PurePursuit, heading_vector,
};
use skfacl_pursuit_game::Observation;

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
        None => e.position + heading_vector(e.heading) * (e.speed * obs.dt),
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

/// The threats a controlled evader sees, for guide laws that read them
/// ([`GuideLaw::heading_in_context`]): one engagement per pursuer, that pursuer
/// chasing the evader, with the speeds the evader believes. The evader observes
/// every agent's motion, so it believes the true speeds: each pursuer's
/// [`true_speed`](skfacl_pursuit_game::PursuerObservation::true_speed) and its own.
/// Written into `out` (cleared first; no allocation once it has grown).
#[inline]
pub fn evader_threats(obs: &Observation, out: &mut Vec<Engagement>) {
    out.clear();
    let e = &obs.evader;
    out.extend(obs.pursuers.iter().map(|p| Engagement {
        pursuer: p.position,
        pursuer_heading: p.heading,
        evader: e.position,
        evader_heading: e.heading,
        pursuer_speed: p.true_speed,
        evader_speed: e.speed,
        dt: obs.dt,
    }));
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

    /// The other engagements agent `agent` sees (its threats), into `out`, for guide
    /// laws that read them ([`GuideLaw::reads_context`]); called only for such laws.
    /// The default has none (it clears `out`).
    fn threats(&self, agent: usize, out: &mut Vec<Engagement>) {
        let _ = agent;
        out.clear();
    }

    /// The time of the observation (s since the start), if the environment has
    /// one; read with the threats. The default is `None`.
    fn time(&self) -> Option<f64> {
        None
    }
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

    fn time(&self) -> Option<f64> {
        Some(self.time)
    }

    /// The evader (agent `n`) sees every pursuer ([`evader_threats`]); a pursuer
    /// sees the evader's course to its goal ([`evader_engagement`]), when the game
    /// has a goal, and nothing otherwise.
    #[inline]
    fn threats(&self, agent: usize, out: &mut Vec<Engagement>) {
        if agent < self.pursuers.len() {
            out.clear();
            if self.goal.is_some() {
                out.push(evader_engagement(self));
            }
        } else {
            evader_threats(self, out);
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
    /// An evader's law: to the goal, out of the pursuers' Apollonius discs (it reads
    /// the threats of [`Engagements::threats`]).
    Evasion(ApolloniusEvasion),
    /// A pursuers' law against an evader with a goal: the Apollonius intercept of
    /// its goal course (it reads the evader's goal engagement as the threat).
    GoalGuard(GoalGuard),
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
            Guide::Evasion(_) => "evasion",
            Guide::GoalGuard(_) => "goal-guard",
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
            Guide::Evasion(g) => g.heading(e),
            Guide::GoalGuard(g) => g.heading(e),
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
            Guide::Evasion(g) => g.heading_and_line_of_sight(e),
            Guide::GoalGuard(g) => g.heading_and_line_of_sight(e),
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
            Guide::Evasion(g) => g.headings_and_lines_of_sight(engagements, out),
            Guide::GoalGuard(g) => g.headings_and_lines_of_sight(engagements, out),
        }
    }

    #[inline]
    fn reads_context(&self) -> bool {
        matches!(self, Guide::Evasion(_) | Guide::GoalGuard(_))
    }

    #[inline]
    fn heading_in_context(
        &self,
        engagement: &Engagement,
        context: &Context<'_>,
    ) -> Result<(f64, Option<f64>), GuideError> {
        match self {
            Guide::Evasion(g) => g.heading_in_context(engagement, context),
            Guide::GoalGuard(g) => g.heading_in_context(engagement, context),
            other => other.heading_and_line_of_sight(engagement),
        }
    }
}

#[cfg(test)]
#[allow(clippy::float_cmp)] // the agent's heading is the law's, bit for bit
mod tests {
    use super::*;
    use crate::{EvaderLearningConfig, LearningConfig, Method, Mode};
    use skfacl_pursuit_game::{BehaviourSpec, Environment, PursuitGame, Scenario};

    #[test]
    fn laws_that_read_the_context_get_the_threats_and_the_time() {
        let duel = Scenario::duel().with_evader_behaviour(BehaviourSpec::Controlled);
        let mut game = PursuitGame::new(duel).unwrap();
        let obs = game.reset(0).unwrap().clone();
        let law = ApolloniusEvasion::new(400.0).unwrap();
        let mut evader = EvaderLearningConfig::evader_default()
            .build(Method::KnowledgeControl, Guide::Evasion(law), 1, 0)
            .unwrap()
            .with_first_agent(2);
        evader.begin_episode(&obs, 0, Mode::Greedy).unwrap();
        let mut threats = Vec::new();
        obs.threats(2, &mut threats);
        assert_eq!(threats.len(), 2);
        assert_eq!(threats[1].pursuer_speed, obs.pursuers[1].true_speed);
        let (expected, _) = law
            .heading_in_context(
                &evader_engagement(&obs),
                &Context::new(&threats, Some(obs.time)),
            )
            .unwrap();
        assert_eq!(evader.headings(), [expected]);
        // The evasion law turns off the goal course here (a pursuer is on it).
        assert_ne!(
            expected,
            PurePursuit.heading(&evader_engagement(&obs)).unwrap()
        );

        // A pursuer sees the evader's goal course.
        let guard = GoalGuard::default();
        let mut pursuers = LearningConfig::project_default()
            .build(Method::KnowledgeControl, Guide::GoalGuard(guard), 2, 0)
            .unwrap();
        pursuers.begin_episode(&obs, 0, Mode::Greedy).unwrap();
        obs.threats(0, &mut threats);
        assert_eq!(threats, [evader_engagement(&obs)]);
        for (i, heading) in pursuers.headings().iter().enumerate() {
            let (expected, _) = guard
                .heading_in_context(&engagement(&obs, i), &Context::new(&threats, None))
                .unwrap();
            assert_eq!(*heading, expected);
        }
    }
}
