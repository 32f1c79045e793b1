//! One recorded episode as the viewer sees it: per agent, positions and headings at
//! every step instant and, where known, the pursuers' per-step values and the
//! scenario's capture distance, goal and speeds.

use serde::{Deserialize, Serialize};
use skfacl_pursuit_game::{Trajectory, ValidScenario, Vector2, closest_approach};

/// Positions and headings of one agent at every step instant.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct Track {
    /// `x` at each instant.
    pub x: Vec<f64>,
    /// `y` at each instant.
    pub y: Vec<f64>,
    /// Heading (rad) flown over the step that ended at each instant (the start
    /// heading at `t = 0`).
    pub heading: Vec<f64>,
    /// The speed the agent moves at, if known (otherwise the viewer estimates it
    /// from the recorded displacements).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub speed: Option<f64>,
}

/// A pursuer's track and, when the episode was recorded with them, its per-step
/// values, one per step: entry `j` belongs to the step from instant `j` to `j + 1`.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct PursuerTrack {
    /// Positions and headings.
    #[serde(flatten)]
    pub track: Track,
    /// The guide's heading for the step (rad): what knowledge control alone flies.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub guide_heading: Option<Vec<f64>>,
    /// The learned correction added to the guide's heading (rad, wrapped).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub correction: Option<Vec<f64>>,
    /// The reward of the step (the learner's reward function, evaluated for the
    /// greedy episode; nothing is learned from it).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub reward: Option<Vec<f64>>,
}

/// The evader's goal disc.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct GoalDisc {
    /// Centre `x`.
    pub x: f64,
    /// Centre `y`.
    pub y: f64,
    /// Radius.
    pub radius: f64,
}

/// A recorded episode: what `skfacl simulate --episode` writes and the viewer
/// reads (as does a plain `--trajectory` CSV, which has the tracks only).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct Episode {
    /// A short name shown in the page's legend.
    pub label: String,
    /// Step instants (s), `t_0 = 0` included.
    pub times: Vec<f64>,
    /// The evader.
    pub evader: Track,
    /// The pursuers, in scenario order.
    pub pursuers: Vec<PursuerTrack>,
    /// The capture distance, if the scenario has one.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub capture_distance: Option<f64>,
    /// The evader's goal, if the scenario has one.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub goal: Option<GoalDisc>,
}

/// A pursuer's closest approach to the evader.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Closest {
    /// The step instant of the smallest sampled distance.
    pub instant: usize,
    /// That distance.
    pub distance: f64,
    /// The exact closest approach between the samples (straight segments): its
    /// time and distance.
    pub exact_time: f64,
    /// The exact closest distance.
    pub exact_distance: f64,
}

impl Episode {
    /// The episode of a recorded `trajectory` of `scenario` (capture distance, goal
    /// and the true speeds come from the scenario), without per-step values.
    pub fn from_trajectory(label: &str, trajectory: &Trajectory, scenario: &ValidScenario) -> Self {
        let track = |poses: &[skfacl_pursuit_game::Pose], speed: f64| Track {
            x: poses.iter().map(|p| p.position.x).collect(),
            y: poses.iter().map(|p| p.position.y).collect(),
            heading: poses.iter().map(|p| p.heading).collect(),
            speed: Some(speed),
        };
        let s = scenario.scenario();
        Self {
            label: label.to_owned(),
            times: trajectory.times.clone(),
            evader: track(&trajectory.evader, s.evader.speed),
            pursuers: trajectory
                .pursuers
                .iter()
                .zip(scenario.pursuer_speeds())
                .map(|(poses, speeds)| PursuerTrack {
                    track: track(poses, speeds.true_speed),
                    ..PursuerTrack::default()
                })
                .collect(),
            capture_distance: s.capture_distance,
            goal: s.goal.map(|g| GoalDisc {
                x: g.position.x,
                y: g.position.y,
                radius: g.radius,
            }),
        }
    }

    /// Number of recorded instants.
    pub fn len(&self) -> usize {
        self.times.len()
    }

    /// Whether nothing is recorded.
    pub fn is_empty(&self) -> bool {
        self.times.is_empty()
    }

    /// Distance of pursuer `i` from the evader at every instant.
    pub fn distances(&self, i: usize) -> Vec<f64> {
        let p = &self.pursuers[i].track;
        let e = &self.evader;
        (0..self.len())
            .map(|k| (p.x[k] - e.x[k]).hypot(p.y[k] - e.y[k]))
            .collect()
    }

    /// Pursuer `i`'s closest approach: sampled and exact between samples.
    pub fn closest(&self, i: usize) -> Option<Closest> {
        let d = self.distances(i);
        let (instant, &distance) = d.iter().enumerate().min_by(|a, b| a.1.total_cmp(b.1))?;
        let p = &self.pursuers[i].track;
        let e = &self.evader;
        let relative = |k: usize| Vector2::new(p.x[k] - e.x[k], p.y[k] - e.y[k]);
        let (mut exact_time, mut exact_distance) = (self.times[instant], distance);
        for k in 0..self.len().saturating_sub(1) {
            let dt = self.times[k + 1] - self.times[k];
            if dt <= 0.0 {
                continue;
            }
            let dp = relative(k);
            let dv = (relative(k + 1) - dp) / dt;
            let (s, dist) = closest_approach(dp, dv, dt);
            if dist < exact_distance {
                exact_distance = dist;
                exact_time = self.times[k] + s;
            }
        }
        Some(Closest {
            instant,
            distance,
            exact_time,
            exact_distance,
        })
    }

    /// Checks that every column has one entry per instant (the per-step values one
    /// per step) and every value is finite; `what` names the source.
    ///
    /// # Errors
    /// [`Error::Invalid`](crate::Error::Invalid) naming the field.
    pub fn check(&self, what: &str) -> Result<(), crate::Error> {
        let n = self.len();
        let invalid = |field: String, message: String| crate::Error::Invalid {
            source_name: what.to_owned(),
            field,
            message,
        };
        if n == 0 {
            return Err(invalid("times".into(), "no step instant".into()));
        }
        let mut columns: Vec<(String, &[f64], bool)> = vec![
            ("times".into(), &self.times, false),
            ("evader.x".into(), &self.evader.x, false),
            ("evader.y".into(), &self.evader.y, false),
            ("evader.heading".into(), &self.evader.heading, false),
        ];
        for (i, p) in self.pursuers.iter().enumerate() {
            columns.push((format!("pursuers[{i}].x"), &p.track.x, false));
            columns.push((format!("pursuers[{i}].y"), &p.track.y, false));
            columns.push((format!("pursuers[{i}].heading"), &p.track.heading, false));
            for (name, column) in [
                ("guide_heading", &p.guide_heading),
                ("correction", &p.correction),
                ("reward", &p.reward),
            ] {
                if let Some(c) = column {
                    columns.push((format!("pursuers[{i}].{name}"), c, true));
                }
            }
        }
        for (field, column, step_values) in columns {
            let expected = if step_values { n - 1 } else { n };
            if column.len() != expected {
                return Err(invalid(
                    field,
                    format!(
                        "{} entries for {n} step instants (expected {expected})",
                        column.len()
                    ),
                ));
            }
            if let Some(k) = column.iter().position(|v| !v.is_finite()) {
                return Err(invalid(
                    format!("{field}[{k}]"),
                    format!("{} is not a finite number", column[k]),
                ));
            }
        }
        if let Some(k) = self.times.windows(2).position(|w| w[1] <= w[0]) {
            return Err(invalid(
                format!("times[{}]", k + 1),
                format!(
                    "{} does not come after {}",
                    self.times[k + 1],
                    self.times[k]
                ),
            ));
        }
        for (field, value) in [
            ("capture_distance", self.capture_distance),
            ("evader.speed", self.evader.speed),
        ] {
            if let Some(v) = value.filter(|v| !v.is_finite() || *v < 0.0) {
                return Err(invalid(
                    field.into(),
                    format!("{v} is not a distance or speed"),
                ));
            }
        }
        Ok(())
    }
}

/// The speed an agent moves at, estimated: the median of its step displacements
/// over the step durations (a trajectory CSV carries no speeds).
pub fn estimated_speed(times: &[f64], x: &[f64], y: &[f64]) -> Option<f64> {
    let mut speeds: Vec<f64> = (1..times.len())
        .map(|k| (x[k] - x[k - 1]).hypot(y[k] - y[k - 1]) / (times[k] - times[k - 1]))
        .filter(|v| v.is_finite())
        .collect();
    if speeds.is_empty() {
        return None;
    }
    speeds.sort_by(f64::total_cmp);
    Some(speeds[speeds.len() / 2])
}
