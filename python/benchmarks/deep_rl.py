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
from importlib import metadata
from pathlib import Path

import numpy as np

import skfacl

REPO = Path(__file__).resolve().parents[2]

#: Held-out behaviours of the turning game: those of ``skfacl turning`` (its TEST_SEED).
TURNING_TEST_SEED = 1_000_000
#: Held-out behaviours that score the search on the turning game (its SEARCH_SEED).
TURNING_SEARCH_SEED = 3_000_000
#: First training reset of a PPO run's environments: apart from every held-out,
#: validation and search seed of the command line (1e6, 2e6, 3e6 + k).
TRAIN_SEED_BASE = 10_000_000

#: Case 2 with a random evader per reset: the training and test distribution of
#: docs/learning.md section 4 (``turning::behaviours`` of the bench harness).
TURNING_SCENARIO = """\
dt = 1.0
horizon = 200.0
capture_check = "sampled"

[delta_v]
reading = "actuation"
fraction = 0.3

[evader]
position = [-500.0, -500.0]
heading = 0.25
speed = 50.0

[evader.behaviour]
kind = "random"

[[pursuers]]
position = [2500.0, -1500.0]
heading = 0.0
speed = 45.0

[[pursuers]]
position = [3200.0, 2500.0]
heading = 3.0
speed = 45.0
"""

PURSUERS = ["pursuer_0", "pursuer_1"]
EVADER = "evader_0"


# ---------------------------------------------------------------------------
# Environments
# ---------------------------------------------------------------------------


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


# ---------------------------------------------------------------------------
# PPO (skrl, JAX)
# ---------------------------------------------------------------------------


@dataclasses.dataclass
class PpoParams:
    """The hyperparameters of one PPO candidate. The defaults are skrl's IPPO
    defaults (``IPPO_CFG``), with skrl's running standard scaler on observations
    and values, as skrl's own examples set them; the network is 2 x 64 tanh."""

    rollouts: int = 16
    learning_epochs: int = 8
    mini_batches: int = 2
    discount_factor: float = 0.99
    gae_lambda: float = 0.95
    learning_rate: float = 1e-3
    grad_norm_clip: float = 0.5
    ratio_clip: float = 0.2
    value_clip: float = 0.2
    entropy_loss_scale: float = 0.0
    value_loss_scale: float = 2.5
    hidden: int = 64
    #: Initial standard deviation of the Gaussian policy, in action units. skrl's
    #: model instantiator starts at log std 0 (std 1); a residual starts at the
    #: spread of SK-FACL's exploration (sigma 0.05 rad = 0.05 / pi action units at
    #: ``max_correction = pi``) unless a search candidate says otherwise.
    initial_std: float | None = None
    num_envs: int = 64


def random_candidates(trials: int, seed: int) -> list:
    """skrl's defaults, then ``trials`` draws around them (the role of the random
    candidates of ``skfacl tune``)."""
    rng = np.random.default_rng(seed)
    out = [PpoParams()]
    for _ in range(trials):
        out.append(
            PpoParams(
                rollouts=int(rng.choice([16, 32, 64])),
                learning_epochs=int(rng.choice([4, 8, 10])),
                mini_batches=int(rng.choice([2, 4, 8])),
                discount_factor=float(rng.choice([0.95, 0.99, 0.995])),
                gae_lambda=float(rng.choice([0.9, 0.95, 0.98])),
                learning_rate=float(10 ** rng.uniform(-4.5, -2.5)),
                entropy_loss_scale=float(rng.choice([0.0, 0.0, 0.001, 0.01])),
                hidden=int(rng.choice([32, 64, 128])),
                initial_std=float(10 ** rng.uniform(-2.5, 0.0)),
            )
        )
    return out


def _skrl():
    """Imports skrl's JAX parts (the optional extra ``baselines``)."""
    try:
        import flax.linen as nn
        import jax
        import jax.numpy as jnp
        from skrl import config
        from skrl.envs.wrappers.jax import wrap_env
        from skrl.memories.jax import RandomMemory
        from skrl.models.jax import DeterministicMixin, GaussianMixin, Model
        from skrl.multi_agents.jax.ippo import IPPO, IPPO_CFG
        from skrl.resources.preprocessors.jax import RunningStandardScaler
        from skrl.utils import set_seed
    except ImportError as e:
        raise SystemExit(
            f"deep_rl.py needs skrl with its JAX backend: pip install \"./python[baselines]\" ({e})"
        ) from None
    # skrl 2.1.1 starts its JAX device at "cuda:0" and warns ("Invalid device
    # specification (cuda:0): Unknown backend cuda") on a CPU-only JAX before it
    # falls back to the CPU; naming the CPU avoids the warning.
    config.jax.device = "cpu"
    return dict(
        nn=nn, jax=jax, jnp=jnp, config=config, wrap_env=wrap_env, RandomMemory=RandomMemory,
        DeterministicMixin=DeterministicMixin, GaussianMixin=GaussianMixin, Model=Model,
        IPPO=IPPO, IPPO_CFG=IPPO_CFG, RunningStandardScaler=RunningStandardScaler,
        set_seed=set_seed,
    )


def make_models(lib, observation_space, action_space, hidden: int, residual: bool, start_log_std: float):
    """A Gaussian policy and a value network (separate 2-layer tanh MLPs). With
    ``residual`` the policy's last layer is zero (weights and bias), so its mean
    action is exactly 0 (the guide) at every observation until it learns."""
    nn, jnp, Model = lib["nn"], lib["jnp"], lib["Model"]
    GaussianMixin, DeterministicMixin = lib["GaussianMixin"], lib["DeterministicMixin"]
    out_init = nn.initializers.zeros if residual else nn.initializers.lecun_normal()

    class Policy(GaussianMixin, Model):
        def __init__(self, observation_space, action_space, device=None, **kwargs):
            Model.__init__(
                self, observation_space=observation_space, action_space=action_space,
                device=device, **kwargs,
            )
            GaussianMixin.__init__(self, clip_actions=False, clip_log_std=True,
                                   min_log_std=-20.0, max_log_std=2.0, reduction="sum")

        @nn.compact
        def __call__(self, inputs, role=""):
            x = inputs["observations"]
            x = nn.tanh(nn.Dense(hidden)(x))
            x = nn.tanh(nn.Dense(hidden)(x))
            mean = nn.Dense(self.num_actions, kernel_init=out_init, bias_init=nn.initializers.zeros)(x)
            log_std = self.param(
                "log_std_parameter", lambda _: jnp.full((self.num_actions,), start_log_std)
            )
            return mean, {"log_std": log_std}

    class Value(DeterministicMixin, Model):
        def __init__(self, observation_space, action_space, device=None, **kwargs):
            Model.__init__(
                self, observation_space=observation_space, action_space=action_space,
                device=device, **kwargs,
            )
            DeterministicMixin.__init__(self, clip_actions=False)

        @nn.compact
        def __call__(self, inputs, role=""):
            x = inputs["observations"]
            x = nn.tanh(nn.Dense(hidden)(x))
            x = nn.tanh(nn.Dense(hidden)(x))
            return nn.Dense(1)(x), {}

    policy = Policy(observation_space, action_space)
    value = Value(observation_space, action_space)
    policy.init_state_dict(role="policy")
    value.init_state_dict(role="value")
    return policy, value


def initial_log_std(params: PpoParams, residual: bool) -> float:
    if params.initial_std is not None:
        return math.log(params.initial_std)
    return math.log(0.05 / math.pi) if residual else 0.0


def build_ippo(lib, env, params: PpoParams, residual: bool):
    """skrl's IPPO over the wrapped environment ``env``, one learner per agent."""
    models, memories = {}, {}
    log_std = initial_log_std(params, residual)
    for a in env.possible_agents:
        policy, value = make_models(
            lib, env.observation_space(a), env.action_space(a), params.hidden, residual, log_std
        )
        models[a] = {"policy": policy, "value": value}
        memories[a] = lib["RandomMemory"](memory_size=params.rollouts, num_envs=env.num_envs)
    scaler = lib["RunningStandardScaler"]
    cfg = lib["IPPO_CFG"](
        rollouts=params.rollouts,
        learning_epochs=params.learning_epochs,
        mini_batches=params.mini_batches,
        discount_factor=params.discount_factor,
        gae_lambda=params.gae_lambda,
        learning_rate=params.learning_rate,
        grad_norm_clip=params.grad_norm_clip,
        ratio_clip=params.ratio_clip,
        value_clip=params.value_clip,
        entropy_loss_scale=params.entropy_loss_scale,
        value_loss_scale=params.value_loss_scale,
        observation_preprocessor={a: scaler for a in env.possible_agents},
        observation_preprocessor_kwargs={
            a: {"size": env.observation_space(a)} for a in env.possible_agents
        },
        value_preprocessor={a: scaler for a in env.possible_agents},
        value_preprocessor_kwargs={a: {"size": 1} for a in env.possible_agents},
    )
    # skrl 2.1.1: a configuration field left at its default empty dict (the
    # scheduler's and the state preprocessor's keyword arguments) raises
    # "Specified keys (set()) do not match possible agents" when the multi-agent
    # expands it per agent; one empty dict per agent is what it means.
    for field in dataclasses.fields(cfg):
        if getattr(cfg, field.name) == {}:
            setattr(cfg, field.name, {a: {} for a in env.possible_agents})
    cfg.experiment.write_interval = 0
    cfg.experiment.checkpoint_interval = 0
    agent = lib["IPPO"](
        possible_agents=env.possible_agents,
        models=models,
        memories=memories,
        observation_spaces=env.observation_spaces,
        state_spaces=env.state_spaces,
        action_spaces=env.action_spaces,
        device=env.device,
        cfg=cfg,
    )
    agent.init()
    return agent


def greedy_actor(agent):
    """The policies' mean actions for an observation dict (no sampling, no change
    to the policies' random streams or the scalers)."""
    jnp = agent_lib()["jnp"]

    def act(obs):
        out = {}
        for a, rows in obs.items():
            x = agent._observation_preprocessor[a](jnp.asarray(rows, dtype=jnp.float32))
            policy = agent.policies[a]
            mean, _ = policy.apply(policy.state_dict.params, {"observations": x}, "policy")
            out[a] = np.asarray(mean, dtype=np.float64)
        return out

    return act


_LIB = None


def agent_lib():
    global _LIB
    if _LIB is None:
        _LIB = _skrl()
    return _LIB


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


def train_ppo(game: Game, method: str, seed: int, episodes: int, eval_every: int,
              params: PpoParams, eval_seeds: list | None = None) -> tuple[Curve, dict]:
    """Trains skrl's IPPO on ``game`` for at least ``episodes`` episodes, with a
    greedy evaluation at the start and after every ``eval_every`` episodes."""
    lib = agent_lib()
    residual = method == "ppo-residual"
    action = "correction" if residual else "heading"
    options = dict(game.options, action=action)
    if game.metric == "payoff":
        options = dict(game.options, evader_action=action)
    lib["set_seed"](seed)
    batch = BatchParallelEnv(params.num_envs, game.learners, TRAIN_SEED_BASE + 1000 * seed, options)
    env = lib["wrap_env"](batch, wrapper="pettingzoo")
    agent = build_ippo(lib, env, params, residual)
    seeds = game.eval_seeds if eval_seeds is None else eval_seeds
    act = greedy_actor(agent)
    curve = Curve()
    start = time.perf_counter()
    training_s = 0.0

    def evaluate(done, steps):
        score, parts = game.score(greedy_episodes(game, options, seeds, act))
        curve.add(done, steps, training_s, score, parts)

    evaluate(0, 0)
    # As skrl's SequentialTrainer.train does; the loop below is its body for
    # vectorised environments, with the evaluations added.
    agent.enable_training_mode(True)
    observations, _ = env.reset()
    states = env.state()
    done, steps, timestep, next_eval = 0, 0, 0, eval_every
    timesteps = 10**9
    while done < episodes:
        t0 = time.perf_counter()
        agent.pre_interaction(timestep=timestep, timesteps=timesteps)
        actions, _ = agent.act(observations, states, timestep=timestep, timesteps=timesteps)
        next_observations, rewards, terminated, truncated, infos = env.step(actions)
        next_states = env.state()
        agent.record_transition(
            observations=observations, states=states, actions=actions, rewards=rewards,
            next_observations=next_observations, next_states=next_states,
            terminated=terminated, truncated=truncated, infos=infos,
            timestep=timestep, timesteps=timesteps,
        )
        agent.post_interaction(timestep=timestep, timesteps=timesteps)
        observations, states = next_observations, next_states
        timestep += 1
        steps += params.num_envs
        done += len(infos["episodes"])
        training_s += time.perf_counter() - t0
        if done >= next_eval:
            evaluate(done, steps)
            next_eval += eval_every
    wall = time.perf_counter() - start
    return curve, {"training_s": training_s, "wall_s": wall}


# ---------------------------------------------------------------------------
# SK-FACL and pure FACL (the Rust trainer)
# ---------------------------------------------------------------------------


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


# ---------------------------------------------------------------------------
# Records, the search, the figure
# ---------------------------------------------------------------------------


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


def write_atomic(path: Path, data: bytes):
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.")
    # mkstemp makes the file private; the result gets the usual mode (umask).
    umask = os.umask(0)
    os.umask(umask)
    os.fchmod(fd, 0o666 & ~umask)
    try:
        with os.fdopen(fd, "wb") as f:
            f.write(data)
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise


LABELS = {
    "sk-facl": "SK-FACL",
    "facl": "pure FACL",
    "ppo-residual": "PPO residual on the guide",
    "ppo-scratch": "PPO from scratch",
}
COLOURS = {"sk-facl": "C0", "facl": "C2", "ppo-residual": "C3", "ppo-scratch": "C1"}


def figure(records: list, path: Path):
    """One column per game, the greedy score against environment steps (top) and
    training episodes (bottom), both on log scales: each method's median over
    seeds as a line and the seeds' range as a band, from the first evaluation
    after training starts; knowledge control dashed (where residuals start)."""
    import io

    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    games = [g for g in ["case2", "turning", "duel-evader"] if any(r["game"] == g for r in records)]
    fig, axes = plt.subplots(2, len(games), figsize=(5.2 * len(games), 7.6), squeeze=False)
    titles = {
        "case2": "Case 2: mean miss of both pursuers",
        "turning": "Turning evaders: mean held-out miss",
        "duel-evader": "Duel, evader vs KC pursuers: payoff",
    }
    for column, g in enumerate(games):
        rows = [r for r in records if r["game"] == g]
        for row, key in enumerate(["env_steps", "episodes"]):
            ax = axes[row][column]
            for method in LABELS:
                runs = [r for r in rows if r["method"] == method]
                if not runs:
                    continue
                n = min(len(r["curve"]["score"]) for r in runs)
                x = np.array(runs[0]["curve"][key][1:n], dtype=float)
                ys = np.array([r["curve"]["score"][1:n] for r in runs])
                ax.plot(x, np.median(ys, axis=0), color=COLOURS[method],
                        label=f"{LABELS[method]} ({len(runs)} seeds)")
                ax.fill_between(x, ys.min(axis=0), ys.max(axis=0), color=COLOURS[method], alpha=0.2)
            ax.axhline(rows[0]["kc"], color="k", linestyle="--", linewidth=1, label="knowledge control")
            ax.set_xscale("log")
            ax.set_xlabel("environment steps" if key == "env_steps" else "training episodes")
            ax.set_title(titles[g], fontsize=10)
            ax.grid(alpha=0.3)
            if g != "duel-evader":
                ax.set_yscale("log")
            if row == 0:
                ax.legend(fontsize=7)
    fig.tight_layout()
    buffer = io.BytesIO()
    fig.savefig(buffer, format="png", dpi=100, metadata={"Software": None})
    plt.close(fig)
    write_atomic(path, buffer.getvalue())


def _fmt(x, digits=1):
    return "never" if x is None else (f"{x:,.{digits}f}" if isinstance(x, float) else f"{x:,}")


def _spread(values, digits=1):
    values = [v for v in values]
    if any(v is None for v in values):
        done = [v for v in values if v is not None]
        return f"{len(done)} of {len(values)} seeds" + (f" ({', '.join(_fmt(v, digits) for v in done)})" if done else "")
    if len(values) == 1:
        return _fmt(values[0], digits)
    mean = sum(values) / len(values)
    return f"{_fmt(float(mean), digits)} ({_fmt(min(values), digits)}–{_fmt(max(values), digits)})"


GAME_TITLES = {
    "case2": "Case 2, both pursuers learn (greedy miss, mean of P0 and P1; lower is better)",
    "turning": "Turning evaders, held-out behaviours (mean held-out miss of P0 and P1; lower is better)",
    "duel-evader": "The duel's evader against knowledge-control pursuers (payoff; higher is better)",
}


def at_episodes(rec: dict, episodes: int):
    """The score of the last evaluation after at most ``episodes`` episodes."""
    done = [s for e, s in zip(rec["curve"]["episodes"], rec["curve"]["score"]) if e <= episodes]
    return done[-1] if done else None


def summary_markdown(records: list, quick: bool) -> str:
    """The tables of docs/baselines.md, from the records alone."""
    lines = [
        "# Deep-RL baselines: the script's tables",
        "",
        "Written by `python python/benchmarks/deep_rl.py" + (" --quick" if quick else "")
        + "` with docs/data/baselines.json. Per method: mean over seeds (range); episodes to a threshold "
        "per seed (the first evaluation at which every pursuer's miss is at most that fraction of knowledge "
        "control's; for the evader, the first at which its payoff is at least KC's divided by it: 1.43x "
        "and 2x the goal-seeking payoff).",
        "",
    ]
    for game in ["case2", "turning", "duel-evader"]:
        rows = [r for r in records if r["game"] == game]
        if not rows:
            continue
        kc = rows[0]
        # PPO's budget: every method's score after that many episodes, side by side.
        budget = max([r["episodes"] for r in rows if r["method"].startswith("ppo")] or [0])
        lines += [
            f"## {GAME_TITLES[game]}",
            "",
            f"Knowledge control: {_fmt(kc['kc'])} (" + " / ".join(_fmt(p) for p in kc["kc_parts"]) + ")"
            f" over {kc['eval_episodes']} greedy evaluation episode" + ("s." if kc["eval_episodes"] > 1 else "."),
            "",
            f"| method | seeds | episodes to 0.7x KC | episodes to 0.5x KC | at {_fmt(budget)} episodes | final | best | episodes | env steps | wall s | env steps/s (training) |",
            "|---|---:|---|---|---|---|---|---:|---:|---:|---:|",
        ]
        for method in LABELS:
            runs = [r for r in rows if r["method"] == method]
            if not runs:
                continue
            rate = [r.get("env_steps_per_s") for r in runs]
            lines.append(
                f"| {LABELS[method]} | {len(runs)} "
                f"| {', '.join(_fmt(r['episodes_to_0.7kc']) for r in runs)} "
                f"| {', '.join(_fmt(r['episodes_to_0.5kc']) for r in runs)} "
                f"| {_spread([at_episodes(r, budget) for r in runs])} "
                f"| {_spread([r['final'] for r in runs])} | {_spread([r['best'] for r in runs])} "
                f"| {_fmt(runs[0]['episodes'])} | {_fmt(runs[0]['env_steps'])} "
                f"| {_spread([r['wall_s'] for r in runs])} "
                f"| {_spread(rate, 0) if rate[0] is not None else '—'} |"
            )
        lines.append("")
    return "\n".join(lines)


def search_markdown(results: list) -> str:
    """The search's ranked table per method, from its results alone."""
    lines = [
        "# Hyperparameter search on Case 2: the script's table",
        "",
        "Written by `python python/benchmarks/deep_rl.py --search` with docs/data/baselines_search.json. "
        "Score: `skfacl tune`'s (mean over seeds and pursuers of the worse of the final greedy miss and the "
        "worst of the last quarter of evaluations; lower is better). Candidate 0 is skrl's defaults for PPO, "
        "the paper's configuration for the Rust methods (1 is the project's default).",
        "",
        "| method | candidate | score | mean final miss | what |",
        "|---|---:|---:|---:|---|",
    ]
    for method in ["sk-facl", "facl", "facl-abs", "ppo-residual", "ppo-scratch"]:
        rows = sorted((r for r in results if r["method"] == method), key=lambda r: r["score"])
        for r in rows:
            h = r["hyperparameters"]
            if method.startswith("ppo"):
                what = (f"rollouts {h['rollouts']}, epochs {h['learning_epochs']}, mini-batches {h['mini_batches']}, "
                        f"gamma {h['discount_factor']}, lambda {h['gae_lambda']}, lr {h['learning_rate']:.2g}, "
                        f"entropy {h['entropy_loss_scale']}, width {h['hidden']}, initial std {h['initial_std_used']:.3g}")
            else:
                f = h["facl"]
                what = (f"reward {h['reward']['kind']}, s2 {h['features']['angle']}, rates {f['critic_rate']:.3g} / "
                        f"{f['actor_rate']:.3g}, gamma {f['gamma']}, sigma {f['sigma']}, "
                        f"traces {'none' if h['traces'] is None else h['traces']}")
            lines.append(f"| {method} | {r['candidate']} | {r['score']:.1f} | {r['mean_final']:.1f} | {what} |")
    return "\n".join(lines)


def versions() -> dict:
    out = {"python": sys.version.split()[0]}
    for name in ["skfacl", "skrl", "jax", "jaxlib", "flax", "optax", "numpy", "pettingzoo", "gymnasium"]:
        try:
            out[name] = metadata.version(name)
        except metadata.PackageNotFoundError:
            out[name] = None
    return out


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
