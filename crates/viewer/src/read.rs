//! Reading what the commands write: a trajectory CSV (`simulate --trajectory`, a
//! results folder's `trajectories/*.csv`), an episode JSON file (`simulate
//! --episode`) and a results folder (`reproduce`, `two-sided`, `turning`).

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use crate::Error;
use crate::episode::{Episode, PursuerTrack, Track, estimated_speed};

/// An input of the viewer: one or more episodes, or a folder of results.
#[derive(Debug, Clone, PartialEq)]
pub enum Input {
    /// An episode (from a CSV or JSON file).
    Episode(Episode),
    /// A results folder.
    Results(Results),
}

/// A figure of a results folder, kept as its file's bytes.
#[derive(Debug, Clone, PartialEq)]
pub struct Figure {
    /// The file name.
    pub name: String,
    /// `image/png` or `image/svg+xml`.
    pub mime: &'static str,
    /// The file's bytes.
    pub bytes: Vec<u8>,
}

/// One learning curve of a results folder: a run's greedy miss per evaluation, per
/// pursuer.
#[derive(Debug, Clone, PartialEq)]
pub struct Curve {
    /// The run's id.
    pub id: String,
    /// `(episode, miss)` per pursuer.
    pub pursuers: Vec<Vec<(f64, f64)>>,
}

/// What a results folder holds that the viewer shows.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Results {
    /// The folder's name.
    pub name: String,
    /// The markdown reports (`*.md`), by file name, in name order.
    pub documents: Vec<(String, String)>,
    /// The figures (`figures/*.png`, and the SVGs that have no PNG), in name order.
    pub figures: Vec<Figure>,
    /// The learning curves (`learning_curves.csv`).
    pub curves: Vec<Curve>,
    /// The recorded episodes (`trajectories/*.csv`), labelled by file stem.
    pub episodes: Vec<Episode>,
}

/// Reads an input: a folder of results, an episode JSON file (`.json`) or a
/// trajectory CSV (anything else).
///
/// # Errors
/// [`Error::Read`], and for a malformed file [`Error::Csv`], [`Error::Json`] or
/// [`Error::Invalid`] naming the file, the line and the field.
pub fn read_input(path: &Path) -> Result<Input, Error> {
    let meta = std::fs::metadata(path).map_err(|source| read_error(path, source))?;
    if meta.is_dir() {
        return read_results(path).map(Input::Results);
    }
    read_episode(path).map(Input::Episode)
}

/// Reads one episode: an episode JSON file (`.json`) or a trajectory CSV.
///
/// # Errors
/// As [`read_input`].
pub fn read_episode(path: &Path) -> Result<Episode, Error> {
    let text = std::fs::read_to_string(path).map_err(|source| read_error(path, source))?;
    let label = stem(path);
    if path
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("json"))
    {
        parse_episode_json(path, &text, &label)
    } else {
        parse_trajectory_csv(path, &text, &label)
    }
}

fn read_error(path: &Path, source: std::io::Error) -> Error {
    Error::Read {
        path: path.to_path_buf(),
        source,
    }
}

fn stem(path: &Path) -> String {
    path.file_stem().map_or_else(
        || path.display().to_string(),
        |s| s.to_string_lossy().into_owned(),
    )
}

/// Parses an episode JSON file's `text` (`path` names it in errors); an empty
/// label becomes `label`.
///
/// # Errors
/// [`Error::Json`] with the line and column; [`Error::Invalid`] naming the field.
pub fn parse_episode_json(path: &Path, text: &str, label: &str) -> Result<Episode, Error> {
    let mut episode: Episode = serde_json::from_str(text).map_err(|e| Error::Json {
        path: path.to_path_buf(),
        line: e.line(),
        column: e.column(),
        message: e.to_string(),
    })?;
    if episode.label.is_empty() {
        label.clone_into(&mut episode.label);
    }
    episode.check(&path.display().to_string())?;
    Ok(episode)
}

/// Parses a trajectory CSV's `text` (`simulate --trajectory`): the header
/// `t,evader_x,evader_y,evader_heading` then `pK_x,pK_y,pK_heading` per pursuer;
/// later columns of other names are ignored. `path` names the file in errors.
///
/// # Errors
/// [`Error::Csv`] naming the line and the field: a header of another shape, a row
/// with too few or too many fields, a value that is not a finite number, a last
/// line cut short (no line end), times that do not increase.
pub fn parse_trajectory_csv(path: &Path, text: &str, label: &str) -> Result<Episode, Error> {
    let csv_error = |line: usize, message: String| Error::Csv {
        path: path.to_path_buf(),
        line,
        message,
    };
    let mut lines = text.split_inclusive('\n').enumerate();
    let Some((_, header)) = lines.next() else {
        return Err(csv_error(1, "empty file: no header".into()));
    };
    let names: Vec<&str> = header.trim_end().split(',').collect();
    let expected = ["t", "evader_x", "evader_y", "evader_heading"];
    if names.len() < 4 || names[..4] != expected {
        return Err(csv_error(
            1,
            format!(
                "the header must start with {}, found {:?}",
                expected.join(","),
                header.trim_end()
            ),
        ));
    }
    let mut pursuers = 0;
    while names.len() >= 4 + 3 * (pursuers + 1)
        && names[4 + 3 * pursuers..7 + 3 * pursuers]
            == [
                format!("p{pursuers}_x"),
                format!("p{pursuers}_y"),
                format!("p{pursuers}_heading"),
            ]
    {
        pursuers += 1;
    }
    let used = 4 + 3 * pursuers;
    let mut columns: Vec<Vec<f64>> = vec![Vec::new(); used];
    for (index, line) in lines {
        let number = index + 1;
        let Some(body) = line.strip_suffix('\n') else {
            return Err(csv_error(
                number,
                "the file ends inside this line (no line end): truncated".into(),
            ));
        };
        let body = body.strip_suffix('\r').unwrap_or(body);
        if body.is_empty() {
            return Err(csv_error(number, "empty line".into()));
        }
        let fields: Vec<&str> = body.split(',').collect();
        if fields.len() != names.len() {
            return Err(csv_error(
                number,
                format!("{} fields, the header has {}", fields.len(), names.len()),
            ));
        }
        for (c, column) in columns.iter_mut().enumerate() {
            let value = fields[c]
                .parse::<f64>()
                .ok()
                .filter(|v| v.is_finite())
                .ok_or_else(|| {
                    csv_error(
                        number,
                        format!("field {}: {:?} is not a finite number", names[c], fields[c]),
                    )
                })?;
            column.push(value);
        }
    }
    if columns[0].is_empty() {
        return Err(csv_error(2, "no step instant after the header".into()));
    }
    if let Some(k) = columns[0].windows(2).position(|w| w[1] <= w[0]) {
        return Err(csv_error(
            k + 3,
            format!(
                "field t: {} does not come after {}",
                columns[0][k + 1],
                columns[0][k]
            ),
        ));
    }
    let mut columns = columns.into_iter();
    let mut next = || columns.next().unwrap_or_default();
    let times = next();
    let mut track = || {
        let (x, y, heading) = (next(), next(), next());
        let speed = estimated_speed(&times, &x, &y);
        Track {
            x,
            y,
            heading,
            speed,
        }
    };
    let evader = track();
    let pursuers = (0..pursuers)
        .map(|_| PursuerTrack {
            track: track(),
            ..PursuerTrack::default()
        })
        .collect();
    Ok(Episode {
        label: label.to_owned(),
        times,
        evader,
        pursuers,
        capture_distance: None,
        goal: None,
    })
}

/// Reads a results folder: its `*.md` reports, `figures/`, `learning_curves.csv`
/// and `trajectories/*.csv`.
///
/// # Errors
/// [`Error::Read`]; [`Error::Csv`] for a malformed trajectory or curve file;
/// [`Error::Input`] for a folder with none of these.
pub fn read_results(dir: &Path) -> Result<Results, Error> {
    let mut results = Results {
        name: dir.file_name().map_or_else(
            || dir.display().to_string(),
            |s| s.to_string_lossy().into_owned(),
        ),
        ..Results::default()
    };
    for name in entries(dir)? {
        let path = dir.join(&name);
        if name.ends_with(".md") && path.is_file() {
            let text = std::fs::read_to_string(&path).map_err(|e| read_error(&path, e))?;
            results.documents.push((name, text));
        }
    }
    for folder in [dir.to_path_buf(), dir.join("figures")] {
        if !folder.is_dir() {
            continue;
        }
        let names = entries(&folder)?;
        for name in &names {
            let mime = if name.ends_with(".png") {
                "image/png"
            } else if name.ends_with(".svg")
                && !names.contains(&format!("{}.png", name.trim_end_matches(".svg")))
            {
                "image/svg+xml"
            } else {
                continue;
            };
            let path = folder.join(name);
            let bytes = std::fs::read(&path).map_err(|e| read_error(&path, e))?;
            results.figures.push(Figure {
                name: name.clone(),
                mime,
                bytes,
            });
        }
    }
    let curves = dir.join("learning_curves.csv");
    if curves.is_file() {
        let text = std::fs::read_to_string(&curves).map_err(|e| read_error(&curves, e))?;
        results.curves = parse_curves(&curves, &text)?;
    }
    let trajectories = dir.join("trajectories");
    if trajectories.is_dir() {
        for name in entries(&trajectories)? {
            if name.ends_with(".csv") {
                results
                    .episodes
                    .push(read_episode(&trajectories.join(&name))?);
            }
        }
    }
    if results.documents.is_empty()
        && results.figures.is_empty()
        && results.curves.is_empty()
        && results.episodes.is_empty()
    {
        return Err(Error::Input {
            path: dir.to_path_buf(),
            message: "a folder without reports (*.md), figures, learning_curves.csv or \
                      trajectories/*.csv: not a results folder"
                .into(),
        });
    }
    Ok(results)
}

fn entries(dir: &Path) -> Result<Vec<String>, Error> {
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .map_err(|e| read_error(dir, e))?
        .map(|entry| {
            entry
                .map(|e| e.file_name().to_string_lossy().into_owned())
                .map_err(|e| read_error(dir, e))
        })
        .collect::<Result<_, _>>()?;
    names.sort();
    Ok(names)
}

/// Parses `learning_curves.csv`: `id,episode,pursuer,greedy_min_distance,...`.
fn parse_curves(path: &Path, text: &str) -> Result<Vec<Curve>, Error> {
    let csv_error = |line: usize, message: String| Error::Csv {
        path: PathBuf::from(path),
        line,
        message,
    };
    let mut lines = text.lines().enumerate();
    let header = lines.next().map(|(_, h)| h).unwrap_or_default();
    if !header.starts_with("id,episode,pursuer,") {
        return Err(csv_error(
            1,
            format!("the header must start with id,episode,pursuer, found {header:?}"),
        ));
    }
    let mut curves: BTreeMap<String, Vec<Vec<(f64, f64)>>> = BTreeMap::new();
    for (index, line) in lines {
        let fields: Vec<&str> = line.split(',').collect();
        let number = |c: usize, name: &str| {
            fields
                .get(c)
                .and_then(|f| f.parse::<f64>().ok())
                .filter(|v| v.is_finite())
                .ok_or_else(|| {
                    csv_error(
                        index + 1,
                        format!("field {name}: {:?} is not a finite number", fields.get(c)),
                    )
                })
        };
        let episode = number(1, "episode")?;
        let pursuer = number(2, "pursuer")?;
        let miss = number(3, "greedy_min_distance")?;
        if pursuer < 0.0 || pursuer.fract() != 0.0 || pursuer > 64.0 {
            return Err(csv_error(
                index + 1,
                format!("field pursuer: {pursuer} is not an index"),
            ));
        }
        let series = curves.entry(fields[0].to_owned()).or_default();
        // An index checked to be a small whole number above.
        let i = pursuer as usize;
        if series.len() <= i {
            series.resize(i + 1, Vec::new());
        }
        series[i].push((episode, miss));
    }
    Ok(curves
        .into_iter()
        .map(|(id, pursuers)| Curve { id, pursuers })
        .collect())
}
