"""SK-FACL and pure FACL, the Rust trainer through the command line
(``skfacl train --json``), and knowledge control's reference scores
(``skfacl simulate``)."""

from __future__ import annotations

import json
import subprocess
import tempfile
import time
from pathlib import Path

import numpy as np

import skfacl

from .games import PURSUERS, Game
from .records import Curve


class Cli:
    def __init__(self, path: Path):
        if not path.is_file():
            raise SystemExit(
                f"--cli {path}: no skfacl binary there (cargo build --release builds it)"
            )
        self.path = path

    def json(self, *args) -> dict:
        done = subprocess.run(
            [str(self.path), *args, "--json"], capture_output=True, text=True
        )
        if done.returncode != 0:
            raise SystemExit(f"{self.path} {' '.join(args)} failed: {done.stderr.strip()}")
        return json.loads(done.stdout)


def method_args(method: str, game: Game) -> list:
    """SK-FACL, or pure FACL over the line of sight; the duel's evader has no line
    of sight of its own (its line of sight to the goal is its guide), so its pure
    FACL learns over the absolute base, as in docs/two-sided.md."""
    if method == "sk-facl":
        # The duel's evader corrects the goal-seeking guide, the one the residual
        # PPO corrects (the package's evader_0), not the evader's default guide.
        guide = ["--guide", "pure-pursuit"] if game.metric == "payoff" else []
        return ["--method", "sk-facl", *guide]
    return ["--method", "facl", "--facl-base", "abs" if game.metric == "payoff" else "los"]


def train_rust(cli: Cli, game: Game, method: str, seed: int, episodes: int, eval_every: int,
               scenario_path: str, checkpoints: list) -> tuple[Curve, dict]:
    """``skfacl train`` (default configuration, unguarded: the learner as trained,
    as PPO is) with greedy evaluations every ``eval_every`` episodes (the last at
    the largest multiple of ``eval_every``, which is the curve's end). On the
    turning game the command line evaluates one behaviour only, so each point of
    the curve is a separate run of that many episodes (the same seed trains the
    same prefix), saved and played on the held-out behaviours."""
    common = ["--seed", str(seed), "--no-guard", "--config", "default", "--quiet"] + method_args(method, game)
    curve = Curve()
    start = time.perf_counter()
    if game.name == "turning":
        with tempfile.TemporaryDirectory() as tmp:
            for n in checkpoints:
                path = Path(tmp) / f"policy-{n}.json"
                t0 = time.perf_counter()
                if n == 0:
                    cli.json("train", "--scenario", scenario_path, "--episodes", "1",
                             "--save", str(path), *common)
                    policy = None
                else:
                    cli.json("train", "--scenario", scenario_path, "--episodes", str(n),
                             "--save", str(path), *common)
                    policy = skfacl.load_policy(str(path))
                misses = [[] for _ in PURSUERS]
                for s in game.eval_seeds:
                    if policy is None:
                        result = None
                    else:
                        result = policy.simulate(scenario=scenario_path, seed=s)
                    if result is None:
                        result = kc_simulate(cli, game, scenario_path, s)
                    for j, p in enumerate(result["pursuers"]):
                        misses[j].append(p["min_distance"])
                parts = [float(np.mean(m)) for m in misses]
                curve.add(n, n * 200, time.perf_counter() - t0, float(np.mean(parts)), parts)
        return curve, {"wall_s": time.perf_counter() - start}
    if game.name == "case2":
        out = cli.json("train", "--preset", "case2", "--episodes", str(episodes),
                       "--eval-every", str(eval_every), *common)
        for ev in out["evaluations"]:
            parts = [p["min_distance"] for p in ev["pursuers"]]
            curve.add(ev["episode"], ev["episode"] * 200, 0.0, float(np.mean(parts)), parts)
    else:
        out = cli.json("train", "--preset", "duel", "--side", "evader", "--opponent", "kc",
                       "--episodes", str(episodes), "--eval-every", str(eval_every), *common)
        # Duel episodes end at the goal or a capture: the environment steps of an
        # evaluation point are counted at the run's mean episode length.
        per_episode = out["steps"] / max(1, out["episodes"])
        for ev in out["evaluations"]:
            payoff = ev["evader"]["payoff"]
            curve.add(ev["episode"], round(ev["episode"] * per_episode), 0.0, payoff, [payoff])
    wall = time.perf_counter() - start
    return curve, {"wall_s": wall}


def kc_simulate(cli: Cli, game: Game, scenario_path: str, seed: int) -> dict:
    return cli.json("simulate", "--scenario", scenario_path, "--method", "kc", "--seed", str(seed))


def kc_reference(cli: Cli, game: Game, scenario_path: str, seeds: list) -> list:
    """Knowledge control's score parts on the evaluation episodes."""
    if game.metric == "payoff":
        payoff = cli.json("simulate", "--preset", "duel", "--method", "kc")["evader"]["payoff"]
        return [payoff]
    misses = [[] for _ in PURSUERS]
    for s in seeds:
        if game.name == "turning":
            result = kc_simulate(cli, game, scenario_path, s)
        else:
            result = cli.json("simulate", "--preset", "case2", "--method", "kc", "--seed", str(s))
        for j, p in enumerate(result["pursuers"]):
            misses[j].append(p["min_distance"])
    return [float(np.mean(m)) for m in misses]
