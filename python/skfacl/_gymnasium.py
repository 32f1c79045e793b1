"""The Gymnasium environments: one learner steering every pursuer, and the
vectorised version (``gymnasium.make_vec(..., vectorization_mode="vector_entry_point")``)."""

from __future__ import annotations

import numbers

import gymnasium
import numpy as np
from gymnasium import spaces
from gymnasium.vector import AutoresetMode, VectorEnv
from gymnasium.vector.utils import batch_space

from . import _skfacl
from ._checks import integer, render_mode as check_render_mode
from ._render import Rendered

#: The id registered on ``import skfacl``.
ENV_ID = "skfacl/Pursuit-v0"


def _spaces(native):
    n = native.num_pursuers
    low, high = native.observation_bounds()
    observation = spaces.Box(np.tile(low, n), np.tile(high, n), dtype=np.float64)
    action = spaces.Box(-1.0, 1.0, shape=(n,), dtype=np.float64)
    return observation, action


def _scripted_evader(options):
    """Sets ``evader="scripted"`` in ``options``; ValueError naming ``evader`` for
    anything else: these environments steer the pursuers only."""
    evader = options.get("evader")
    if evader is not None and evader != "scripted":
        raise ValueError(
            f"evader: {evader!r}; the Gymnasium environments steer the pursuers and play "
            "the evader scripted (evader=\"scripted\"); use skfacl.parallel_env for an "
            "evader agent"
        )
    options["evader"] = "scripted"


class PursuitEnv(Rendered, gymnasium.Env):
    """The pursuit game for one learner that steers every pursuer.

    Observation: the pursuers' observation vectors (``skfacl.OBSERVATION_FIELDS``,
    12 values each) one after the other, a ``Box`` of ``12 * num_pursuers`` float64.
    Action: ``Box(-1, 1, (num_pursuers,))``, one normalised action per pursuer with
    the meaning ``action`` selects (see ``skfacl.parallel_env``). The evader flies
    the scenario's behaviour (in the duel, goal seeking; a controlled evader flies
    its goal-seeking guide): ``evader="scripted"`` always, as ``evader_0`` is an
    agent of ``skfacl.parallel_env`` only. Reward: the sum of the pursuers' rewards. Info:
    ``rewards`` (per pursuer), ``distance``, ``min_distance``,
    ``min_distance_exact`` (arrays, per pursuer) and ``captured_at``.

    The options are those of ``skfacl.parallel_env``.
    """

    metadata = {"render_modes": ["rgb_array"], "render_fps": 10}

    def __init__(self, preset: str | None = None, render_mode: str | None = None, **options):
        self.render_mode = check_render_mode(render_mode)
        if "record" in options:
            raise TypeError("PursuitEnv() got an unexpected option 'record'; use render_mode")
        _scripted_evader(options)
        self._native = _skfacl.Env(preset=preset, record=render_mode == "rgb_array", **options)
        self.observation_space, self.action_space = _spaces(self._native)
        self.num_pursuers = self._native.num_pursuers

    def _info(self, rewards):
        distance, minimum, exact, captured = self._native.metrics()
        return {
            "rewards": rewards,
            "distance": distance,
            "min_distance": minimum,
            "min_distance_exact": exact,
            "captured_at": captured,
        }

    def reset(self, *, seed=None, options=None):
        """``reset(seed=s)`` starts the episode of ``skfacl simulate --seed s`` with
        fresh rewards; ``reset()`` continues from the last seed (see
        ``docs/python.md``)."""
        if seed is not None:
            seed = integer("seed", seed)
        super().reset(seed=seed)
        if seed is None:
            episode, fresh = int(self.np_random.integers(2**63)), False
        else:
            episode, fresh = seed, True
        observations = self._native.reset(episode, fresh)
        return observations.reshape(-1), self._info(np.zeros(self.num_pursuers))

    def step(self, action):
        return self._advance(self._native.step, action, "actions")

    def step_headings(self, headings):
        """As ``step``, with one heading (rad) per pursuer flown as it is, whatever
        ``action`` means (exact replays of ``Policy.headings``)."""
        return self._advance(self._native.step_headings, headings, "headings")

    def _advance(self, native_step, action, name):
        actions = np.asarray(action, dtype=np.float64)
        if actions.shape != self.action_space.shape:
            raise ValueError(f"{name}: shape {actions.shape}; expected {self.action_space.shape}")
        observations, rewards, terminated, truncated = native_step(actions)
        return (
            observations.reshape(-1),
            float(rewards.sum()),
            terminated,
            truncated,
            self._info(rewards),
        )


class PursuitVectorEnv(VectorEnv):
    """``num_envs`` copies of ``PursuitEnv`` stepped by the Rust engine in one call.

    ``step(actions)`` takes an array ``(num_envs, num_pursuers)`` and returns
    observations ``(num_envs, 12 * num_pursuers)``, rewards, terminations and
    truncations ``(num_envs,)`` and infos ``min_distance`` and
    ``min_distance_exact`` ``(num_envs, num_pursuers)``. Automatic reset is
    Gymnasium's next-step mode: the step after an episode ended resets that
    environment (reward 0, its action ignored).

    Seeds: ``reset(seed=s)`` resets environment ``k`` with seed ``s + k`` (a list
    gives one seed each); its later automatic resets follow from that seed.

    ``threads`` (default 1) steps the environments on that many threads, with the
    interpreter lock released; the results do not depend on it.
    """

    metadata = {"render_modes": [], "autoreset_mode": AutoresetMode.NEXT_STEP}

    def __init__(
        self,
        num_envs: int = 1,
        preset: str | None = None,
        render_mode=None,
        threads: int = 1,
        **options,
    ):
        num_envs = integer("num_envs", num_envs, minimum=1, limit=_skfacl.MAX_ENVS + 1)
        threads = integer("threads", threads, minimum=1, limit=_skfacl.MAX_THREADS + 1)
        if render_mode is not None:
            raise ValueError("render_mode: the vector environment does not render; use None")
        self.render_mode = None
        _scripted_evader(options)
        self._native = _skfacl.VectorEnv(num_envs, threads, preset=preset, **options)
        self.num_envs = num_envs
        self.single_observation_space, self.single_action_space = _spaces(self._native)
        self.observation_space = batch_space(self.single_observation_space, num_envs)
        self.action_space = batch_space(self.single_action_space, num_envs)
        self.num_pursuers = self._native.num_pursuers
        self._mask = np.ones(num_envs, dtype=bool)

    def reset(self, *, seed=None, options=None):
        if seed is None:
            seeds = self.np_random.integers(2**63, size=self.num_envs).tolist()
        elif isinstance(seed, numbers.Integral) and not isinstance(seed, bool):
            first = integer("seed", seed, limit=2**64 - self.num_envs + 1)
            super().reset(seed=first)
            seeds = [first + k for k in range(self.num_envs)]
        else:
            seeds = [integer("seed", s) for s in seed]
            if len(seeds) != self.num_envs:
                raise ValueError(f"seed: {len(seeds)} seeds for {self.num_envs} environments")
            super().reset(seed=seeds[0])
        return self._native.reset(seeds), {}

    def step(self, actions):
        actions = np.asarray(actions, dtype=np.float64)
        if actions.shape != self.action_space.shape:
            raise ValueError(
                f"actions: shape {actions.shape}; expected {self.action_space.shape}"
            )
        observations, rewards, terminated, truncated, minimum, exact = self._native.step(actions)
        infos = {
            "min_distance": minimum,
            "_min_distance": self._mask.copy(),
            "min_distance_exact": exact,
            "_min_distance_exact": self._mask.copy(),
        }
        return observations, rewards, terminated, truncated, infos


def register():
    """Registers ``skfacl/Pursuit-v0`` (done on ``import skfacl``)."""
    if ENV_ID not in gymnasium.registry:
        gymnasium.register(
            id=ENV_ID,
            entry_point="skfacl._gymnasium:PursuitEnv",
            vector_entry_point="skfacl._gymnasium:PursuitVectorEnv",
            nondeterministic=False,
        )
