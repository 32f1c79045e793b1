//! The episode and results viewer: one self-contained HTML page (no server, no
//! network: script, styles and data inline) that plays recorded pursuit-evasion
//! episodes back, and an animated GIF of the same playback.
//!
//! It sits beside the figure library (`skfacl-plot`, whose bundled font the GIF
//! frames use) and reads what the command line writes: trajectory CSVs
//! (`simulate --trajectory`), episode JSON files (`simulate --episode`, which add
//! the guide's heading, the learned correction and the reward per step) and
//! results folders (`reproduce`, `two-sided`, `turning`). The `skfacl view`
//! command and the Python package's `to_html` call it.
//!
//! ```
//! use skfacl_viewer::{Input, page, read::parse_trajectory_csv};
//! use std::path::Path;
//!
//! let csv = "t,evader_x,evader_y,evader_heading,p0_x,p0_y,p0_heading\n\
//!            0,0,0,0,10,10,3\n1,1,0,0,9,9,3\n";
//! let episode = parse_trajectory_csv(Path::new("run.csv"), csv, "run").unwrap();
//! assert_eq!(episode.len(), 2);
//! let html = page("run", &[Input::Episode(episode)]);
//! assert!(html.starts_with("<!DOCTYPE html>"));
//! assert!(!html.contains("http://") && !html.contains("https://"));
//! ```

pub mod animation;
pub mod episode;
mod error;
pub mod html;
mod markdown;
pub mod read;

pub use animation::{GifOptions, render_gif};
pub use episode::{Closest, Episode, GoalDisc, PursuerTrack, Track};
pub use error::Error;
pub use html::page;
pub use read::{Input, Results, read_episode, read_input};
