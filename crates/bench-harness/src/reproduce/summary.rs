//! The reproduction as a sweep: its runs assembled into `summary.json`,
//! `summary.md`, the CSV tables and the figures.

use super::ReproduceOptions;
use super::compare::compare;
use super::figures::write_figures;
use super::job_list::jobs;
use super::key::{ReproduceKey, reading_tag};
use super::result::{Reproduction, RunRecord, RunResult};
use crate::Error;
use crate::common::output::create_dir;
use crate::common::output::{write_file, write_report};
use crate::sweep::{Job, Sweep};
use skfacl_pursuit_game::Trajectory;
use std::fmt::Write as _;
use std::path::Path;

impl Sweep for ReproduceOptions {
    type Key = ReproduceKey;
    type Output = Reproduction;

    fn jobs(&self) -> Result<Vec<Job<ReproduceKey>>, Error> {
        jobs(self)
    }

    /// Writes `summary.json`, `summary.md`, `runs.csv`, `learning_curves.csv`, the
    /// trajectories and the figures.
    fn assemble(
        &self,
        jobs: &[Job<ReproduceKey>],
        rows: Vec<RunRecord>,
        out: &Path,
    ) -> Result<Reproduction, Error> {
        create_dir(out)?;
        let runs = jobs
            .iter()
            .zip(rows)
            .map(|(job, row)| {
                if row.result.key != job.key {
                    return Err(Error::MissingRun {
                        id: job.key.to_string(),
                        reason: "its row is another run's",
                    });
                }
                Ok(RunResult {
                    trajectory: row.trajectory,
                    ..row.result
                })
            })
            .collect::<Result<Vec<_>, _>>()?;
        let comparison = compare(&runs)?;
        let mut repro = Reproduction {
            episodes: self.episodes,
            seeds: self.seeds,
            sweep_seeds: self.sweep_seeds,
            runs,
            comparison,
            files: Vec::new(),
        };
        let mut files = write_figures(&repro, out)?;
        files.extend(write_tables(&repro, out)?);
        files.extend(crate::reproduce::case3::write(&repro.runs, out)?);
        files.push("summary.md".into());
        files.push("summary.json".into());
        repro.files = files;
        let md = summary_markdown(&repro);
        write_report(out, "summary", &[("md", &md)], &repro)?;
        Ok(repro)
    }
}

fn write_tables(repro: &Reproduction, out: &Path) -> Result<Vec<String>, Error> {
    let mut files = Vec::new();
    let mut runs_csv = String::from(
        "id,case,method,config,reading,dv,seed,episodes,pursuer,min_distance,min_distance_exact,time_of_min\n",
    );
    for r in &repro.runs {
        for (i, p) in r.pursuers.iter().enumerate() {
            let _ = writeln!(
                runs_csv,
                "{},{},{},{},{},{},{},{},{},{},{},{}",
                r.key,
                r.case.name(),
                r.method.name(),
                r.config.map_or("", |c| c.name()),
                reading_tag(r.reading),
                r.dv,
                r.seed,
                r.episodes,
                i,
                p.min_distance,
                p.min_distance_exact,
                p.time_of_min
            );
        }
    }
    write_file(&out.join("runs.csv"), runs_csv.as_bytes())?;
    files.push("runs.csv".into());

    let mut curves =
        String::from("id,episode,pursuer,greedy_min_distance,greedy_min_distance_exact\n");
    for r in &repro.runs {
        for e in &r.evaluations {
            for (i, (d, x)) in e.min_distance.iter().zip(&e.min_distance_exact).enumerate() {
                let _ = writeln!(curves, "{},{},{},{},{}", r.key, e.episode, i, d, x);
            }
        }
    }
    write_file(&out.join("learning_curves.csv"), curves.as_bytes())?;
    files.push("learning_curves.csv".into());

    let dir = out.join("trajectories");
    create_dir(&dir)?;
    for r in &repro.runs {
        if let Some(t) = &r.trajectory {
            write_file(
                &dir.join(format!("{}.csv", r.key)),
                trajectory_csv(t).as_bytes(),
            )?;
            files.push(format!("trajectories/{}.csv", r.key));
        }
    }
    Ok(files)
}

/// A trajectory as CSV: `t, evader x, y, heading`, then `x, y, heading` per pursuer.
pub fn trajectory_csv(t: &Trajectory) -> String {
    let mut s = String::from("t,evader_x,evader_y,evader_heading");
    for i in 0..t.pursuers.len() {
        let _ = write!(s, ",p{i}_x,p{i}_y,p{i}_heading");
    }
    s.push('\n');
    for (k, time) in t.times.iter().enumerate() {
        let e = &t.evader[k];
        let _ = write!(s, "{time},{},{},{}", e.position.x, e.position.y, e.heading);
        for p in &t.pursuers {
            let q = &p[k];
            let _ = write!(s, ",{},{},{}", q.position.x, q.position.y, q.heading);
        }
        s.push('\n');
    }
    s
}

fn summary_markdown(repro: &Reproduction) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "# SK-FACL reproduction summary\n");
    let _ = writeln!(
        s,
        "{} training episodes per learning run; {} learning seeds in Case 2; {} perturbed starts per Fig. 17 point.\n",
        repro.episodes, repro.seeds, repro.sweep_seeds
    );
    let _ = writeln!(
        s,
        "Readings: Delta v = 30 % read as an actuation error (pursuers believe v_p = 45, move at 31.5) unless stated; distances sampled at the step instants (dt = 1 s) and, beside them, the exact closest approach between samples; greedy evaluation (no exploration) after training. `paper` = the paper's hyperparameters and eq. (25); `default` = the project's default configuration (docs/learning.md).\n"
    );
    let _ = writeln!(s, "## The paper's numbers and ours\n");
    let _ = writeln!(
        s,
        "| quantity | source | paper | ours (sampled) | ours (exact) | range over seeds | reading |"
    );
    let _ = writeln!(s, "|---|---|---:|---:|---:|---|---|");
    for c in &repro.comparison {
        let range = c
            .ours_range
            .map_or(String::from("—"), |(lo, hi)| format!("{lo:.1} – {hi:.1}"));
        let _ = writeln!(
            s,
            "| {} | {} | {:.1} | {:.1} | {:.1} | {} | {} |",
            c.quantity, c.source, c.paper, c.ours, c.ours_exact, range, c.reading
        );
    }
    let _ = writeln!(s, "\n## Every run (greedy evaluation after training)\n");
    let _ = writeln!(
        s,
        "| run | method | config | reading | dv | seed | episodes | P0 min (exact) | P1 min (exact) |"
    );
    let _ = writeln!(s, "|---|---|---|---|---:|---:|---:|---:|---:|");
    for r in &repro.runs {
        let p = |i: usize| {
            r.pursuers.get(i).map_or(String::from("—"), |p| {
                format!("{:.1} ({:.1})", p.min_distance, p.min_distance_exact)
            })
        };
        let _ = writeln!(
            s,
            "| {} | {} | {} | {} | {:.2} | {} | {} | {} | {} |",
            r.key,
            r.method.name(),
            r.config.map_or("—", |c| c.name()),
            reading_tag(r.reading),
            r.dv,
            r.seed,
            r.episodes,
            p(0),
            p(1)
        );
    }
    let _ = writeln!(s, "\n## Files\n");
    for f in &repro.files {
        let _ = writeln!(s, "- `{f}`");
    }
    s
}
