"""PPO (skrl's IPPO on its JAX backend, CPU): hyperparameters and the search's
candidates, the policy and value networks (residual or from scratch), the agent
over the wrapped environment, its greedy actor and the training loop with
evaluations. JAX is imported on first use (``agent_lib``), after ``deep_rl.py``
has set its environment (CPU, one thread)."""

from __future__ import annotations

import dataclasses
import math
import time

import numpy as np

from .games import TRAIN_SEED_BASE, BatchParallelEnv, Game, greedy_episodes
from .records import Curve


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
