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

/// One learning curve of a results folder: a run's measure per evaluation (the
/// greedy miss per pursuer, or the two-sided game's payoff).
#[derive(Debug, Clone, PartialEq)]
pub struct Curve {
    /// The run's id.
    pub id: String,
    /// What is measured (the curve's y axis).
    pub measure: String,
    /// `(name, [(episode, value)])` per series (one per pursuer, or one).
    pub series: Vec<(String, Vec<(f64, f64)>)>,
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
    /// The learning curves (`learning_curves.csv`, `two_sided_curves.csv`: every
    /// `*curves.csv`).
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
    for name in entries(dir)? {
        let path = dir.join(&name);
        if name.ends_with("curves.csv") && path.is_file() {
            let text = std::fs::read_to_string(&path).map_err(|e| read_error(&path, e))?;
            results.curves.extend(parse_curves(&path, &text)?);
        }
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

/// Parses a curves file: `learning_curves.csv` (`id,episode,pursuer,
/// greedy_min_distance,...`) or `two_sided_curves.csv` (`seed,run,episode,payoff`).
fn parse_curves(path: &Path, text: &str) -> Result<Vec<Curve>, Error> {
    let csv_error = |line: usize, message: String| Error::Csv {
        path: PathBuf::from(path),
        line,
        message,
    };
    let mut lines = text.lines().enumerate();
    let header = lines.next().map(|(_, h)| h).unwrap_or_default();
    let two_sided = header.starts_with("seed,run,episode,payoff");
    if !two_sided && !header.starts_with("id,episode,pursuer,greedy_min_distance") {
        return Err(csv_error(
            1,
            format!(
                "the header must start with id,episode,pursuer,greedy_min_distance or \
                 seed,run,episode,payoff, found {header:?}"
            ),
        ));
    }
    let mut curves: BTreeMap<String, BTreeMap<usize, Vec<(f64, f64)>>> = BTreeMap::new();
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
        let (id, series, episode, value) = if two_sided {
            let seed = number(0, "seed")?;
            let run = fields.get(1).copied().unwrap_or_default();
            (
                format!("{run}, seed {seed}"),
                0.0,
                number(2, "episode")?,
                number(3, "payoff")?,
            )
        } else {
            let id = fields.first().copied().unwrap_or_default().to_owned();
            (
                id,
                number(2, "pursuer")?,
                number(1, "episode")?,
                number(3, "greedy_min_distance")?,
            )
        };
        if series < 0.0 || series.fract() != 0.0 || series > 64.0 {
            return Err(csv_error(
                index + 1,
                format!("field pursuer: {series} is not an index"),
            ));
        }
        // An index checked to be a small whole number above.
        let i = series as usize;
        curves
            .entry(id)
            .or_default()
            .entry(i)
            .or_default()
            .push((episode, value));
    }
    let (measure, name) = if two_sided {
        ("payoff", "payoff")
    } else {
        ("greedy miss", "P")
    };
    Ok(curves
        .into_iter()
        .map(|(id, series)| Curve {
            id,
            measure: measure.to_owned(),
            series: series
                .into_iter()
                .map(|(i, points)| {
                    let label = if two_sided {
                        name.to_owned()
                    } else {
                        format!("{name}{i}")
                    };
                    (label, points)
                })
                .collect(),
        })
        .collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn both_curve_files_parse_into_series() {
        let path = Path::new("learning_curves.csv");
        let text = "id,episode,pursuer,greedy_min_distance,greedy_min_distance_exact\n\
                    a,0,0,5,4\na,0,1,7,6\na,10,0,3,2\na,10,1,6,5\n";
        let curves = parse_curves(path, text).unwrap();
        assert_eq!(curves.len(), 1);
        assert_eq!(
            curves[0].series[0],
            ("P0".to_owned(), vec![(0.0, 5.0), (10.0, 3.0)])
        );
        assert_eq!(curves[0].series[1].1, vec![(0.0, 7.0), (10.0, 6.0)]);
        let text = "seed,run,episode,payoff\n0,evader,0,48\n0,evader,50,49\n1,evader,0,40\n";
        let curves = parse_curves(Path::new("two_sided_curves.csv"), text).unwrap();
        let ids: Vec<&str> = curves.iter().map(|c| c.id.as_str()).collect();
        assert_eq!(ids, ["evader, seed 0", "evader, seed 1"]);
        assert_eq!(curves[0].series[0].1, vec![(0.0, 48.0), (50.0, 49.0)]);
        let e =
            parse_curves(path, "id,episode,pursuer,greedy_min_distance\na,x,0,1\n").unwrap_err();
        assert!(e.to_string().contains("line 2: field episode"), "{e}");
        let e = parse_curves(path, "what\n").unwrap_err();
        assert!(e.to_string().contains("line 1: the header"), "{e}");
    }

    #[test]
    fn a_results_folder_prefers_png_figures_and_reads_its_runs() {
        let dir = tempfile::tempdir().unwrap();
        std::fs::create_dir_all(dir.path().join("figures")).unwrap();
        std::fs::create_dir_all(dir.path().join("trajectories")).unwrap();
        std::fs::write(dir.path().join("summary.md"), "# S\n").unwrap();
        for name in ["a.png", "a.svg", "b.svg"] {
            std::fs::write(dir.path().join("figures").join(name), name).unwrap();
        }
        std::fs::write(
            dir.path().join("trajectories").join("run.csv"),
            "t,evader_x,evader_y,evader_heading,p0_x,p0_y,p0_heading\n0,0,0,0,1,1,0\n1,2,0,0,2,1,0\n",
        )
        .unwrap();
        let r = read_results(dir.path()).unwrap();
        let names: Vec<&str> = r.figures.iter().map(|f| f.name.as_str()).collect();
        assert_eq!(names, ["a.png", "b.svg"]);
        assert_eq!(r.documents.len(), 1);
        assert_eq!(r.episodes.len(), 1);
        assert_eq!(r.episodes[0].label, "run");
        // Speeds estimated from the displacements: the evader moves 2 per second.
        assert_eq!(r.episodes[0].evader.speed, Some(2.0));
        let empty = tempfile::tempdir().unwrap();
        let e = read_results(empty.path()).unwrap_err();
        assert!(e.to_string().contains("not a results folder"), "{e}");
    }
}
