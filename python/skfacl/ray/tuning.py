"""Ray Tune over the incremental trainer: ASHA early stopping and population-based
training of the learning parameters (``skfacl.ray.tune``, defined here and imported
by ``skfacl.ray`` when first asked for, so that sweeps need no Ray Tune).

Each trial is one :class:`skfacl.Trainer` run, advanced ``report_every`` episodes per
Tune iteration; after each it reports its score and a checkpoint (the trainer's
checkpoint file, ``Trainer.save``), and a trial that Tune pauses, moves to another node
or restarts after a failure goes on from that file with the same bits. Population-based
training's exploit step copies another trial's checkpoint; its explore step goes on
from it with perturbed learning parameters through ``Trainer.with_learning``, which
checks them and records them in the run's configuration.

The score is the one ``skfacl tune`` ranks by, for one learning seed: the mean over
pursuers of the larger of the latest greedy evaluation's sampled minimum distance and
the worst one over the last quarter of the greedy evaluations so far (lower is
better). Greedy evaluations fly the policy without exploration and do not train, so
the score is not the training curve's. A trial of ``episodes`` episodes with
``report_every = episodes // 20`` (the default) scores, at its end, exactly what
``skfacl tune --seeds 1 --episodes EPISODES`` scores for the same configuration.
"""

from __future__ import annotations

import json
import math
import os
import random
import tempfile
from dataclasses import dataclass, field
from pathlib import Path

import ray
from ray import tune as _tune
from ray.tune.schedulers import ASHAScheduler, PopulationBasedTraining
from ray.tune.search import BasicVariantGenerator

from .._checks import integer
from .._training import Trainer

__all__ = ["LEARNING_PARAMETERS", "DEFAULT_SPACE", "TuneReport", "score", "trainable", "tune"]

#: The learning parameters a trial may tune (``Trainer.with_learning``'s).
LEARNING_PARAMETERS = ("critic_rate", "actor_rate", "sigma", "gamma")

#: The values ``skfacl tune``'s random search draws the rates, ``sigma`` and ``gamma``
#: from (its actor rate is the critic's times 1/4, 1/2 or 1; here the actor's rate is
#: drawn from the same values as the critic's).
DEFAULT_SPACE = {
    "critic_rate": [0.002, 0.005, 0.01, 0.02, 0.05, 0.1, 0.2],
    "actor_rate": [0.002, 0.005, 0.01, 0.02, 0.05, 0.1, 0.2],
    "sigma": [0.01, 0.02, 0.05, 0.1, 0.2],
    "gamma": [0.9, 0.95, 0.99, 1.0],
}

CHECKPOINT_FILE = "trainer.json"
# How often the parameters of the run a checkpoint holds changed on its way there.
CHANGES_FILE = "changes.json"


def score(evaluations: list) -> dict:
    """The metrics of a run's greedy evaluations so far (``Trainer.train``'s result):
    ``score`` (``skfacl tune``'s rule, see the module), ``miss`` (the latest evaluation's
    mean sampled minimum distance over pursuers) and ``miss_exact`` (its exact closest
    approach)."""
    if not evaluations:
        raise ValueError("evaluations: none yet (give the trainer eval_every)")
    last = evaluations[-1]["pursuers"]
    tail = evaluations[len(evaluations) * 3 // 4 :]
    worst = [
        max([p["min_distance"]] + [e["pursuers"][i]["min_distance"] for e in tail])
        for i, p in enumerate(last)
    ]
    mean = lambda v: sum(v) / len(v)  # noqa: E731
    return {
        "score": mean(worst),
        "miss": mean([p["min_distance"] for p in last]),
        "miss_exact": mean([p["min_distance_exact"] for p in last]),
    }


def _learning(config: dict) -> dict:
    return {k: float(config[k]) for k in LEARNING_PARAMETERS if k in config}


def _changed(trainer: Trainer, values: dict) -> dict:
    facl = trainer.spec["learning"]["facl"]
    return {k: v for k, v in values.items() if facl[k] != v}


def _start(options: dict, values: dict) -> Trainer:
    """A new run of ``options`` with the learning ``values``: the named configuration
    itself when they are its own (so a trial of fixed parameters is ``skfacl train``)."""
    trainer = Trainer(**options)
    change = _changed(trainer, values)
    if not change:
        return trainer
    learning = trainer.spec["learning"]
    learning["facl"] = {**learning["facl"], **change}
    return Trainer(**{**options, "config": learning})


def trainable(config: dict) -> None:
    """The Tune trainable (function API): trains ``config["episodes"]`` episodes of the
    run ``config["trainer"]`` (``Trainer``'s keywords) with the learning parameters of
    ``config`` (any of ``LEARNING_PARAMETERS``), ``config["report_every"]`` episodes
    per report; goes on from ``tune.get_checkpoint()`` when Tune gives one, with the
    parameters of ``config`` if they changed (population-based training's explore).
    A run whose training fails (a diverged learner) reports a score of infinity, as
    ``skfacl tune`` scores it, and ends."""
    options = dict(config["trainer"])
    episodes = integer("episodes", config["episodes"], minimum=1)
    every = integer("report_every", config["report_every"], minimum=1)
    values = _learning(config)
    checkpoint = _tune.get_checkpoint()
    changes = 0
    if checkpoint is None:
        trainer = _start(options, values)
    else:
        with checkpoint.as_directory() as folder:
            trainer = Trainer.load(Path(folder) / CHECKPOINT_FILE)
            changes = json.loads((Path(folder) / CHANGES_FILE).read_text())["changes"]
        change = _changed(trainer, values)
        if change:
            trainer = trainer.with_learning(**change)
            changes += 1
    while trainer.episodes_done < episodes:
        try:
            evaluations = trainer.train(min(every, episodes - trainer.episodes_done))
        except RuntimeError as e:
            # A diverged learner: a bad configuration, not a failed search. It scores
            # infinity, as in skfacl tune, and the trial ends.
            _tune.report(
                {
                    "score": math.inf,
                    "miss": math.inf,
                    "miss_exact": math.inf,
                    "episodes": trainer.episodes_done,
                    "node": ray.get_runtime_context().get_node_id(),
                    "changes": changes,
                    "diverged": str(e),
                    **values,
                }
            )
            return
        metrics = {
            **score(evaluations),
            "episodes": trainer.episodes_done,
            "node": ray.get_runtime_context().get_node_id(),
            "changes": changes,
            **values,
        }
        with tempfile.TemporaryDirectory(prefix="skfacl-trial-") as folder:
            trainer.save(Path(folder) / CHECKPOINT_FILE)
            (Path(folder) / CHANGES_FILE).write_text(json.dumps({"changes": changes}))
            _tune.report(metrics, checkpoint=_tune.Checkpoint.from_directory(folder))


@dataclass
class TuneReport:
    """What :func:`tune` found."""

    #: The best trial's learning parameters.
    best_config: dict
    #: Its last metrics (``score``, ``miss``, ``miss_exact``, ``episodes``).
    best_metrics: dict
    #: Its last checkpoint file, loadable with ``Trainer.load`` (in ``storage_path``).
    best_checkpoint: str | None
    #: Training episodes run by all trials together.
    episodes: int
    #: Every trial's last metrics (and ``node``, the Ray node it last ran on) with its
    #: learning parameters, and ``changes``: how often the parameters of its run
    #: changed on the way (PBT's explore, counted along the copied checkpoints).
    trials: list = field(default_factory=list)


def _space(space) -> dict:
    space = DEFAULT_SPACE if space is None else space
    if not isinstance(space, dict) or not space:
        raise ValueError("space: expected a dict of learning parameter -> list of values")
    for name, values in space.items():
        if name not in LEARNING_PARAMETERS:
            raise ValueError(
                f"space: {name!r} is not a learning parameter ({', '.join(LEARNING_PARAMETERS)})"
            )
        if (
            not isinstance(values, (list, tuple))
            or not values
            or not all(
                isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)
                for v in values
            )
        ):
            raise ValueError(f"space: {name}: expected a non-empty list of numbers, got {values!r}")
    return {k: [float(v) for v in vs] for k, vs in space.items()}


def tune(
    scheduler: str = "asha",
    *,
    num_samples: int = 8,
    episodes: int = 3000,
    report_every: int | None = None,
    space: dict | None = None,
    seed: int = 0,
    grace_period: int | None = None,
    reduction_factor: int = 3,
    perturbation_interval: int | None = None,
    address: str | None = None,
    storage_path: str | os.PathLike | None = None,
    name: str | None = None,
    cpus_per_trial: float = 1,
    max_concurrent_trials: int | None = None,
    time_budget_s: float | None = None,
    **trainer_options,
) -> TuneReport:
    """Tunes the learning parameters of a training run on Ray Tune.

    - ``scheduler``: ``"asha"`` (asynchronous successive halving: a trial stops early
      when its score at a rung is not in the best ``1/reduction_factor`` so far; first
      rung at ``grace_period`` episodes, default ``4 * report_every``) or ``"pbt"``
      (population-based training, synchronous: every ``perturbation_interval``
      episodes, default ``5 * report_every``, the worst quarter of the trials copy
      a checkpoint of the best quarter and go on with perturbed parameters: each
      moves to a neighbouring value of its list in ``space``, or is drawn anew with
      probability 1/4).
    - ``num_samples`` trials, each drawn from ``space`` (a dict of learning parameter
      to list of values, default ``DEFAULT_SPACE``; a parameter not in it keeps the
      configuration's value) with the search seed ``seed``; each trains at most
      ``episodes`` episodes, reporting every ``report_every`` (default
      ``episodes // 20``, at least 1). PBT's perturbations draw from Python's
      ``random`` module, which ``tune`` seeds with ``seed``.
    - ``trainer_options``: the run, as ``skfacl.Trainer``'s keywords (``preset``,
      ``method``, ``seed``, ``config``, ``guard``, scenario options...). The default
      is ``skfacl tune``'s run: ``preset="case2"`` (without ``preset`` or
      ``scenario``; a scenario file must be where every node finds it),
      ``guard=False``; ``eval_every`` is ``report_every``.
    - ``address``: the Ray cluster (``ray.init``'s; default: a running cluster or a
      local one); ``storage_path``: where the trials' checkpoints go (default a
      temporary folder; on a cluster of several machines, a folder every node sees
      or a cloud URI), ``name`` the experiment's folder in it.
    - ``cpus_per_trial``, ``max_concurrent_trials``: the resources of a trial and how
      many run at once; ``time_budget_s``: Tune stops every trial after this many
      seconds (their last reports stand).

    Every trial's run is deterministic given its parameters over time: a trial whose
    parameters never change is ``skfacl train`` with them. Which trials ASHA stops
    and which PBT copies can depend on the order in which trials report when several
    run at once.
    """
    if scheduler not in ("asha", "pbt"):
        raise ValueError(f'scheduler: {scheduler!r} is not "asha" or "pbt"')
    num_samples = integer("num_samples", num_samples, minimum=1)
    episodes = integer("episodes", episodes, minimum=1)
    if report_every is None:
        report_every = max(episodes // 20, 1)
    report_every = integer("report_every", report_every, minimum=1)
    seed = integer("seed", seed)
    space = _space(space)
    for option, value in (("cpus_per_trial", cpus_per_trial), ("time_budget_s", time_budget_s)):
        if value is None and option == "time_budget_s":
            continue
        if (
            isinstance(value, bool)
            or not isinstance(value, (int, float))
            or not math.isfinite(value)
            or value <= 0
        ):
            raise ValueError(f"{option}: expected a positive number, got {value!r}")
    if max_concurrent_trials is not None:
        max_concurrent_trials = integer("max_concurrent_trials", max_concurrent_trials, minimum=1)
    if trainer_options.get("method") == "kc":
        raise ValueError("method: kc has no learner, so no learning parameters to tune")
    options = {"guard": False, **trainer_options, "eval_every": report_every}
    if options.get("preset") is None and options.get("scenario") is None:
        options["preset"] = "case2"
    if options.get("scenario") is not None:
        # The trials run in folders of their own, on any node.
        options["scenario"] = os.path.abspath(os.fspath(options["scenario"]))
    if "eval_every" in trainer_options:
        raise ValueError(
            "eval_every: a trial is evaluated every report_every episodes; give report_every"
        )
    # The options are checked here, before any trial starts.
    Trainer(**options)

    if scheduler == "asha":
        grace = integer(
            "grace_period", 4 * report_every if grace_period is None else grace_period, minimum=1
        )
        reduction = integer("reduction_factor", reduction_factor, minimum=2)
        chosen = ASHAScheduler(
            time_attr="episodes",
            max_t=episodes,
            grace_period=min(grace, episodes),
            reduction_factor=reduction,
        )
    else:
        interval = integer(
            "perturbation_interval",
            5 * report_every if perturbation_interval is None else perturbation_interval,
            minimum=1,
        )
        # PBT's explore draws from Python's random module, in this process.
        random.seed(seed)
        chosen = PopulationBasedTraining(
            time_attr="episodes",
            perturbation_interval=interval,
            hyperparam_mutations={k: list(v) for k, v in space.items()},
            quantile_fraction=0.25,
            resample_probability=0.25,
            synch=True,
        )

    if not ray.is_initialized():
        ray.init(address=address, log_to_driver=False, configure_logging=False)
    if storage_path is None:
        storage_path = tempfile.mkdtemp(prefix="skfacl-tune-")
    storage_path = os.fspath(storage_path)
    if "://" not in storage_path:
        storage_path = os.path.abspath(storage_path)

    param_space = {
        "trainer": options,
        "episodes": episodes,
        "report_every": report_every,
        **{k: _tune.choice(v) for k, v in space.items()},
    }
    tuner = _tune.Tuner(
        _tune.with_resources(trainable, {"cpu": cpus_per_trial}),
        param_space=param_space,
        tune_config=_tune.TuneConfig(
            metric="score",
            mode="min",
            scheduler=chosen,
            num_samples=num_samples,
            search_alg=BasicVariantGenerator(random_state=seed),
            max_concurrent_trials=max_concurrent_trials,
            time_budget_s=time_budget_s,
            # A trial that PBT restarts from a checkpoint keeps its worker process.
            reuse_actors=scheduler == "pbt",
        ),
        run_config=_tune.RunConfig(
            name=name,
            storage_path=storage_path,
            verbose=0,
            # PBT copies checkpoints of other trials from the past: it keeps them all.
            checkpoint_config=_tune.CheckpointConfig(
                num_to_keep=2 if scheduler == "asha" else None
            ),
            failure_config=_tune.FailureConfig(max_failures=2),
        ),
    )
    results = tuner.fit()
    errors = [r.error for r in results if r.error is not None]
    if errors:
        raise RuntimeError(f"{len(errors)} of {len(results)} trials failed; the first: {errors[0]}")
    keys = ("score", "miss", "miss_exact", "episodes", "node", "changes")
    trials = [{**{k: r.config[k] for k in space}, **{k: r.metrics[k] for k in keys}} for r in results]
    best = results.get_best_result(metric="score", mode="min", scope="last")
    checkpoint = None
    if best.checkpoint is not None:
        checkpoint = os.path.join(best.checkpoint.path, CHECKPOINT_FILE)
    return TuneReport(
        best_config={k: best.config[k] for k in space},
        best_metrics={k: best.metrics[k] for k in ("score", "miss", "miss_exact", "episodes")},
        best_checkpoint=checkpoint,
        episodes=_episodes_run(results),
        trials=trials,
    )


def _episodes_run(results) -> int:
    """Episodes trained by all trials together: the sum of their last episode counts.
    A trial that ASHA stops trained its count; a trial that synchronous PBT makes copy
    another's checkpoint does so at the same episode count as its own, so its count
    is the episodes trained for it (the copied ones were the other trial's)."""
    return sum(int(r.metrics["episodes"]) for r in results)
