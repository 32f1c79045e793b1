//! `skfacl view`: one self-contained HTML page (and, with `--gif`, an animated GIF)
//! of recorded episodes and results folders; and the episode files of `simulate
//! --episode` and `--html`.

use crate::output::{Failure, check_output_file, write_bytes, write_text};
use clap::Args;
use sk_facl::StepRecord;
use skfacl_pursuit_game::{Trajectory, ValidScenario};
use skfacl_viewer::{Episode, GifOptions, Input, page, read_input, render_gif};
use std::path::{Path, PathBuf};

#[derive(Debug, Args)]
pub(crate) struct ViewArgs {
    /// Trajectory CSVs (`simulate --trajectory`, a results folder's
    /// `trajectories/*.csv`), episode files (`simulate --episode`, `.json`) and
    /// results folders (`reproduce`, `two-sided`, `turning`). Several episodes are
    /// drawn together on one canvas, against one clock.
    #[arg(required = true, value_name = "INPUT")]
    pub(crate) inputs: Vec<PathBuf>,
    /// Write the page here: one HTML file with its script, styles and data inline
    /// (no server, no network).
    #[arg(long, value_name = "FILE.html")]
    pub(crate) out: Option<PathBuf>,
    /// Write the episodes' playback as an animated GIF here.
    #[arg(long, value_name = "FILE.gif")]
    pub(crate) gif: Option<PathBuf>,
    /// Frames of the GIF, spread evenly over the longest episode.
    #[arg(long, default_value_t = 60, value_parser = clap::value_parser!(u16).range(1..=1000))]
    pub(crate) frames: u16,
    /// The page's title and the GIF's caption (default: the inputs' names).
    #[arg(long)]
    pub(crate) title: Option<String>,
}

pub(crate) fn run_view(a: &ViewArgs) -> Result<(), Failure> {
    if a.out.is_none() && a.gif.is_none() {
        return Err("view: give --out FILE.html, --gif FILE.gif or both".into());
    }
    if let Some(path) = &a.out {
        check_output_file("--out", path)?;
    }
    if let Some(path) = &a.gif {
        check_output_file("--gif", path)?;
    }
    // Every input is read and checked before anything is written.
    let inputs = a
        .inputs
        .iter()
        .map(|path| read_input(path))
        .collect::<Result<Vec<_>, _>>()?;
    let title = a.title.clone().unwrap_or_else(|| {
        a.inputs
            .iter()
            .map(|p| {
                p.file_name().map_or_else(
                    || p.display().to_string(),
                    |n| n.to_string_lossy().into_owned(),
                )
            })
            .collect::<Vec<_>>()
            .join(" vs ")
    });
    let gif = match &a.gif {
        Some(_) => {
            let episodes: Vec<Episode> = inputs
                .iter()
                .filter_map(|i| match i {
                    Input::Episode(e) => Some(e.clone()),
                    Input::Results(_) => None,
                })
                .collect();
            if episodes.len() != inputs.len() {
                return Err("--gif: animates episodes (trajectory CSVs, episode files), not results folders: \
                            give the folder's trajectories/NAME.csv"
                    .into());
            }
            let options = GifOptions {
                frames: usize::from(a.frames),
                title: a.title.clone().unwrap_or_default(),
                ..GifOptions::default()
            };
            Some(render_gif(&episodes, &options)?)
        }
        None => None,
    };
    if let Some(path) = &a.out {
        write_text("--out", path, &page(&title, &inputs))?;
    }
    if let (Some(path), Some(bytes)) = (&a.gif, gif) {
        write_bytes("--gif", path, &bytes)?;
    }
    Ok(())
}

/// The episode of `simulate`: the trajectory, the scenario's capture distance, goal
/// and speeds, and the pursuers' per-step values when recorded.
pub(crate) fn simulated_episode(
    label: &str,
    trajectory: &Trajectory,
    scenario: &ValidScenario,
    steps: Option<StepRecord>,
) -> Episode {
    let mut episode = Episode::from_trajectory(label, trajectory, scenario);
    if let Some(steps) = steps {
        for (i, p) in episode.pursuers.iter_mut().enumerate() {
            p.guide_heading = steps.guide_heading.get(i).cloned();
            p.correction = steps.correction.get(i).cloned();
            p.reward = steps.reward.get(i).cloned();
        }
    }
    episode
}

/// Writes `simulate --episode` (JSON) and `--html` (the page of this episode).
pub(crate) fn write_episode_files(
    episode_path: Option<&Path>,
    html_path: Option<&Path>,
    episode: &Episode,
) -> Result<(), Failure> {
    if let Some(path) = episode_path {
        let mut text = serde_json::to_string(episode)?;
        text.push('\n');
        write_text("--episode", path, &text)?;
    }
    if let Some(path) = html_path {
        let html = page(&episode.label, &[Input::Episode(episode.clone())]);
        write_text("--html", path, &html)?;
    }
    Ok(())
}
