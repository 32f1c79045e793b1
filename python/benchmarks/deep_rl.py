"""Deep-RL baselines beside SK-FACL: PPO with and without the guide, on the same games.

    pip install "./python[baselines]"
    python python/benchmarks/deep_rl.py                 # docs/data/baselines.json, docs/figures/baselines.png
    python python/benchmarks/deep_rl.py --quick         # a few hundred steps per method (CI)
    python python/benchmarks/deep_rl.py --search        # the hyperparameter search, tune's budget

PPO is skrl's (JAX backend, CPU): IPPO for the pursuers, one independent learner
per agent, on the package's PettingZoo environment through skrl's own PettingZoo
wrapper. Many copies of ``skfacl.parallel_env`` are stepped as one batch
(``BatchParallelEnv``), which the wrapper reads through its ``num_envs``.

Rows (``--rows``), each for ``--seeds`` learning seeds:

- ``case2``: both pursuers learn; ``ppo-residual`` (``action="correction"``, the
  policy's last layer zero-initialised: it starts as knowledge control) and
  ``ppo-scratch`` (``action="heading"``, the library's default initialisation);
  ``sk-facl`` and ``facl`` from ``skfacl train --json`` (the Rust trainer).
- ``turning``: trained on Case 2's start with a random evader per episode (a
  straight line, scripted turns or a smart evader), greedy on the 100 held-out
  behaviours of ``skfacl turning`` (resets 1,000,000 + k); ``ppo-residual``,
  ``sk-facl``, ``facl``.
- ``duel-evader``: the duel's evader learns against knowledge-control pursuers
  (residual on its goal-seeking guide); ``ppo-residual``, ``sk-facl``, ``facl``.

Every method is evaluated greedily (the policy's mean action; FACL without
exploration) every ``eval_every`` training episodes on the same episodes. Writes a
list of records (``method``, ``game``, ``seed``, ``episodes_to_0.7kc``,
``episodes_to_0.5kc``, ``final``, ``best``, ``env_steps``, ``wall_s``, the curve,
...) and a learning-curve figure, both atomically.
"""

from __future__ import annotations

import os

# CPU only, one compute thread: the machine is shared, and one thread keeps a
# seed's run deterministic. Set before JAX is imported.
os.environ.setdefault("JAX_PLATFORMS", "cpu")
os.environ.setdefault(
    "XLA_FLAGS", "--xla_cpu_multi_thread_eigen=false intra_op_parallelism_threads=1"
)

import argparse
import dataclasses
import json
import math
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

# The parts live in the package beside this file (also when a test loads this
# file by its path).
sys.path.insert(0, str(Path(__file__).resolve().parent))

from _deep_rl.games import TURNING_SCENARIO, BatchParallelEnv, make_games  # noqa: E402
from _deep_rl.ppo import (  # noqa: E402
    PpoParams,
    agent_lib,
    build_ippo,
    initial_log_std,
    random_candidates,
    train_ppo,
)
from _deep_rl.records import Curve, first_at, record, search_score  # noqa: E402
from _deep_rl.report import (  # noqa: E402
    figure,
    search_markdown,
    summary_markdown,
    versions,
    write_atomic,
)
from _deep_rl.rust import Cli, kc_reference, train_rust  # noqa: E402

#: What python/tests/test_baselines.py reads from this file, besides ``main``.
__all__ = [
    "BatchParallelEnv",
    "Curve",
    "PpoParams",
    "agent_lib",
    "build_ippo",
    "first_at",
    "main",
    "search_score",
]

REPO = Path(__file__).resolve().parents[2]


@dataclasses.dataclass(frozen=True)
class Budget:
    """Training episodes and evaluation periods per game."""

    ppo_episodes: dict
    rust_episodes: dict
    #: PPO is evaluated once per batch of episodes (every copy ends together in
    #: Case 2), the Rust trainer every ``rust_eval_every`` episodes.
    ppo_eval_every: int
    rust_eval_every: int
    turning_checkpoints: list
    ppo: PpoParams


FULL = Budget(
    ppo_episodes={"case2": 5120, "turning": 2560, "duel-evader": 10240},
    rust_episodes={"case2": 50_000, "turning": 50_000, "duel-evader": 50_000},
    ppo_eval_every=256,
    rust_eval_every=64,
    turning_checkpoints=[0, 64, 128, 256, 512, 1024, 2048, 2560, 5120, 10240, 25600, 50000],
    ppo=PpoParams(num_envs=256),
)
QUICK = Budget(
    ppo_episodes={"case2": 4, "turning": 4, "duel-evader": 4},
    rust_episodes={"case2": 64, "turning": 64, "duel-evader": 64},
    ppo_eval_every=2,
    rust_eval_every=16,
    turning_checkpoints=[0, 32, 64],
    ppo=PpoParams(num_envs=4),
)


def run(args):
    budget = QUICK if args.quick else FULL
    params = budget.ppo
    if args.ppo_candidate:
        # A candidate of the search (the same draws as --search --trials), with the
        # run's number of copies.
        draws = random_candidates(max(args.trials + 1, args.ppo_candidate), seed=0)
        params = dataclasses.replace(draws[args.ppo_candidate], num_envs=params.num_envs)
    cli = Cli(Path(args.cli))
    with tempfile.TemporaryDirectory() as tmp:
        scenario_path = str(Path(tmp) / "turning.toml")
        Path(scenario_path).write_text(TURNING_SCENARIO)
        games = make_games(args.quick, scenario_path)
        records = []
        for g in args.rows:
            game = games[g]
            reference = kc_reference(cli, game, scenario_path, game.eval_seeds)
            methods = ["sk-facl", "facl", "ppo-residual"] + (["ppo-scratch"] if g == "case2" else [])
            methods = [m for m in methods if args.methods is None or m in args.methods]
            for method in methods:
                for seed in range(args.seeds):
                    t0 = time.perf_counter()
                    if method.startswith("ppo"):
                        curve, timing = train_ppo(
                            game, method, seed, budget.ppo_episodes[g], budget.ppo_eval_every, params
                        )
                        extra = {
                            "learner": "skrl IPPO (JAX, CPU)",
                            "hyperparameters": dataclasses.asdict(params)
                            | {"initial_std_used": math.exp(initial_log_std(params, method == "ppo-residual"))},
                            "wall_s": round(timing["wall_s"], 1),
                            "training_s": round(timing["training_s"], 1),
                            "env_steps_per_s": round(curve.env_steps[-1] / timing["training_s"], 1),
                        }
                    else:
                        curve, timing = train_rust(
                            cli, game, method, seed, budget.rust_episodes[g], budget.rust_eval_every,
                            scenario_path, budget.turning_checkpoints,
                        )
                        extra = {
                            "learner": "skfacl train (Rust), default configuration, unguarded",
                            "wall_s": round(timing["wall_s"], 1),
                        }
                    rec = record(game, method, seed, curve, reference, extra)
                    records.append(rec)
                    print(
                        f"{g:12s} {method:13s} seed {seed}: final {rec['final']:.1f} best {rec['best']:.1f} "
                        f"to 0.7kc {rec['episodes_to_0.7kc']} to 0.5kc {rec['episodes_to_0.5kc']} "
                        f"({time.perf_counter() - t0:.1f} s)",
                        file=sys.stderr,
                    )
    return records


def run_search(args) -> list:
    """The hyperparameter search on Case 2 with ``skfacl tune``'s budget rule: the
    same number of candidates (the library's defaults and ``trials + 1`` random
    draws, against tune's paper, default and ``trials`` random configurations),
    seeds and training episodes for every method, scored by tune's score (the mean
    over seeds and pursuers of the worse of the final greedy miss and the worst of
    the last quarter of evaluations; about 20 evaluations per run). SK-FACL and
    pure FACL are searched by ``skfacl tune`` itself with the same numbers."""
    cli = Cli(Path(args.cli))
    games = make_games(args.quick, "unused.toml")
    game = games["case2"]
    candidates = random_candidates(args.trials + 1, seed=0)
    # About 20 evaluations per run, as tune's: one batch of copies per evaluation.
    num_envs = max(2, min(256, args.search_episodes // 20))
    results = []
    for method in ["ppo-residual", "ppo-scratch"]:
        for index, candidate in enumerate(candidates):
            candidate = dataclasses.replace(candidate, num_envs=num_envs)
            scores, finals, wall = [], [], 0.0
            for seed in range(args.search_seeds):
                curve, timing = train_ppo(game, method, seed, args.search_episodes, num_envs, candidate)
                scores.append(search_score(curve, game.metric))
                finals.append(curve.score[-1])
                wall += timing["wall_s"]
            results.append({
                "method": method,
                "candidate": index,
                "hyperparameters": dataclasses.asdict(candidate)
                | {"initial_std_used": math.exp(initial_log_std(candidate, method == "ppo-residual"))},
                "score": float(np.mean(scores)),
                "mean_final": float(np.mean(finals)),
                "wall_s": round(wall, 1),
            })
            print(f"search {method} candidate {index}: score {results[-1]['score']:.1f} "
                  f"final {results[-1]['mean_final']:.1f} ({wall:.0f} s)", file=sys.stderr)
    with tempfile.TemporaryDirectory() as tmp:
        done = subprocess.run(
            [str(cli.path), "tune", "--trials", str(args.trials), "--episodes", str(args.search_episodes),
             "--seeds", str(args.search_seeds), "--out", tmp, "--quiet"],
            capture_output=True, text=True,
        )
        if done.returncode != 0:
            raise SystemExit(f"skfacl tune failed: {done.stderr.strip()}")
        tuned = json.loads((Path(tmp) / "tune.json").read_text())
    for row in tuned:
        results.append({
            "method": {"sk-facl": "sk-facl", "facl-los": "facl", "facl-abs": "facl-abs"}.get(row["method"], row["method"]),
            "candidate": row["candidate"],
            "hyperparameters": row["config"],
            "score": row["score"],
            "mean_final": row["mean_final"],
        })
    return results


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="a few hundred steps per method (CI)")
    parser.add_argument("--seeds", type=int, default=None, help="learning seeds per row (default 3; 1 with --quick)")
    parser.add_argument("--rows", nargs="+", default=["case2", "turning", "duel-evader"],
                        choices=["case2", "turning", "duel-evader"])
    parser.add_argument("--cli", default=str(REPO / "target" / "release" / "skfacl"),
                        help="the skfacl binary (default: target/release/skfacl)")
    parser.add_argument("--out", default=None, help="records (default docs/data/baselines.json)")
    parser.add_argument("--figure", default=None, help="figure (default docs/figures/baselines.png)")
    parser.add_argument("--methods", nargs="+", default=None,
                        choices=["sk-facl", "facl", "ppo-residual", "ppo-scratch"],
                        help="only these methods (default: every method of each row)")
    parser.add_argument("--ppo-candidate", type=int, default=0,
                        help="PPO's hyperparameters: this candidate of the search (default 0: skrl's defaults)")
    parser.add_argument("--tables-from", default=None, metavar="RECORDS",
                        help="write the tables (RECORDS with .md) and the figure from a records file, without training")
    parser.add_argument("--search", action="store_true",
                        help="run the hyperparameter search instead (docs/data/baselines_search.json)")
    parser.add_argument("--trials", type=int, default=24,
                        help="search: random candidates as skfacl tune counts them (default 24: 26 candidates)")
    parser.add_argument("--search-episodes", type=int, default=3000,
                        help="search: training episodes per candidate and seed (default 3000, as tune)")
    parser.add_argument("--search-seeds", type=int, default=2, help="search: seeds per candidate (default 2)")
    args = parser.parse_args(argv)
    for name in ["trials", "search_episodes", "search_seeds", "ppo_candidate"]:
        if getattr(args, name) < (0 if name in ("trials", "ppo_candidate") else 1):
            parser.error(f"--{name.replace('_', '-')} {getattr(args, name)}: too small")
    if args.seeds is None:
        args.seeds = 1 if args.quick else 3
    if args.seeds < 1:
        parser.error(f"--seeds {args.seeds}: expected at least 1")
    start = time.perf_counter()
    print("versions: " + ", ".join(f"{k} {v}" for k, v in versions().items()), file=sys.stderr)
    if args.tables_from:
        # The tables and the figure again from a records file, without training.
        records = json.loads(Path(args.tables_from).read_text())
        out = Path(args.tables_from)
        if records and "score" in records[0] and "candidate" in records[0]:
            write_atomic(out.with_suffix(".md"), (search_markdown(records) + "\n").encode())
            print(f"wrote {out.with_suffix('.md')}", file=sys.stderr)
            return
        fig = Path(args.figure) if args.figure else REPO / "docs" / "figures" / "baselines.png"
        write_atomic(out.with_suffix(".md"), (summary_markdown(records, args.quick) + "\n").encode())
        print(f"wrote {out.with_suffix('.md')}", file=sys.stderr)
        figure(records, fig)
        print(f"wrote {fig}", file=sys.stderr)
        return
    if args.search:
        results = run_search(args)
        out = Path(args.out) if args.out else REPO / "docs" / "data" / "baselines_search.json"
        write_atomic(out, (json.dumps(results, indent=1) + "\n").encode())
        print(f"wrote {out}", file=sys.stderr)
        write_atomic(out.with_suffix(".md"), (search_markdown(results) + "\n").encode())
        print(f"wrote {out.with_suffix('.md')}", file=sys.stderr)
        print(f"total {time.perf_counter() - start:.1f} s", file=sys.stderr)
        return
    records = run(args)
    out = Path(args.out) if args.out else REPO / "docs" / "data" / "baselines.json"
    fig = Path(args.figure) if args.figure else REPO / "docs" / "figures" / "baselines.png"
    write_atomic(out, (json.dumps(records, indent=1) + "\n").encode())
    print(f"wrote {out}", file=sys.stderr)
    tables = out.with_suffix(".md")
    write_atomic(tables, (summary_markdown(records, args.quick) + "\n").encode())
    print(f"wrote {tables}", file=sys.stderr)
    figure(records, fig)
    print(f"wrote {fig}", file=sys.stderr)
    print(f"total {time.perf_counter() - start:.1f} s", file=sys.stderr)


if __name__ == "__main__":
    main()
