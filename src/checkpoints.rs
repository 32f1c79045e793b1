//! `train --checkpoint` and `--resume-from`: one seed's run advanced from checkpoint
//! to checkpoint, each written atomically, and resumed from the last one.

use crate::options::TrainArgs;
use crate::output::Failure;
use crate::seeds::output_path;
use sk_facl::{
    Agent, AnyLearner, Checkpoint, CheckpointError, GuardParams, GuardReport, GuardedTrainer,
    MissScore, Progress, Report, RunSpec, TrainReport, Trainer,
};
use skfacl_pursuit_game::{EpisodeMetrics, PursuitGame};
use std::path::{Path, PathBuf};

/// The checkpoint options' failures, naming the option.
fn failure(option: &str, e: &CheckpointError) -> Failure {
    format!("{option}: {}", Report(e)).into()
}

/// Refuses the checkpoint options where they do not apply, before any work: the
/// two-sided `train` (`--side evader`, `--opponent`); a `--resume-from` file that is
/// not there (with `--seeds`: a folder that is not there). With `--seeds`, creates
/// the `--checkpoint` folder.
pub(crate) fn check_options(a: &TrainArgs, two_sided: bool) -> Result<(), Failure> {
    let asked = a.checkpoint.is_some() || a.resume_from.is_some();
    if !asked {
        return Ok(());
    }
    if two_sided {
        let option = if a.checkpoint.is_some() {
            "--checkpoint"
        } else {
            "--resume-from"
        };
        return Err(format!(
            "{option}: the two-sided training (--side evader or --opponent) cannot be \
             checkpointed; train the pursuers against the scenario's evader, or run it \
             without {option}"
        )
        .into());
    }
    if let Some(path) = &a.resume_from {
        match (&a.seeds, std::fs::metadata(path)) {
            (None, Ok(m)) if m.is_file() => {}
            (Some(_), Ok(m)) if m.is_dir() => {}
            (None, _) => {
                return Err(
                    format!("--resume-from {}: no such checkpoint file", path.display()).into(),
                );
            }
            (Some(_), _) => {
                return Err(format!(
                    "--resume-from {}: with --seeds, a folder of seed-K.json checkpoints; \
                     there is no such folder",
                    path.display()
                )
                .into());
            }
        }
    }
    if let (Some(dir), Some(_)) = (&a.checkpoint, &a.seeds) {
        std::fs::create_dir_all(dir).map_err(|e| {
            format!(
                "--checkpoint {}: cannot create the folder: {e}",
                dir.display()
            )
        })?;
    }
    Ok(())
}

/// A seed's training: its report and, with the guard, the guard's decision.
pub(crate) type Trained = (TrainReport, Option<GuardReport<AnyLearner>>);

/// The checkpoint to resume seed `seed` from, if any: with `--seeds`, a seed
/// without a file in the folder starts from the beginning.
fn resume_path(a: &TrainArgs, seed: u64) -> Option<PathBuf> {
    let path = output_path(a, a.resume_from.as_ref()?, seed, "json");
    (a.seeds.is_none() || path.exists()).then_some(path)
}

/// Trains one seed as `spec` says for `episodes` episodes, from its checkpoint with
/// `--resume-from`, saving one every `--checkpoint-every` episodes (and at the end)
/// with `--checkpoint`: the same bits as the run made in one go.
pub(crate) fn train_resumable(
    a: &TrainArgs,
    spec: &RunSpec,
    episodes: usize,
    game: &mut PursuitGame,
    agent: &mut Agent,
    mut progress: impl FnMut(Progress),
) -> Result<Trained, Failure> {
    let config = spec.train_config(episodes);
    let every = usize::try_from(a.checkpoint_every).unwrap_or(usize::MAX);
    let save_to = a
        .checkpoint
        .as_ref()
        .map(|p| output_path(a, p, spec.seed, "json"));
    let resumed = match resume_path(a, spec.seed) {
        Some(path) => {
            let c = Checkpoint::<EpisodeMetrics>::load(&path, Some(spec))
                .map_err(|e| failure("--resume-from", &e))?;
            if c.state.episodes_done > episodes {
                return Err(format!(
                    "--resume-from {}: the checkpoint is at episode {}, past --episodes {episodes}",
                    path.display(),
                    c.state.episodes_done
                )
                .into());
            }
            Some((c.state, path))
        }
        None => None,
    };
    let save = |state: Result<sk_facl::RunState<EpisodeMetrics>, CheckpointError>,
                path: &Path|
     -> Result<(), Failure> {
        let state = state.map_err(|e| failure("--checkpoint", &e))?;
        Checkpoint::new(spec.clone(), state)
            .save(path)
            .map_err(|e| failure("--checkpoint", &e))
    };
    let next = |done: usize| done.saturating_add(every - done % every).min(episodes);
    let named = |e: CheckpointError, path: &Path| {
        failure("--resume-from", &e.named(&path.display().to_string()))
    };
    match &spec.guard {
        Some(guard) => {
            let mut trainer = match resumed {
                Some((state, path)) => GuardedTrainer::restore(&config, guard, state, agent)
                    .map_err(|e| named(e, &path))?,
                None => GuardedTrainer::new(agent, game, &config, guard, &MissScore)?,
            };
            loop {
                let until = next(trainer.trainer().done());
                trainer.advance(agent, game, until, &MissScore, &mut progress)?;
                if let Some(path) = &save_to {
                    save(trainer.save(agent), path)?;
                }
                if trainer.trainer().done() >= episodes {
                    break;
                }
            }
            let (report, decision) = trainer.finish(agent, game, &MissScore)?;
            Ok((report, Some(decision)))
        }
        None => {
            let mut trainer = match resumed {
                Some((state, path)) => {
                    Trainer::restore(&config, state, agent).map_err(|e| named(e, &path))?
                }
                None => Trainer::new(agent, game, &config)?,
            };
            loop {
                let until = next(trainer.done());
                trainer.advance(agent, game, until, &mut progress)?;
                if let Some(path) = &save_to {
                    save(trainer.save(agent), path)?;
                }
                if trainer.done() >= episodes {
                    break;
                }
            }
            Ok((trainer.into_report(), None))
        }
    }
}

/// The specification of seed `seed`'s run.
pub(crate) fn spec(
    name: &str,
    scenario: &skfacl_pursuit_game::Scenario,
    (method, guide, learning): (sk_facl::Method, sk_facl::Guide, sk_facl::LearningConfig),
    seed: u64,
    eval_every: Option<usize>,
    guard: Option<GuardParams>,
) -> RunSpec {
    RunSpec {
        scenario_name: name.to_owned(),
        scenario: scenario.clone(),
        method,
        guide,
        learning,
        seed,
        eval_every,
        guard,
    }
}
