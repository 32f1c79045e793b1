"""The trainer and saved policies: ``train``, ``TrainResult``, ``load_policy``, ``Policy``."""

from __future__ import annotations

import json
import os

import numpy as np

from . import _skfacl
from ._checks import integer

OBS_DIM = len(_skfacl.OBSERVATION_FIELDS)


class Policy:
    """A saved team policy as a callable ``obs -> actions``.

    Each pursuer steers as the trained agent does in greedy evaluation (its guide
    law plus its learner's greedy correction, from the paper's features of the
    observation), and the result is turned into the normalised actions of an
    environment made with the same ``action`` and ``max_correction``:

    - a PettingZoo observation dict ``{agent: obs}`` gives ``{agent: array([a])}``
      for the pursuers (an ``evader_0`` entry is ignored: its action is yours);
    - a Gymnasium observation ``(12 * num_pursuers,)`` gives ``(num_pursuers,)``;
    - a batch ``(num_envs, 12 * num_pursuers)`` gives ``(num_envs, num_pursuers)``.

    The features remember the previous step, so the policy keeps one memory per
    row; an observation at time 0 (or the first a row sees, or the first after
    ``reset()``) starts a new episode for its row. ``headings``
    gives the headings (rad) themselves, which ``step_headings`` of the native
    environment flies exactly.
    """

    def __init__(self, native, action: str = "correction", max_correction: float | None = None):
        self._native = native
        self.action = action
        self.max_correction = max_correction
        self.method = native.method
        self.num_pursuers = native.num_pursuers
        # Checks the action meaning now rather than at the first call.
        _skfacl.check_action(action, max_correction)

    def _rows(self, obs):
        if isinstance(obs, dict):
            agents = [f"pursuer_{i}" for i in range(self.num_pursuers)]
            try:
                rows = [np.asarray(obs[a], dtype=np.float64).reshape(-1) for a in agents]
            except KeyError as e:
                raise ValueError(f"obs: no observation for {e.args[0]}") from None
            return np.concatenate(rows), agents
        return np.ascontiguousarray(obs, dtype=np.float64), None

    def __call__(self, obs):
        flat, agents = self._rows(obs)
        actions = self._native.actions(flat, self.action, self.max_correction)
        if agents is not None:
            return {a: actions[i : i + 1] for i, a in enumerate(agents)}
        return actions.reshape(flat.shape[:-1] + (self.num_pursuers,))

    def headings(self, obs):
        """The headings (rad) the policy commands; shaped as ``__call__``'s result."""
        flat, agents = self._rows(obs)
        headings = self._native.headings(flat)
        if agents is not None:
            return {a: headings[i : i + 1] for i, a in enumerate(agents)}
        return headings.reshape(flat.shape[:-1] + (self.num_pursuers,))

    def reset(self):
        """Forgets the memory of every row."""
        self._native.reset()

    def simulate(self, preset: str | None = None, seed: int = 0, **options) -> dict:
        """The greedy episode of ``skfacl simulate --policy FILE --seed SEED --json``
        (same dict); scenario options as for ``skfacl.parallel_env``."""
        seed = integer("seed", seed)
        return json.loads(self._native.simulate(seed, preset=preset, **options))

    def to_dict(self) -> dict:
        """The policy file's content."""
        return json.loads(self._native.to_json())


def load_policy(path, action: str = "correction", max_correction: float | None = None) -> Policy:
    """Reads a team policy (``skfacl train --save`` or ``TrainResult.save``) as a
    ``Policy`` that returns actions for ``action`` and ``max_correction`` (as given
    to the environment)."""
    return Policy(_skfacl.Policy(os.fspath(path)), action, max_correction)


class TrainResult:
    """A finished training run.

    Attributes: ``min_distance`` and ``min_distance_exact``, the learning curve
    ``(num_pursuers, episodes)`` (per training episode, with exploration);
    ``episode`` (``1..episodes``); ``evaluations`` (the periodic greedy evaluations
    with ``eval_every``: ``episode`` and ``pursuers`` each); ``summary`` (the dict
    of ``skfacl train --json``); ``steps``; ``method``, ``seed``.
    """

    def __init__(self, native):
        self._native = native
        self.summary = json.loads(native.summary())
        self.min_distance, self.min_distance_exact = native.curve()
        self.episode = np.arange(1, self.min_distance.shape[1] + 1)
        self.evaluations = self.summary.get("evaluations", [])
        self.steps = native.steps
        self.method = self.summary["method"]
        self.seed = self.summary["seed"]

    def __repr__(self):
        return (
            f"TrainResult(method={self.method!r}, scenario={self.summary['scenario']!r}, "
            f"episodes={self.episode.size}, seed={self.seed})"
        )

    def evaluate(self, seed: int | None = None, **options) -> dict:
        """The greedy episode of ``skfacl simulate --policy SAVED --seed SEED --json``
        (same dict), on the training scenario or the one the scenario options
        (``preset``, ``scenario``, ``dv``, ``dv_reading``, ``dt``) give; seed
        defaults to the training seed."""
        if seed is not None:
            seed = integer("seed", seed)
        return json.loads(self._native.evaluate(seed, **options))

    def save(self, path) -> None:
        """Writes the policy file of ``skfacl train --save`` (same bytes), atomically."""
        self._native.save(os.fspath(path))

    def rules(self) -> str:
        """The learned rules as ``skfacl rules --policy`` prints them."""
        return self._native.rules()

    def policy(self, action: str = "correction", max_correction: float | None = None) -> Policy:
        """The trained policy as a callable (see ``load_policy``)."""
        return Policy(self._native.policy(), action, max_correction)


def _checked_run(seed, eval_every, guard, guard_every, guard_episodes):
    """The checked options every training run has: ``seed``, ``eval_every``,
    ``guard_every`` and ``guard_episodes`` (``guard`` must be a bool)."""
    seed = integer("seed", seed)
    if eval_every is not None:
        eval_every = integer("eval_every", eval_every, minimum=1)
    if not isinstance(guard, bool):
        raise TypeError(f"guard: expected True or False, got {type(guard).__name__}")
    guard_every = integer("guard_every", guard_every, minimum=1)
    guard_episodes = integer("guard_episodes", guard_episodes, minimum=1, limit=100_001)
    return seed, eval_every, guard_every, guard_episodes


def _check_progress(progress):
    if progress is not None and not callable(progress):
        raise TypeError(f"progress: expected a callable, got {type(progress).__name__}")


def train(
    preset: str | None = None,
    method: str = "sk-facl",
    episodes: int = 1000,
    seed: int = 0,
    config="default",
    *,
    guide: str | None = None,
    facl_base: str | None = None,
    eval_every: int | None = None,
    guard: bool = True,
    guard_every: int = 2000,
    guard_episodes: int = 100,
    progress=None,
    **options,
) -> TrainResult:
    """Trains as ``skfacl train`` does: the same options and seed give the same
    bits (learning curve, evaluations, policy file).

    - ``preset`` / ``scenario=path``, ``dv``, ``dv_reading``, ``dt``: the scenario.
    - ``method``: ``"sk-facl"`` (default), ``"kc"``, ``"facl"`` (with
      ``facl_base="los"`` or ``"abs"``), ``"facl-los"``, ``"facl-abs"``.
    - ``guide``: for ``kc`` and ``sk-facl``: ``"apollonius"`` (default),
      ``"pure-pursuit"``, ``"parallel"``, ``"pn"``.
    - ``config``: ``"default"`` (the project's), ``"paper"``, or a dict of the
      learning configuration (as in a ``skfacl tune`` result).
    - ``eval_every``: a greedy evaluation every this many episodes.
    - ``guard`` (default ``True``, as ``skfacl train``): validate the policy every
      ``guard_every`` episodes on ``guard_episodes`` greedy episodes and deploy, per
      pursuer, the last one no worse than the untrained policy (for SK-FACL: the
      guide alone); ``summary["guard"]`` says what was deployed. ``guard=False`` is
      ``--no-guard``: the policy as trained.
    - ``progress``: called as ``progress(done, total)`` every 100 episodes.

    The training runs in Rust without the interpreter lock; ``Trainer`` trains the
    same run in parts, with checkpoints in between.
    """
    episodes = integer("episodes", episodes, minimum=1)
    seed, eval_every, guard_every, guard_episodes = _checked_run(
        seed, eval_every, guard, guard_every, guard_episodes
    )
    _check_progress(progress)
    native = _skfacl.train(
        episodes,
        seed,
        progress,
        preset=preset,
        method=method,
        config=config,
        guide=guide,
        facl_base=facl_base,
        eval_every=eval_every,
        guard=guard,
        guard_every=guard_every,
        guard_episodes=guard_episodes,
        **options,
    )
    return TrainResult(native)


class Trainer:
    """A training run advanced some episodes at a time: ``skfacl train`` split into
    parts, with the same bits however it is split.

    ``Trainer(preset=..., method=..., seed=..., **config)`` takes the options of
    ``train`` but ``episodes`` and ``progress``; ``train(episodes)`` trains that
    many more episodes and returns the greedy evaluations so far (with
    ``eval_every``: ``episode`` and ``pursuers`` each, as ``TrainResult.evaluations``);
    ``result()`` is the ``TrainResult`` of ``train(episodes=episodes_done, ...)``
    (the guard's last check and choice, the final evaluation), and ``policy()`` its
    policy, leaving the trainer as it is to go on. ``save(path)`` writes a
    checkpoint (the file of ``skfacl train --checkpoint``, atomically) and
    ``Trainer.load(path)`` reads one back, from Python or from the command line;
    ``to_bytes()`` / ``Trainer.from_bytes(data)`` do the same in memory, and a
    trainer pickles through them.
    """

    def __init__(
        self,
        preset: str | None = None,
        method: str = "sk-facl",
        seed: int = 0,
        config="default",
        *,
        guide: str | None = None,
        facl_base: str | None = None,
        eval_every: int | None = None,
        guard: bool = True,
        guard_every: int = 2000,
        guard_episodes: int = 100,
        **options,
    ):
        seed, eval_every, guard_every, guard_episodes = _checked_run(
            seed, eval_every, guard, guard_every, guard_episodes
        )
        self._native = _skfacl.Trainer(
            seed,
            preset=preset,
            method=method,
            config=config,
            guide=guide,
            facl_base=facl_base,
            eval_every=eval_every,
            guard=guard,
            guard_every=guard_every,
            guard_episodes=guard_episodes,
            **options,
        )

    @classmethod
    def _of(cls, native) -> "Trainer":
        trainer = cls.__new__(cls)
        trainer._native = native
        return trainer

    def train(self, episodes: int, progress=None) -> list:
        """Trains ``episodes`` more episodes (``progress(done, total)`` every 100) and
        returns the greedy evaluations so far."""
        episodes = integer("episodes", episodes, minimum=1)
        _check_progress(progress)
        return json.loads(self._native.train(episodes, progress))

    @property
    def episodes_done(self) -> int:
        """Episodes trained so far."""
        return self._native.episodes_done

    @property
    def evaluations(self) -> list:
        """The greedy evaluations so far."""
        return json.loads(self._native.evaluations())

    @property
    def spec(self) -> dict:
        """What the run is (scenario, method, guide, learning configuration, seed,
        evaluations, guard), as its checkpoint holds it."""
        return json.loads(self._native.spec())

    def result(self) -> TrainResult:
        """The run as ``skfacl.train(episodes=episodes_done, ...)`` returns it."""
        if self.episodes_done == 0:
            raise ValueError("episodes: train for at least 1 episode first")
        return TrainResult(self._native.finished())

    def policy(self, action: str = "correction", max_correction: float | None = None) -> Policy:
        """The policy of ``result()`` as a callable (see ``load_policy``)."""
        return self.result().policy(action, max_correction)

    def with_learning(
        self,
        *,
        critic_rate: float | None = None,
        actor_rate: float | None = None,
        sigma: float | None = None,
        gamma: float | None = None,
    ) -> "Trainer":
        """The run going on from where this one is with other learning parameters
        (population-based training's explore step); this trainer stays as it is.

        The learned values, traces, random streams, curve, evaluations and guard go
        on; the given values (``None`` keeps the run's) are checked as a starting
        configuration is and become the run's configuration: ``spec["learning"]``,
        the checkpoint and its hash (``skfacl train --resume-from`` then asks for
        them). Changing nothing is the run itself, the same bits as going on.
        A bad value raises ``ValueError`` naming the parameter.
        """
        values = {}
        for name, value in (
            ("critic_rate", critic_rate),
            ("actor_rate", actor_rate),
            ("sigma", sigma),
            ("gamma", gamma),
        ):
            if value is None:
                continue
            if isinstance(value, bool) or not isinstance(value, (int, float, np.floating, np.integer)):
                raise TypeError(f"{name}: expected a number, got {type(value).__name__}")
            values[name] = float(value)
        return Trainer._of(self._native.with_learning(**values))

    def save(self, path) -> None:
        """Writes the checkpoint file (``skfacl train --checkpoint``'s), atomically."""
        self._native.save(os.fspath(path))

    @classmethod
    def load(cls, path) -> "Trainer":
        """The run a checkpoint file holds (``Trainer.save`` or ``skfacl train
        --checkpoint``)."""
        return cls._of(_skfacl.Trainer.load(os.fspath(path)))

    def to_bytes(self) -> bytes:
        """The checkpoint's bytes."""
        return self._native.to_bytes()

    @classmethod
    def from_bytes(cls, data: bytes) -> "Trainer":
        """The run a checkpoint's bytes hold."""
        if not isinstance(data, (bytes, bytearray, memoryview)):
            raise TypeError(f"data: expected bytes, got {type(data).__name__}")
        return cls._of(_skfacl.Trainer.from_bytes(bytes(data)))

    def __getstate__(self):
        return {"checkpoint": self.to_bytes()}

    def __setstate__(self, state):
        self._native = _skfacl.Trainer.from_bytes(state["checkpoint"])

    def __repr__(self):
        spec = self.spec
        return (
            f"Trainer(method={spec['method']!r}, scenario={spec['scenario_name']!r}, "
            f"seed={spec['seed']}, episodes_done={self.episodes_done})"
        )
