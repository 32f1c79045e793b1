"""The deep-RL baselines (python/benchmarks/deep_rl.py, the extra ``baselines``):
a residual policy whose output is zero plays the guide bit for bit through
skrl's own PettingZoo wrapper, so the baseline sees the same game."""

from __future__ import annotations

import importlib.util
import sys
from pathlib import Path

import numpy as np
import pytest

import skfacl

REPO = Path(__file__).resolve().parents[2]

pytest.importorskip("skrl", reason="the baselines need the extra: pip install './python[baselines]'")


def deep_rl():
    name = "skfacl_deep_rl_benchmark"
    if name not in sys.modules:
        spec = importlib.util.spec_from_file_location(name, REPO / "python" / "benchmarks" / "deep_rl.py")
        module = importlib.util.module_from_spec(spec)
        sys.modules[name] = module
        spec.loader.exec_module(module)
    return sys.modules[name]


def residual_agent(env):
    d = deep_rl()
    lib = d.agent_lib()
    return d.build_ippo(lib, env, d.PpoParams(num_envs=env.num_envs), residual=True)


def play_through_wrapper(env, agent):
    """One greedy episode through skrl's wrapper (num_envs 1): the agent's mean
    actions, as skrl's trainer passes actions, to the end of the episode."""
    import jax.numpy as jnp

    observations, _ = env.reset()
    states = env.state()
    steps = 0
    while True:
        _, outputs = agent.act(observations, states, timestep=steps, timesteps=1000)
        means = {a: outputs[a]["mean_actions"] for a in env.possible_agents}
        for a in means:
            assert np.array_equal(np.asarray(means[a]), np.zeros((1, 1)))
            assert isinstance(means[a], type(jnp.zeros(1)))
        observations, _, terminated, truncated, infos = env.step(means)
        states = env.state()
        steps += 1
        if not env.agents:
            return infos, steps


def test_a_zero_residual_through_skrls_wrapper_is_knowledge_control(cli):
    from skrl.envs.wrappers.jax import wrap_env

    env = wrap_env(skfacl.parallel_env("case2"), wrapper="pettingzoo")
    assert env.num_envs == 1 and env.possible_agents == ["pursuer_0", "pursuer_1"]
    assert env.state_space("pursuer_0").shape == (24,)
    agent = residual_agent(env)
    infos, steps = play_through_wrapper(env, agent)
    expected = cli.json("simulate", "--preset", "case2", "--method", "kc")
    assert steps == 200
    for agent_name, p in zip(["pursuer_0", "pursuer_1"], expected["pursuers"]):
        assert infos[agent_name]["min_distance"] == p["min_distance"]
        assert infos[agent_name]["min_distance_exact"] == p["min_distance_exact"]


def test_a_zero_residual_evader_through_skrls_wrapper_is_goal_seeking(cli):
    from skrl.envs.wrappers.jax import wrap_env

    d = deep_rl()
    batch = d.BatchParallelEnv(3, ["evader_0"], 0, {"preset": "duel"})
    env = wrap_env(batch, wrapper="pettingzoo")
    assert env.num_envs == 3 and env.possible_agents == ["evader_0"]
    agent = residual_agent(env)
    observations, _ = env.reset()
    states = env.state()
    finished = []
    while len(finished) < 3:
        _, outputs = agent.act(observations, states, timestep=0, timesteps=1)
        observations, _, _, _, infos = env.step({"evader_0": outputs["evader_0"]["mean_actions"]})
        states = env.state()
        finished += infos["episodes"]
    expected = cli.json("simulate", "--preset", "duel", "--method", "kc")["evader"]
    for info in finished:
        for key in ["min_distance", "min_distance_exact", "payoff", "reached_goal", "reached_goal_at"]:
            assert info["evader_0"][key] == expected[key], key


def test_the_batch_resets_a_finished_copy_in_the_same_step():
    d = deep_rl()
    batch = d.BatchParallelEnv(2, ["pursuer_0", "pursuer_1"], 5, {"preset": "case1"})
    obs, _ = batch.reset()
    assert obs["pursuer_0"].shape == (2, 12) and batch.state().shape == (2, 24)
    zeros = {a: np.zeros((2, 1)) for a in batch.possible_agents}
    for step in range(200):
        obs, rewards, terminated, truncated, infos = batch.step(zeros)
        assert rewards["pursuer_0"].shape == (2,)
        if step < 199:
            assert infos["episodes"] == [] and not truncated["pursuer_1"].any()
    assert truncated["pursuer_0"].all() and len(infos["episodes"]) == 2
    # The returned observation is the next episode's first.
    assert (obs["pursuer_0"][:, 10] == 0.0).all()
    with pytest.raises(ValueError, match="learners"):
        d.BatchParallelEnv(1, ["pursuer_7"], 0, {"preset": "case1"})


def test_the_threshold_and_search_scores():
    d = deep_rl()
    curve = d.Curve()
    for episodes, parts in [(0, [100.0, 40.0]), (64, [60.0, 30.0]), (128, [49.0, 19.0]), (192, [70.0, 10.0])]:
        curve.add(episodes, episodes * 200, 0.0, float(np.mean(parts)), parts)
    assert d.first_at(curve, [100.0, 40.0], 0.7, "miss") == 128
    assert d.first_at(curve, [100.0, 40.0], 0.5, "miss") == 128
    assert d.first_at(curve, [100.0, 40.0], 0.1, "miss") is None
    # tune's score: per pursuer the worse of the final and the last quarter's worst.
    assert d.search_score(curve, "miss") == pytest.approx((70.0 + 10.0) / 2)
    payoff = d.Curve()
    for episodes, p in [(0, 50.0), (64, 80.0), (128, 101.0)]:
        payoff.add(episodes, episodes * 150, 0.0, p, [p])
    assert d.first_at(payoff, [50.0], 0.5, "payoff") == 128
    assert d.first_at(payoff, [50.0], 0.7, "payoff") == 64
