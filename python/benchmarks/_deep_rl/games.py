"""The games of the baselines and their environments: many copies of
``skfacl.parallel_env`` stepped as one batch for skrl's PettingZoo wrapper
(``BatchParallelEnv``), each game's options, learners and score (``Game``), and
greedy evaluation episodes."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np

import skfacl

#: Held-out behaviours of the turning game: those of ``skfacl turning`` (its TEST_SEED).
TURNING_TEST_SEED = 1_000_000
#: Held-out behaviours that score the search on the turning game (its SEARCH_SEED).
TURNING_SEARCH_SEED = 3_000_000
#: First training reset of a PPO run's environments: apart from every held-out,
#: validation and search seed of the command line (1e6, 2e6, 3e6 + k).
TRAIN_SEED_BASE = 10_000_000

#: Case 2 with a random evader per reset: the training and test distribution of
#: docs/learning.md section 4 (``turning::behaviours`` of the bench harness), as
#: the file ``turning.toml`` beside this module.
TURNING_SCENARIO = (Path(__file__).resolve().parent / "turning.toml").read_text()

PURSUERS = ["pursuer_0", "pursuer_1"]
EVADER = "evader_0"


class BatchParallelEnv:
    """``num_envs`` copies of ``skfacl.parallel_env(**options)`` stepped as one batch,
    in the shape skrl's PettingZoo wrapper reads when an environment has
    ``num_envs``: observations, rewards and flags are dicts of arrays with one
    row per copy, and a copy whose episode ended is reset in the same step (the
    returned observation is the new episode's first, as in vectorised simulators).

    ``learners`` are the agents the caller steers; every other agent flies its
    guide (action 0: in the duel, knowledge-control pursuers). Each finished
    episode is reported in ``infos["episodes"]``: the final info of every agent.

    Copy ``k`` starts from reset ``first_seed + k`` and draws its later resets from
    the generator that seed starts (``parallel_env.reset()`` without a seed).
    """

    def __init__(self, num_envs: int, learners: list[str], first_seed: int, options: dict):
        if num_envs < 1:
            raise ValueError(f"num_envs: {num_envs}; expected at least 1")
        self.envs = [skfacl.parallel_env(**options) for _ in range(num_envs)]
        first = self.envs[0]
        unknown = [a for a in learners if a not in first.possible_agents]
        if unknown:
            raise ValueError(f"learners: {unknown} are not agents of {first.possible_agents}")
        self.num_envs = num_envs
        self.possible_agents = list(learners)
        self.agents = list(learners)
        self.all_agents = list(first.possible_agents)
        self.observation_spaces = {a: first.observation_spaces[a] for a in learners}
        self.action_spaces = {a: first.action_spaces[a] for a in learners}
        self.state_space = first.state_space
        self.first_seed = first_seed
        self._observations = None

    def reset(self, seed=None, options=None):
        rows = [env.reset(seed=self.first_seed + k)[0] for k, env in enumerate(self.envs)]
        self._observations = rows
        return self._stack(rows), {a: {} for a in self.possible_agents}

    def _stack(self, rows):
        return {a: np.stack([row[a] for row in rows]) for a in self.possible_agents}

    def step(self, actions):
        rows, finished = [], []
        n = len(self.possible_agents)
        rewards = np.zeros((self.num_envs, n))
        terminated = np.zeros((self.num_envs, n), dtype=bool)
        truncated = np.zeros((self.num_envs, n), dtype=bool)
        zero = np.zeros(1)
        for k, env in enumerate(self.envs):
            act = {a: zero for a in self.all_agents}
            for a in self.possible_agents:
                act[a] = np.asarray(actions[a][k], dtype=np.float64).reshape(1)
            obs, rew, term, trunc, info = env.step(act)
            for j, a in enumerate(self.possible_agents):
                rewards[k, j], terminated[k, j], truncated[k, j] = rew[a], term[a], trunc[a]
            if not env.agents:
                finished.append(info)
                obs, _ = env.reset()
            rows.append(obs)
        self._observations = rows
        return (
            self._stack(rows),
            {a: rewards[:, j] for j, a in enumerate(self.possible_agents)},
            {a: terminated[:, j] for j, a in enumerate(self.possible_agents)},
            {a: truncated[:, j] for j, a in enumerate(self.possible_agents)},
            {"episodes": finished},
        )

    def state(self):
        return np.stack([env.state() for env in self.envs])

    def render(self, *args, **kwargs):
        return None

    def close(self):
        pass


@dataclasses.dataclass(frozen=True)
class Game:
    """A game: its environment options, who learns, the evaluation and its score."""

    name: str
    options: dict
    learners: list
    #: Reset seeds of the greedy evaluation.
    eval_seeds: list
    #: Reset seeds that score the search.
    search_seeds: list
    #: "miss" (per pursuer, lower is better) or "payoff" (the evader's, higher).
    metric: str

    def score(self, infos_per_episode) -> tuple[float, list]:
        """The score of a greedy evaluation and its per-agent parts: the mean over
        pursuers of the mean sampled miss over the episodes, or the mean payoff."""
        if self.metric == "payoff":
            payoff = float(np.mean([info[EVADER]["payoff"] for info in infos_per_episode]))
            return payoff, [payoff]
        parts = [
            float(np.mean([info[a]["min_distance"] for info in infos_per_episode]))
            for a in PURSUERS
        ]
        return float(np.mean(parts)), parts


def make_games(quick: bool, scenario_path: str) -> dict:
    held_out = 5 if quick else 100
    search = 5 if quick else 20
    return {
        "case2": Game("case2", {"preset": "case2"}, PURSUERS, [0], [0], "miss"),
        "turning": Game(
            "turning",
            {"scenario": scenario_path},
            PURSUERS,
            [TURNING_TEST_SEED + k for k in range(held_out)],
            [TURNING_SEARCH_SEED + k for k in range(search)],
            "miss",
        ),
        "duel-evader": Game("duel-evader", {"preset": "duel"}, [EVADER], [0], [0], "payoff"),
    }


def greedy_episodes(game: Game, options: dict, seeds: list, act) -> list:
    """Plays one greedy episode per seed, every copy at once; ``act(obs_dict)`` maps
    the learners' observation rows to their action rows. Returns each episode's
    final infos."""
    envs = [skfacl.parallel_env(**options) for _ in seeds]
    rows = [env.reset(seed=s)[0] for env, s in zip(envs, seeds)]
    finals = [None] * len(seeds)
    zero = np.zeros(1)
    while any(f is None for f in finals):
        obs = {a: np.stack([row[a] for row in rows]) for a in game.learners}
        actions = act(obs)
        for k, env in enumerate(envs):
            if finals[k] is not None:
                continue
            step = {a: zero for a in env.possible_agents}
            for a in game.learners:
                step[a] = np.asarray(actions[a][k], dtype=np.float64).reshape(1)
            rows[k], _, _, _, info = env.step(step)
            if not env.agents:
                finals[k] = info
    return finals
