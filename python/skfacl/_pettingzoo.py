"""The PettingZoo environments: ``parallel_env`` and its AEC version ``env``."""

from __future__ import annotations


import numpy as np
from gymnasium import spaces
from gymnasium.utils import seeding
from pettingzoo import ParallelEnv
from pettingzoo.utils.conversions import parallel_to_aec

from . import _skfacl
from ._checks import integer, render_mode as check_render_mode
from ._render import Rendered

#: The evader's agent name, when it is an agent.
EVADER = "evader_0"


class PursuitParallelEnv(Rendered, ParallelEnv):
    """The pursuit-evasion game of SK-FACL as a PettingZoo ``ParallelEnv``.

    One agent per pursuer, ``pursuer_0``, ``pursuer_1``, ...; in the two-sided game
    (``preset="duel"``, or a scenario whose evader has a goal or is controlled) the
    evader is one more agent, ``evader_0``, unless ``evader="scripted"`` keeps it on
    the scenario's behaviour (the duel's goal-seeking evader).

    Each pursuer observes a ``Box`` of the 12 values of ``skfacl.OBSERVATION_FIELDS``
    (float64, finite bounds from the scenario) and acts with a ``Box(-1, 1, (1,))``
    whose meaning is set by ``action``: ``"correction"`` (default) flies
    ``guide_heading + a * max_correction`` (``max_correction`` defaults to pi, so
    every heading is reachable; ``a = 0`` is the guide law alone), ``"heading"``
    flies the absolute heading ``a * pi``. Actions are clipped to ``[-1, 1]``.

    ``evader_0`` observes its own ``Box`` (``observation_fields("evader_0")``: its
    state, its goal, its goal-seeking guide heading and every pursuer) and acts with
    a ``Box(-1, 1, (1,))`` on its goal-seeking guide (``evader_action``,
    ``evader_max_correction``: the pursuers' meaning unless given). Its reward is the
    two-sided game's (``evader_reward``); its info has the nearest pursuer's
    ``distance``, the miss so far (``min_distance``, ``min_distance_exact``),
    ``captured_at``, ``reached_goal``, ``reached_goal_at``, ``payoff`` and
    ``goal_distance``.

    ``observation_spaces`` and ``action_spaces`` are dicts over ``possible_agents``;
    ``state()`` is the global state of centralised critics, every agent's latest
    observation concatenated in the order of ``possible_agents`` (a point of
    ``state_space``).

    See ``skfacl.parallel_env`` for the options and ``docs/python.md`` for the
    details (rewards, seeds, infos).
    """

    metadata = {
        "name": "skfacl_pursuit_v0",
        "render_modes": ["rgb_array"],
        "render_fps": 10,
        "is_parallelizable": True,
    }

    def __init__(self, preset: str | None = None, render_mode: str | None = None, **options):
        self.render_mode = check_render_mode(render_mode)
        if "record" in options:
            raise TypeError("parallel_env() got an unexpected option 'record'; use render_mode")
        self._native = _skfacl.Env(
            preset=preset, record=render_mode == "rgb_array", **options
        )
        self.possible_agents = list(self._native.agents)
        self.agents = []
        low, high = self._native.observation_bounds()
        self.observation_spaces = {
            a: spaces.Box(low, high, dtype=np.float64) for a in self.possible_agents
        }
        self._fields = {a: list(_skfacl.OBSERVATION_FIELDS) for a in self.possible_agents}
        if EVADER in self.observation_spaces:
            low, high = self._native.evader_observation_bounds()
            self.observation_spaces[EVADER] = spaces.Box(low, high, dtype=np.float64)
            self._fields[EVADER] = list(self._native.evader_observation_fields)
        self.action_spaces = {
            a: spaces.Box(-1.0, 1.0, shape=(1,), dtype=np.float64) for a in self.possible_agents
        }
        # The global state of centralised critics (MAPPO, QMIX): every agent's
        # observation, one after the other in the order of ``possible_agents``.
        self.state_space = spaces.Box(
            np.concatenate([self.observation_spaces[a].low for a in self.possible_agents]),
            np.concatenate([self.observation_spaces[a].high for a in self.possible_agents]),
            dtype=np.float64,
        )
        self._observations = None
        self._np_random = None
        self.max_cycles = self._native.num_steps

    def observation_space(self, agent):
        return self.observation_spaces[agent]

    def action_space(self, agent):
        return self.action_spaces[agent]

    def state(self):
        """The global state: every agent's latest observation, concatenated in the
        order of ``possible_agents`` (a point of ``state_space``). After the last
        step of an episode it is the final observations'; before the first
        ``reset`` it is a ``RuntimeError``."""
        if self._observations is None:
            raise RuntimeError("state: no episode has started; call reset() first")
        return np.concatenate([self._observations[a] for a in self.possible_agents])

    def observation_fields(self, agent):
        """The names of the values of ``agent``'s observation, in order."""
        return list(self._fields[agent])

    def reset(self, seed=None, options=None):
        """Starts an episode.

        ``reset(seed=s)`` starts the episode ``skfacl simulate --seed s`` plays and
        restarts the rewards' memory, so it replays exactly; ``reset()`` draws the
        next seed from the generator seeded by the last seeded reset, and the
        rewards remember the previous episode (eq. 25 compares with it).
        """
        if seed is not None:
            seed = integer("seed", seed)
            self._np_random, _ = seeding.np_random(seed)
            observations, infos = self._native.reset_agents(seed, True)
        else:
            if self._np_random is None:
                self._np_random, _ = seeding.np_random()
            episode = int(self._np_random.integers(2**63))
            observations, infos = self._native.reset_agents(episode, False)
        self.agents = self.possible_agents[:]
        self._observations = observations
        return observations, infos

    def step(self, actions):
        """Applies one action per live agent; returns observations, rewards,
        terminations, truncations and infos (``distance``, ``min_distance``,
        ``min_distance_exact``, ``captured_at``)."""
        return self._advance(actions, False)

    def step_headings(self, headings):
        """As ``step``, with one heading (rad) per agent flown as it is, whatever
        ``action`` means: exact replays of headings computed elsewhere (such as
        ``Policy.headings``)."""
        return self._advance(headings, True)

    def _advance(self, values, headings):
        if not self.agents:
            raise RuntimeError("step: the episode is over; call reset() first")
        result = self._native.step_agents(values, headings)
        self._observations = result[0]
        if result[2][self.agents[0]] or result[3][self.agents[0]]:
            self.agents = []
        return result

    def close(self):
        pass


def parallel_env(preset: str | None = None, render_mode: str | None = None, **options):
    """The pursuit game as a PettingZoo ``ParallelEnv`` (see ``PursuitParallelEnv``).

    Options (all keywords; an unknown one is a ``TypeError``, a bad value a
    ``ValueError``, each naming the option):

    - ``preset``: ``"case1"``, ``"case2"`` (the default), ``"case3"`` or ``"duel"``
      (the two-sided game); or ``scenario="path.toml"`` instead (``skfacl scenario``
      writes a template).
    - ``dv``, ``dv_reading``, ``dt``: as ``skfacl simulate --dv/--dv-reading/--dt``.
    - ``action``: ``"correction"`` (default) or ``"heading"``; ``max_correction``
      (rad, in (0, pi], default pi) for corrections.
    - ``guide``: the guide law of ``guide_heading`` and of corrections:
      ``"apollonius"`` (default), ``"pure-pursuit"``, ``"parallel"``, ``"pn"``.
    - ``reward``: ``"default"`` (zero-effort-miss shaping, the project's default),
      ``"paper"`` (eq. 25) or a dict, e.g.
      ``{"kind": "terminal-miss", "scale": 0.01, "miss": "exact"}``.
    - ``evader``: ``"agent"`` (the evader is agent ``evader_0``; the default when
      the scenario gives it a goal, as the duel does, or makes it controlled) or
      ``"scripted"`` (it flies the scenario's behaviour; a controlled evader then
      flies its goal-seeking guide). An agent needs a goal.
    - ``evader_action``, ``evader_max_correction``: the meaning of ``evader_0``'s
      action, as ``action`` and ``max_correction`` on its goal-seeking guide
      (default: the pursuers').
    - ``evader_reward``: ``"default"`` (the two-sided game's shaping with the
      payoff, as ``skfacl train --side evader`` pays it) or a dict, e.g.
      ``{"scale": 0.05, "goal_weight": 1.0, "failure": 1000.0, "predicted": false}``.
    - ``render_mode``: ``None`` or ``"rgb_array"``; ``render_size=(width, height)``.
    """
    return PursuitParallelEnv(preset=preset, render_mode=render_mode, **options)


def env(preset: str | None = None, render_mode: str | None = None, **options):
    """The AEC version of ``parallel_env`` (PettingZoo's ``parallel_to_aec``)."""
    return parallel_to_aec(parallel_env(preset=preset, render_mode=render_mode, **options))
