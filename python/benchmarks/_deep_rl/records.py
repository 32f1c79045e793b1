"""A training run's greedy evaluations (``Curve``) and what is read from them:
the episodes to a fraction of knowledge control, the record of a run, the
search's score."""

from __future__ import annotations

import dataclasses

import numpy as np

from .games import Game


@dataclasses.dataclass
class Curve:
    """Greedy evaluations along a training run."""

    episodes: list = dataclasses.field(default_factory=list)
    env_steps: list = dataclasses.field(default_factory=list)
    wall_s: list = dataclasses.field(default_factory=list)
    score: list = dataclasses.field(default_factory=list)
    parts: list = dataclasses.field(default_factory=list)

    def add(self, episodes, env_steps, wall_s, score, parts):
        self.episodes.append(int(episodes))
        self.env_steps.append(int(env_steps))
        self.wall_s.append(round(float(wall_s), 3))
        self.score.append(float(score))
        self.parts.append([float(p) for p in parts])


def first_at(curve: Curve, reference: list, fraction: float, metric: str):
    """The first evaluated episode count at which every part is at most
    ``fraction`` x the reference's (misses), or at least ``1 / fraction`` x it
    (the evader's payoff, which it maximises); None if never."""
    for episodes, parts in zip(curve.episodes, curve.parts):
        if metric == "payoff":
            ok = all(p >= r / fraction for p, r in zip(parts, reference))
        else:
            ok = all(p <= fraction * r for p, r in zip(parts, reference))
        if ok:
            return episodes
    return None


def record(game: Game, method: str, seed: int, curve: Curve, reference: list, extra: dict) -> dict:
    better = max if game.metric == "payoff" else min
    return {
        "method": method,
        "game": game.name,
        "seed": seed,
        "metric": "payoff" if game.metric == "payoff" else "mean sampled miss over pursuers",
        "kc": float(np.mean(reference)),
        "kc_parts": [float(r) for r in reference],
        "eval_episodes": len(game.eval_seeds),
        "episodes_to_0.7kc": first_at(curve, reference, 0.7, game.metric),
        "episodes_to_0.5kc": first_at(curve, reference, 0.5, game.metric),
        "final": curve.score[-1],
        "final_parts": curve.parts[-1],
        "best": better(curve.score),
        "episodes": curve.episodes[-1],
        "env_steps": curve.env_steps[-1],
        **extra,
        "curve": dataclasses.asdict(curve),
    }


def search_score(curve: Curve, metric: str) -> float:
    """``skfacl tune``'s score: the mean over pursuers of the worse of the final
    evaluation and the worst of the last quarter of evaluations (for the payoff,
    the smaller, negated so that lower is better)."""
    tail = curve.parts[-max(1, len(curve.parts) // 4):]
    if metric == "payoff":
        return -min(p[0] for p in tail + [curve.parts[-1]])
    per_agent = np.array(tail + [curve.parts[-1]])
    return float(per_agent.max(axis=0).mean())
