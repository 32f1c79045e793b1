//! Builders for the reproduction's figure styles (paper section 5).

use crate::figure::{Annotation, Figure, GREY, Marker, Panel, Series};
use crate::layout::format_value;

/// One agent's path for [`trajectory_stages`].
#[derive(Clone, Debug, Default, PartialEq)]
pub struct AgentTrack {
    /// Legend text, e.g. `"P0"` or `"E0"`.
    pub label: String,
    /// Position at each step `0, 1, 2, …`.
    pub points: Vec<(f64, f64)>,
    /// Drawn in red (palette index 0) if it is the first evader.
    pub is_evader: bool,
    /// Events to mark: `(step, text)`, e.g. `(120, "E0 turns")`; drawn as a
    /// cross with the text at `points[step]` in every stage that reaches it.
    pub events: Vec<(usize, String)>,
}

impl AgentTrack {
    /// A track with no events.
    pub fn new(label: impl Into<String>, points: Vec<(f64, f64)>, is_evader: bool) -> Self {
        Self {
            label: label.into(),
            points,
            is_evader,
            events: Vec::new(),
        }
    }

    /// This track with an event marked at `step`.
    #[must_use]
    pub fn with_event(mut self, step: usize, text: impl Into<String>) -> Self {
        self.events.push((step, text.into()));
        self
    }
}

/// Options of [`trajectory_stages_with`].
#[derive(Clone, Debug, PartialEq)]
pub struct StageOptions {
    /// Seconds per step, for the stage titles (`t = 0-50 s`). If it is not a
    /// positive finite number the titles count steps instead (`steps 0-50`).
    pub dt: f64,
    /// Give every stage panel the axes of the complete tracks (so stages compare
    /// at one scale) instead of zooming each stage to what it shows (the paper's
    /// style, the default).
    pub shared_axes: bool,
    /// Size of each panel in pixels.
    pub panel_size: (u32, u32),
    /// Panels per row; `None` chooses: up to 3 stages in one row, otherwise
    /// `ceil(sqrt(n))` columns (2 x 2 for the paper's four stages).
    pub columns: Option<usize>,
}

impl Default for StageOptions {
    fn default() -> Self {
        Self {
            dt: 1.0,
            shared_axes: false,
            panel_size: (600, 520),
            columns: None,
        }
    }
}

/// Palette index 1, 2, … for the `k`-th non-red agent, never 0 (red).
fn non_red(k: usize) -> usize {
    1 + k % (super::PALETTE.len() - 1)
}

/// `"(a)"`, `"(b)"`, …, `"(z)"`, then `"(27)"`, ….
fn stage_tag(index: usize) -> String {
    match u8::try_from(index).ok().filter(|i| *i < 26) {
        Some(i) => format!("({})", char::from(b'a' + i)),
        None => format!("({})", index + 1),
    }
}

/// Trajectory figure in the style of the paper's Figs. 9–14 and 16 with the
/// default [`StageOptions`] (`dt` = 1 s, each stage zoomed to its own data).
///
/// One panel per entry of `stage_ends` (steps, in the order given); each shows
/// every agent's path from step 0 to that step, a circle at the start and a
/// triangle at the stage's last position, and the agent's events up to then.
/// The first evader is red, the other agents take the palette's other colours
/// in order. Panels have equal aspect, axes `x` and `y`, titles like
/// `(a) t = 0-50 s`, and a legend with keys for the start and end markers.
///
/// A stage end beyond the longest track is clamped to it; no stage ends gives
/// one panel with the complete tracks.
pub fn trajectory_stages(title: &str, agents: &[AgentTrack], stage_ends: &[usize]) -> Figure {
    trajectory_stages_with(title, agents, stage_ends, &StageOptions::default())
}

/// [`trajectory_stages`] with explicit [`StageOptions`].
pub fn trajectory_stages_with(
    title: &str,
    agents: &[AgentTrack],
    stage_ends: &[usize],
    options: &StageOptions,
) -> Figure {
    let last_step = agents
        .iter()
        .map(|agent| agent.points.len().saturating_sub(1))
        .max()
        .unwrap_or(0);
    let ends: Vec<usize> = if stage_ends.is_empty() {
        vec![last_step]
    } else {
        stage_ends.iter().map(|end| (*end).min(last_step)).collect()
    };
    let mut next_color = 0;
    let mut red_used = false;
    let colors: Vec<usize> = agents
        .iter()
        .map(|agent| {
            if agent.is_evader && !red_used {
                red_used = true;
                0
            } else {
                next_color += 1;
                non_red(next_color - 1)
            }
        })
        .collect();
    let include: Vec<(f64, f64)> = if options.shared_axes {
        agents
            .iter()
            .flat_map(|a| a.points.iter().copied())
            .collect()
    } else {
        Vec::new()
    };
    let dt_ok = options.dt.is_finite() && options.dt > 0.0;
    let panels = ends
        .iter()
        .enumerate()
        .map(|(index, &end)| {
            let span = if dt_ok {
                format!("t = 0-{} s", format_value(end as f64 * options.dt))
            } else {
                format!("steps 0-{end}")
            };
            let mut panel = Panel::new(format!("{} {span}", stage_tag(index)), "x", "y");
            panel.equal_aspect = true;
            panel.include.clone_from(&include);
            for (agent, &color) in agents.iter().zip(&colors) {
                let shown = &agent.points[..agent.points.len().min(end + 1)];
                panel
                    .series
                    .push(Series::line(agent.label.clone(), shown.to_vec(), color));
                if let (Some(&first), Some(&last)) = (shown.first(), shown.last()) {
                    panel
                        .annotations
                        .push(Annotation::marker(first, Marker::Circle, color));
                    panel
                        .annotations
                        .push(Annotation::marker(last, Marker::Triangle, color));
                }
                for (step, text) in &agent.events {
                    if let Some(&at) = shown.get(*step) {
                        panel
                            .annotations
                            .push(Annotation::marker(at, Marker::Cross, color).with_text(text));
                    }
                }
            }
            panel
                .series
                .push(Series::legend_key("start", GREY, Marker::Circle));
            panel
                .series
                .push(Series::legend_key("end of stage", GREY, Marker::Triangle));
            panel
        })
        .collect::<Vec<_>>();
    let columns = options.columns.unwrap_or(match panels.len() {
        0..=3 => panels.len().max(1),
        n => (n as f64).sqrt().ceil() as usize,
    });
    Figure::new(title, panels, columns, options.panel_size)
}

/// Learning-curve figure in the style of the paper's Fig. 15: one panel, x
/// `episode`, y `minimum distance`, one series per curve.
///
/// The y axis is logarithmic when every finite y value is positive (and there
/// is at least one); otherwise linear. Change `panels[0]` to adjust.
pub fn learning_curves(title: &str, curves: &[Series]) -> Figure {
    let mut finite_y = curves
        .iter()
        .flat_map(|curve| curve.points.iter())
        .map(|&(_, y)| y)
        .filter(|y| y.is_finite())
        .peekable();
    let has_finite = finite_y.peek().is_some();
    let log_y = has_finite && finite_y.all(|y| y > 0.0);
    let mut panel = Panel::new("", "episode", "minimum distance");
    panel.series = curves.to_vec();
    panel.log_y = log_y;
    Figure::new(title, vec![panel], 1, (760, 480))
}

/// Sweep figure in the style of the paper's Fig. 17: one linear panel with the
/// given axis labels and series (e.g. a mean line with range bars, and single
/// points drawn as markers).
pub fn sweep_plot(title: &str, x_label: &str, y_label: &str, series: &[Series]) -> Figure {
    let mut panel = Panel::new("", x_label, y_label);
    panel.series = series.to_vec();
    Figure::new(title, vec![panel], 1, (700, 480))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn line(n: usize, dx: f64) -> Vec<(f64, f64)> {
        (0..n).map(|k| (k as f64 * dx, 0.5 * k as f64)).collect()
    }

    fn agents() -> Vec<AgentTrack> {
        vec![
            AgentTrack::new("P0", line(201, 1.0), false),
            AgentTrack::new("E0", line(201, -1.0), true).with_event(120, "E0 turns"),
            AgentTrack::new("P1", line(101, 2.0), false),
        ]
    }

    #[test]
    fn stages_cut_every_track_at_the_stage_end() {
        let figure = trajectory_stages("Fig. 9", &agents(), &[50, 100, 150, 200]);
        assert_eq!(figure.panels.len(), 4);
        assert_eq!(figure.columns, 2);
        let titles: Vec<&str> = figure.panels.iter().map(|p| p.title.as_str()).collect();
        assert_eq!(
            titles,
            [
                "(a) t = 0-50 s",
                "(b) t = 0-100 s",
                "(c) t = 0-150 s",
                "(d) t = 0-200 s"
            ]
        );
        let stage_c = &figure.panels[2];
        assert_eq!(stage_c.series[0].points.len(), 151);
        // P1 has only 101 points: all of them.
        assert_eq!(stage_c.series[2].points.len(), 101);
        assert!(stage_c.equal_aspect && !stage_c.log_y);
        assert_eq!(
            (stage_c.x_label.as_str(), stage_c.y_label.as_str()),
            ("x", "y")
        );
        // Legend keys for the markers come last and draw nothing.
        assert_eq!(stage_c.series[3].label, "start");
        assert!(stage_c.series[3].points.is_empty());
    }

    #[test]
    fn the_evader_is_red_and_pursuers_are_not() {
        let figure = trajectory_stages("f", &agents(), &[10]);
        let colors: Vec<usize> = figure.panels[0].series.iter().map(|s| s.color).collect();
        assert_eq!(&colors[..3], &[1, 0, 2]);
        let two_evaders = [
            AgentTrack::new("E0", line(3, 1.0), true),
            AgentTrack::new("E1", line(3, 1.0), true),
        ];
        let figure = trajectory_stages("f", &two_evaders, &[]);
        let colors: Vec<usize> = figure.panels[0].series.iter().map(|s| s.color).collect();
        assert_eq!(&colors[..2], &[0, 1]);
        assert_eq!(non_red(14), 15);
        assert_eq!(non_red(15), 1);
    }

    #[test]
    fn markers_sit_at_start_end_and_events() {
        let tracks = agents();
        let figure = trajectory_stages("f", &tracks, &[50, 150]);
        let early = &figure.panels[0].annotations;
        // Start and end for each of three agents; the turn at 120 is not reached.
        assert_eq!(early.len(), 6);
        assert_eq!(early[0].at, tracks[0].points[0]);
        assert_eq!(early[1].at, tracks[0].points[50]);
        assert_eq!(
            (early[0].marker, early[1].marker),
            (Marker::Circle, Marker::Triangle)
        );
        let late = &figure.panels[1].annotations;
        let turn = late.iter().find(|a| a.text.is_some()).unwrap();
        assert_eq!(turn.at, tracks[1].points[120]);
        assert_eq!(turn.marker, Marker::Cross);
        assert_eq!(turn.color, 0);
    }

    #[test]
    fn stage_ends_are_clamped_and_default_to_everything() {
        let figure = trajectory_stages("f", &agents(), &[5000]);
        assert_eq!(figure.panels[0].title, "(a) t = 0-200 s");
        let figure = trajectory_stages("f", &agents(), &[]);
        assert_eq!(figure.panels.len(), 1);
        assert_eq!(figure.panels[0].series[0].points.len(), 201);
        let empty = trajectory_stages("f", &[], &[3]);
        assert_eq!(empty.panels.len(), 1);
        assert!(empty.panels[0].series.iter().all(|s| s.points.is_empty()));
    }

    #[test]
    fn titles_follow_dt_or_count_steps() {
        let options = StageOptions {
            dt: 0.1,
            ..StageOptions::default()
        };
        let figure = trajectory_stages_with("f", &agents(), &[30], &options);
        assert_eq!(figure.panels[0].title, "(a) t = 0-3 s");
        let options = StageOptions {
            dt: f64::NAN,
            ..StageOptions::default()
        };
        let figure = trajectory_stages_with("f", &agents(), &[30], &options);
        assert_eq!(figure.panels[0].title, "(a) steps 0-30");
        assert_eq!(stage_tag(25), "(z)");
        assert_eq!(stage_tag(26), "(27)");
    }

    #[test]
    fn shared_axes_include_the_whole_tracks() {
        let options = StageOptions {
            shared_axes: true,
            ..StageOptions::default()
        };
        let figure = trajectory_stages_with("f", &agents(), &[10, 20], &options);
        assert_eq!(figure.panels[0].include.len(), 201 + 201 + 101);
        assert_eq!(figure.panels[0].include, figure.panels[1].include);
    }

    #[test]
    fn column_choice() {
        let tracks = agents();
        let columns = |n: usize| {
            let ends: Vec<usize> = (1..=n).collect();
            trajectory_stages("f", &tracks, &ends).columns
        };
        assert_eq!(
            [
                columns(1),
                columns(2),
                columns(3),
                columns(4),
                columns(5),
                columns(9)
            ],
            [1, 2, 3, 2, 3, 3]
        );
    }

    #[test]
    fn learning_curves_go_log_only_for_positive_data() {
        let positive = Series::line(
            "SK-FACL",
            vec![(0.0, 100.0), (1.0, 10.0), (2.0, f64::NAN)],
            1,
        );
        assert!(learning_curves("f", std::slice::from_ref(&positive)).panels[0].log_y);
        let with_zero = Series::line("FACL", vec![(0.0, 0.0)], 2);
        assert!(!learning_curves("f", &[positive, with_zero]).panels[0].log_y);
        assert!(!learning_curves("f", &[]).panels[0].log_y);
        let figure = learning_curves("f", &[]);
        assert_eq!(figure.panels[0].x_label, "episode");
    }

    #[test]
    fn sweep_keeps_labels_and_series() {
        let mean = Series::line("KC", vec![(0.0, 34.0), (30.0, 220.6)], 1)
            .with_marker(Marker::Circle)
            .with_ranges(vec![(0.0, 34.0, 74.4), (30.0, 220.6, 256.0)]);
        let point = Series::scatter("SK-FACL", vec![(30.0, 31.8)], 0, Marker::Circle);
        let figure = sweep_plot("Fig. 17", "Δv (%)", "min distance", &[mean.clone(), point]);
        assert_eq!(figure.panels[0].series[0], mean);
        assert_eq!(figure.panels[0].x_label, "Δv (%)");
        assert!(!figure.panels[0].log_y);
    }
}
