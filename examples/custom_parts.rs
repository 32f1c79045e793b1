//! Every part a user can bring, composed and trained with `sk_facl::train`.
//!
//! Nothing here is the pursuit game of the paper: a boat intercepts a buoy that
//! drifts around a whirlpool (a circle, so straight-line guidance is wrong), with
//! - its own [`Environment`] (`Whirlpool`) and metrics (`Closest`, via [`Misses`]);
//! - its own [`GuideLaw`] (`LeadPursuit`: aim where the buoy will be in `lead` s);
//! - its own [`Learner`] (`LinearActorCritic`: a linear actor and critic with
//!   Gaussian exploration, instead of the fuzzy one);
//! - its own [`FeatureMap`] (`RangeAndBearing`) and [`Reward`] (`Closing`).
//!
//! It trains for a few hundred episodes and compares the greedy miss of the guide
//! alone with that of guide + learned correction.
//!
//! Run with `cargo run --release --example custom_parts`.

use rand::RngCore;
use skfacl::apollonius::{Engagement, Error as GuideError, GuideLaw};
use skfacl::facl::{Action, Learner, StandardNormal, Transition};
use skfacl::game::{Environment, Misses, Point2, Step, Vector2};
use skfacl::sk::{Engagements, FeatureMap, Mode, Reward, SkFacl, TrainConfig, evaluate, train};
use std::f64::consts::PI;

// ---------------------------------------------------------------------------------
// The environment: one boat, one buoy on a circle.

/// What the boat sees: its own pose and the buoy's.
#[derive(Debug, Clone, Default)]
struct View {
    boat: Point2<f64>,
    boat_heading: f64,
    buoy: Point2<f64>,
    buoy_heading: f64,
    distance: f64,
}

/// The episode's closest approach (what the learning curve records).
#[derive(Debug, Clone, Default)]
struct Closest {
    distance: f64,
}

impl Misses for Closest {
    fn num_agents(&self) -> usize {
        1
    }
    fn miss(&self, agent: usize) -> Option<f64> {
        (agent == 0).then_some(self.distance)
    }
}

/// Why a step was refused.
#[derive(Debug, thiserror::Error)]
enum WhirlpoolError {
    #[error("expected 1 action (the boat's heading), got {0}")]
    ActionCount(usize),
    #[error("heading {0} is not finite")]
    Heading(f64),
    #[error("the episode has ended; reset first")]
    Ended,
}

/// A buoy circles a whirlpool of radius 300 at 3 m/s; the boat (4 m/s) starts 600 m
/// away. The episode ends at 5 m (caught) or after 300 s.
#[derive(Debug)]
struct Whirlpool {
    t: f64,
    view: View,
    closest: Closest,
    ended: bool,
}

const DT: f64 = 1.0;
const RADIUS: f64 = 300.0;
const BUOY_SPEED: f64 = 3.0;
const BOAT_SPEED: f64 = 4.0;
const HORIZON: f64 = 300.0;

impl Whirlpool {
    fn new() -> Self {
        Self {
            t: 0.0,
            view: View::default(),
            closest: Closest::default(),
            ended: true,
        }
    }

    fn place_buoy(&mut self) {
        let angle = BUOY_SPEED / RADIUS * self.t;
        self.view.buoy = Point2::new(RADIUS * angle.cos(), RADIUS * angle.sin());
        self.view.buoy_heading = angle + PI / 2.0;
        self.view.distance = (self.view.buoy - self.view.boat).norm();
        self.closest.distance = self.closest.distance.min(self.view.distance);
    }
}

impl Environment for Whirlpool {
    type Observation = View;
    type Metrics = Closest;
    type Error = WhirlpoolError;

    fn num_actions(&self) -> usize {
        1
    }

    fn reset(&mut self, seed: u64) -> Result<&View, WhirlpoolError> {
        // The start is fixed; the seed would draw a random one.
        let _ = seed;
        self.t = 0.0;
        self.ended = false;
        self.view.boat = Point2::new(-300.0, 0.0);
        self.view.boat_heading = 0.0;
        self.closest.distance = f64::INFINITY;
        self.place_buoy();
        Ok(&self.view)
    }

    fn step(&mut self, actions: &[f64]) -> Result<Step<'_, View>, WhirlpoolError> {
        if self.ended {
            return Err(WhirlpoolError::Ended);
        }
        let &[heading] = actions else {
            return Err(WhirlpoolError::ActionCount(actions.len()));
        };
        if !heading.is_finite() {
            return Err(WhirlpoolError::Heading(heading));
        }
        self.view.boat += Vector2::new(heading.cos(), heading.sin()) * BOAT_SPEED * DT;
        self.view.boat_heading = heading;
        self.t += DT;
        self.place_buoy();
        let terminated = self.view.distance < 5.0;
        let truncated = !terminated && self.t >= HORIZON;
        self.ended = terminated || truncated;
        Ok(Step {
            observation: &self.view,
            terminated,
            truncated,
        })
    }

    fn metrics(&self) -> &Closest {
        &self.closest
    }
}

/// What a guide law needs: the boat's engagement with the buoy.
impl Engagements for View {
    fn num_agents(&self) -> usize {
        1
    }
    fn engagement(&self, _agent: usize) -> Engagement {
        Engagement {
            pursuer: self.boat,
            pursuer_heading: self.boat_heading,
            evader: self.buoy,
            evader_heading: self.buoy_heading,
            pursuer_speed: BOAT_SPEED,
            evader_speed: BUOY_SPEED,
            dt: DT,
        }
    }
}

// ---------------------------------------------------------------------------------
// The guide law: lead pursuit, a straight-line prediction (wrong on a circle).

#[derive(Debug, Clone, Copy)]
struct LeadPursuit {
    /// How far ahead to aim (s).
    lead: f64,
}

impl GuideLaw for LeadPursuit {
    fn heading(&self, e: &Engagement) -> Result<f64, GuideError> {
        let ahead = e.evader
            + Vector2::new(e.evader_heading.cos(), e.evader_heading.sin())
                * e.evader_speed
                * self.lead;
        let d = ahead - e.pursuer;
        if d.norm() == 0.0 {
            return Err(GuideError::law("lead pursuit", "aim point on the boat"));
        }
        Ok(d.y.atan2(d.x))
    }
}

// ---------------------------------------------------------------------------------
// The learner: linear actor and critic, `a = w.s`, `V = v.s + c`, TD(0).

#[derive(Debug, Clone)]
struct LinearActorCritic {
    actor: Vec<f64>,
    critic: Vec<f64>,
    bias: f64,
    alpha: f64,
    beta: f64,
    gamma: f64,
    sigma: f64,
    max_correction: f64,
}

#[derive(Debug, thiserror::Error)]
enum LinearError {
    #[error("state has {got} entries, the learner has {expected}")]
    Dimension { expected: usize, got: usize },
    #[error("the critic diverged (TD error {0})")]
    Diverged(f64),
}

impl LinearActorCritic {
    fn new(dim: usize) -> Self {
        Self {
            actor: vec![0.0; dim],
            critic: vec![0.0; dim],
            bias: 0.0,
            alpha: 0.02,
            beta: 0.002,
            gamma: 0.95,
            sigma: 0.3,
            max_correction: 1.0,
        }
    }

    fn value(&self, s: &[f64]) -> f64 {
        self.bias + self.critic.iter().zip(s).map(|(v, x)| v * x).sum::<f64>()
    }
}

impl Learner for LinearActorCritic {
    type Error = LinearError;

    fn act(&mut self, state: &[f64], rng: &mut dyn RngCore) -> Result<Action, LinearError> {
        if state.len() != self.actor.len() {
            return Err(LinearError::Dimension {
                expected: self.actor.len(),
                got: state.len(),
            });
        }
        let greedy: f64 = self.actor.iter().zip(state).map(|(w, x)| w * x).sum();
        let greedy = greedy.clamp(-self.max_correction, self.max_correction);
        let noise: f64 = rand_distr::Distribution::sample(&StandardNormal, rng);
        Ok(Action {
            greedy,
            explored: greedy + self.sigma * noise,
        })
    }

    fn learn(&mut self, t: &Transition<'_>) -> Result<f64, LinearError> {
        let next = if t.terminal {
            0.0
        } else {
            self.value(t.next_state)
        };
        let delta = t.reward + self.gamma * next - self.value(t.state);
        if !delta.is_finite() {
            return Err(LinearError::Diverged(delta));
        }
        let exploration = t.action.exploration();
        for ((w, v), x) in self.actor.iter_mut().zip(&mut self.critic).zip(t.state) {
            *w += self.beta * delta * exploration * x;
            *v += self.alpha * delta * x;
        }
        self.bias += self.alpha * delta;
        Ok(delta)
    }
}

// ---------------------------------------------------------------------------------
// Features and reward.

/// `[range / 300, bearing of the buoy relative to the boat's heading / pi, 1]`.
#[derive(Debug, Clone, Copy)]
struct RangeAndBearing;

impl FeatureMap<View> for RangeAndBearing {
    fn dim(&self) -> usize {
        3
    }
    fn reset(&mut self, _obs: &View, _agent: usize) {}
    fn features(&mut self, obs: &View, _agent: usize, out: &mut [f64]) {
        let d = obs.buoy - obs.boat;
        let bearing = d.y.atan2(d.x) - obs.boat_heading;
        let bearing = (bearing + PI).rem_euclid(2.0 * PI) - PI;
        out.copy_from_slice(&[obs.distance / 300.0, bearing / PI, 1.0]);
    }
}

/// Metres closed in the step, and 50 for catching the buoy.
#[derive(Debug, Clone, Copy, Default)]
struct Closing {
    last: f64,
}

impl Reward<View> for Closing {
    fn start_episode(&mut self, obs: &View, _agent: usize) {
        self.last = obs.distance;
    }
    fn reward(&mut self, obs: &View, _agent: usize, done: bool) -> f64 {
        let closed = self.last - obs.distance;
        self.last = obs.distance;
        let caught = if done && obs.distance < 5.0 {
            50.0
        } else {
            0.0
        };
        closed + caught
    }
}

// ---------------------------------------------------------------------------------

/// The boat: one fresh learner on the range-and-bearing features, rewarded for
/// closing in, flying `guide`; `seed` seeds its exploration.
fn boat(
    guide: LeadPursuit,
    seed: u64,
) -> Result<SkFacl<LeadPursuit, LinearActorCritic, RangeAndBearing, Closing>, skfacl::sk::Error> {
    SkFacl::try_new(
        guide,
        vec![LinearActorCritic::new(3)],
        RangeAndBearing,
        Closing::default(),
        seed,
    )
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let guide = LeadPursuit { lead: 20.0 };
    let mut env = Whirlpool::new();

    // The guide alone: a learner whose correction is zero (`sigma = 0`, `w = 0`,
    // `beta = 0`), evaluated greedily.
    let mut guide_only = boat(guide, 1)?;
    let alone = evaluate(&mut guide_only, &mut env, 0, Mode::Greedy)?;

    // Guide + learned correction, trained with the library's trainer.
    let mut agent = boat(guide, 7)?;
    let config = TrainConfig {
        episodes: 400,
        eval_every: Some(100),
        ..TrainConfig::default()
    };
    let report = train(&mut agent, &mut env, &config, |_| {})?;
    let learned = evaluate(&mut agent, &mut env, 0, Mode::Greedy)?;

    println!("Custom environment, guide law, learner, features and reward");
    println!("(a boat intercepting a buoy that circles a whirlpool)\n");
    println!(
        "guide alone (lead pursuit, greedy): closest approach {:.1} m",
        alone.distance
    );
    println!(
        "training: {} episodes, {} steps",
        config.episodes, report.steps
    );
    for e in &report.evaluations {
        println!(
            "  after {:>3} episodes: greedy closest approach {:.1} m",
            e.episode, e.metrics.distance
        );
    }
    let curve = &report.curve.miss[0];
    let mean = |xs: &[f64]| xs.iter().sum::<f64>() / xs.len() as f64;
    println!(
        "training episodes (with exploration): mean closest approach {:.1} m over the first 50, {:.1} m over the last 50",
        mean(&curve[..50]),
        mean(&curve[curve.len() - 50..])
    );
    println!(
        "guide + learned correction (greedy): closest approach {:.1} m",
        learned.distance
    );
    let w = &agent.learner(0).expect("one learner").actor;
    println!(
        "learned actor weights (range, bearing, bias): [{:.3}, {:.3}, {:.3}]",
        w[0], w[1], w[2]
    );
    Ok(())
}
