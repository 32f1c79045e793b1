//! Frames of the current trajectories, drawn by the figure library in the style of
//! the reproduction's trajectory figures.

use crate::error::Error;
use skfacl_plot::{AgentTrack, StageOptions, render_rgb, trajectory_stages_with};
use skfacl_pursuit_game::{Trajectory, ValidScenario};
use std::path::Path;

/// Smallest and largest frame side (pixels).
pub const FRAME_SIDES: (u32, u32) = (120, 4000);

/// An RGB frame, row-major, 3 bytes per pixel.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Frame {
    /// Pixels.
    pub rgb: Vec<u8>,
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
}

/// Checks a frame size `(width, height)`.
///
/// # Errors
/// [`Error::Option`] naming `render_size` for a side outside [`FRAME_SIDES`].
pub fn check_size(size: (u32, u32)) -> Result<(u32, u32), Error> {
    let (lo, hi) = FRAME_SIDES;
    if [size.0, size.1].iter().all(|s| (lo..=hi).contains(s)) {
        Ok(size)
    } else {
        Err(Error::option(
            "render_size",
            format!(
                "{} x {} pixels; each side must lie in [{lo}, {hi}]",
                size.0, size.1
            ),
        ))
    }
}

/// The evader (`E0`, red) and every pursuer (`P0`, `P1`, ...) from the start to
/// the last recorded instant, in one panel titled `title`, `size` pixels.
///
/// # Errors
/// A size outside [`FRAME_SIDES`], or a drawing failure of the figure library.
pub fn frame(
    trajectory: &Trajectory,
    dt: f64,
    title: &str,
    size: (u32, u32),
) -> Result<Frame, Error> {
    let size = check_size(size)?;
    let xy = |poses: &[skfacl_pursuit_game::Pose]| -> Vec<(f64, f64)> {
        poses.iter().map(|p| (p.position.x, p.position.y)).collect()
    };
    let mut tracks = vec![AgentTrack::new("E0", xy(&trajectory.evader), true)];
    tracks.extend(
        trajectory
            .pursuers
            .iter()
            .enumerate()
            .map(|(i, poses)| AgentTrack::new(format!("P{i}"), xy(poses), false)),
    );
    let figure = trajectory_stages_with(
        title,
        &tracks,
        &[],
        &StageOptions {
            dt,
            shared_axes: false,
            panel_size: size,
            columns: Some(1),
        },
    );
    let (rgb, (width, height)) = render_rgb(&figure).map_err(Error::engine)?;
    Ok(Frame { rgb, width, height })
}

/// The episode so far (`trajectory` of `scenario`) as the page of `skfacl view`:
/// one self-contained HTML file titled `title`, with the scenario's capture
/// distance, goal and speeds.
pub fn episode_html(trajectory: &Trajectory, scenario: &ValidScenario, title: &str) -> String {
    let episode = skfacl_viewer::Episode::from_trajectory(title, trajectory, scenario);
    skfacl_viewer::page(title, &[skfacl_viewer::Input::Episode(episode)])
}

/// Writes [`episode_html`] to `path`, atomically (a failed write leaves no file).
///
/// # Errors
/// [`Error::State`] before the first reset (nothing recorded); [`Error::Option`]
/// naming `path` with the operating system's reason.
pub fn write_episode_html(
    path: &Path,
    trajectory: &Trajectory,
    scenario: &ValidScenario,
    title: &str,
) -> Result<(), Error> {
    if trajectory.is_empty() {
        return Err(Error::State(
            "to_html: nothing recorded yet: reset() the environment first".into(),
        ));
    }
    let html = episode_html(trajectory, scenario, title);
    skfacl_io::write_atomic(path, html.as_bytes())
        .map_err(|e| Error::option("path", format!("{}: cannot write: {e}", path.display())))
}

#[cfg(test)]
mod tests {
    use super::*;
    use skfacl_pursuit_game::{Environment, PursuitGame, Scenario};

    #[test]
    fn a_frame_shows_the_tracks_in_their_colours() {
        let mut game = PursuitGame::new(Scenario::case1()).unwrap();
        game.set_recording(true);
        game.reset(0).unwrap();
        for _ in 0..50 {
            game.step(&[2.0, -2.0]).unwrap();
        }
        let t = game.trajectory().unwrap();
        let f = frame(t, 1.0, "case1", (300, 260)).unwrap();
        assert_eq!(f.rgb.len(), f.width as usize * f.height as usize * 3);
        assert!(
            f.width >= 300 && f.height >= 260,
            "{} x {}",
            f.width,
            f.height
        );
        let pixels: Vec<&[u8]> = f.rgb.chunks_exact(3).collect();
        // Mostly white background, and the evader's red line is drawn.
        let white = pixels.iter().filter(|p| p.iter().all(|&c| c > 240)).count();
        assert!(white > pixels.len() / 2, "{white} of {}", pixels.len());
        let (r, g, b) = skfacl_plot::palette_color(0);
        assert!(pixels.iter().any(|p| p == &[r, g, b]), "no red pixel");
        let blank = frame(&Trajectory::default(), 1.0, "empty", (200, 200)).unwrap();
        assert_ne!(blank.rgb, f.rgb);
    }

    #[test]
    fn frame_sizes_are_checked() {
        let t = Trajectory::default();
        for size in [(0, 100), (100, 5000), (119, 400)] {
            let err = frame(&t, 1.0, "x", size).unwrap_err();
            assert!(err.to_string().starts_with("render_size:"), "{err}");
        }
    }
}
