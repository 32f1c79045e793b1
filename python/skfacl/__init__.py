"""SK-FACL from Python, on the Rust engine.

- ``parallel_env(preset="case2", **options)`` / ``env(...)``: the pursuit-evasion
  game as PettingZoo environments (parallel and AEC), one agent per pursuer, and
  the evader as agent ``evader_0`` in the two-sided game (``preset="duel"``).
- ``gymnasium.make("skfacl/Pursuit-v0", preset=...)`` (registered here): one
  learner steering every pursuer; ``gymnasium.make_vec(..., num_envs=N,
  vectorization_mode="vector_entry_point")`` steps N of them in one call.
- ``train(preset=..., method="sk-facl", episodes=..., seed=...)``: the trainer of
  ``skfacl train``, bit for bit; ``load_policy(path)``: a saved policy as a
  callable ``obs -> actions``; ``Trainer(...)``: the same run advanced some
  episodes at a time, saved and loaded between two calls.

``OBSERVATION_FIELDS`` names the 12 values of each pursuer's observation.
See docs/python.md in the repository for the whole story.
"""

from ._skfacl import OBSERVATION_FIELDS, PRESETS, __version__
from ._gymnasium import ENV_ID, PursuitEnv, PursuitVectorEnv, register
from ._pettingzoo import PursuitParallelEnv, env, parallel_env
from ._training import Policy, TrainResult, Trainer, load_policy, train

register()

__all__ = [
    "ENV_ID",
    "OBSERVATION_FIELDS",
    "PRESETS",
    "Policy",
    "PursuitEnv",
    "PursuitParallelEnv",
    "PursuitVectorEnv",
    "TrainResult",
    "Trainer",
    "__version__",
    "env",
    "load_policy",
    "parallel_env",
    "register",
    "train",
]
