"""The Gymnasium environments: Gymnasium's checker without a warning, the
single-agent view, and the vector entry point."""

from __future__ import annotations

import json
import warnings

import gymnasium
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env
from gymnasium.vector import AutoresetMode, VectorEnv

import skfacl

OBS_DIM = len(skfacl.OBSERVATION_FIELDS)


@pytest.mark.parametrize(
    "kwargs",
    [
        {"preset": "case2"},
        {"preset": "case3", "action": "heading", "reward": "paper"},
        {"preset": "case1", "render_mode": "rgb_array", "render_size": (240, 200)},
    ],
)
def test_check_env_passes_without_warnings(kwargs, noisy_scenario):
    for options in [kwargs, {"scenario": str(noisy_scenario)}]:
        env = gymnasium.make(skfacl.ENV_ID, **options)
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            check_env(env.unwrapped)
        assert [str(w.message) for w in caught] == []


def test_single_agent_view_matches_the_parallel_env():
    single = gymnasium.make(skfacl.ENV_ID, preset="case3", max_correction=1.0)
    parallel = skfacl.parallel_env("case3", max_correction=1.0)
    assert single.observation_space.shape == (2 * OBS_DIM,)
    assert single.action_space.shape == (2,)
    obs, info = single.reset(seed=4)
    pobs, _ = parallel.reset(seed=4)
    assert np.array_equal(obs, np.concatenate([pobs["pursuer_0"], pobs["pursuer_1"]]))
    rng = np.random.default_rng(0)
    while parallel.agents:
        action = rng.uniform(-1.2, 1.2, size=2)
        obs, reward, terminated, truncated, info = single.step(action)
        pobs, prew, pterm, ptrunc, pinfo = parallel.step(
            {"pursuer_0": action[:1], "pursuer_1": action[1:]}
        )
        assert np.array_equal(obs, np.concatenate([pobs["pursuer_0"], pobs["pursuer_1"]]))
        assert reward == prew["pursuer_0"] + prew["pursuer_1"]
        assert list(info["rewards"]) == [prew["pursuer_0"], prew["pursuer_1"]]
        assert (terminated, truncated) == (pterm["pursuer_0"], ptrunc["pursuer_0"])
        assert list(info["min_distance"]) == [pinfo[a]["min_distance"] for a in pinfo]


def test_vector_entry_point_steps_every_environment_as_a_single_one(noisy_scenario):
    n_envs = 6
    vec = gymnasium.make_vec(
        skfacl.ENV_ID,
        num_envs=n_envs,
        vectorization_mode="vector_entry_point",
        scenario=str(noisy_scenario),
    )
    assert isinstance(vec, VectorEnv) and vec.num_envs == n_envs
    assert vec.metadata["autoreset_mode"] == AutoresetMode.NEXT_STEP
    assert vec.single_action_space.shape == (2,)
    assert vec.action_space.shape == (n_envs, 2)
    singles = [skfacl.PursuitEnv(scenario=str(noisy_scenario)) for _ in range(n_envs)]
    obs, _ = vec.reset(seed=100)
    assert obs in vec.observation_space
    for k, single in enumerate(singles):
        o, _ = single.reset(seed=100 + k)
        assert np.array_equal(obs[k], o)
    rng = np.random.default_rng(2)
    done = np.zeros(n_envs, dtype=bool)
    restarted = np.zeros(n_envs, dtype=bool)
    for _ in range(260):
        actions = rng.uniform(-1, 1, size=(n_envs, 2))
        obs, rewards, terminations, truncations, infos = vec.step(actions)
        assert obs.shape == (n_envs, 2 * OBS_DIM) and rewards.shape == (n_envs,)
        assert infos["min_distance"].shape == (n_envs, 2)
        for k, single in enumerate(singles):
            if done[k]:
                # Next-step autoreset: a new episode at time 0, reward 0.
                if not restarted[k]:
                    assert obs[k][10] == 0.0 and rewards[k] == 0.0
                    assert not terminations[k] and not truncations[k]
                    restarted[k] = True
                continue
            o, r, term, trunc, info = single.step(actions[k])
            assert np.array_equal(obs[k], o)
            assert rewards[k] == r
            assert (terminations[k], truncations[k]) == (term, trunc)
            assert np.array_equal(infos["min_distance_exact"][k], info["min_distance_exact"])
            done[k] = term or trunc
    assert restarted.all()
    assert obs in vec.observation_space


def test_vector_seeds_and_errors():
    vec = skfacl.PursuitVectorEnv(num_envs=3, preset="case1")
    a, _ = vec.reset(seed=[5, 6, 7])
    b, _ = vec.reset(seed=5)
    assert np.array_equal(a, b)
    with pytest.raises(ValueError, match="actions"):
        vec.step(np.zeros((3, 3)))
    with pytest.raises(ValueError, match="actions"):
        vec.step(np.full((3, 2), np.nan))
    with pytest.raises(ValueError, match="seed"):
        vec.reset(seed=[1, 2])
    with pytest.raises(ValueError, match="num_envs"):
        skfacl.PursuitVectorEnv(num_envs=0)
    with pytest.raises(TypeError, match="num_envs"):
        skfacl.PursuitVectorEnv(num_envs=2.5)
    with pytest.raises(TypeError, match="colour"):
        skfacl.PursuitVectorEnv(num_envs=2, colour=1)


def test_single_env_errors():
    env = gymnasium.make(skfacl.ENV_ID, preset="case1")
    env.reset(seed=0)
    with pytest.raises(ValueError, match="actions"):
        env.unwrapped.step(np.zeros(3))
    with pytest.raises(ValueError, match="seed"):
        env.unwrapped.reset(seed=2**64)
    with pytest.raises(ValueError, match="preset"):
        gymnasium.make(skfacl.ENV_ID, preset="nope")


def test_threads_do_not_change_the_results(noisy_scenario):
    runs = []
    for threads in (1, 2):
        vec = skfacl.PursuitVectorEnv(num_envs=9, threads=threads, scenario=str(noisy_scenario))
        obs, _ = vec.reset(seed=3)
        rng = np.random.default_rng(8)
        trace = [obs]
        for _ in range(230):
            obs, rewards, terminations, truncations, _ = vec.step(rng.uniform(-1, 1, (9, 2)))
            trace += [obs, rewards, terminations, truncations]
        runs.append(trace)
    assert all(np.array_equal(a, b) for a, b in zip(*runs))
    with pytest.raises(ValueError, match="threads"):
        skfacl.PursuitVectorEnv(num_envs=2, threads=0)


def test_to_html_writes_the_episode_so_far(tmp_path):
    env = gymnasium.make(skfacl.ENV_ID, preset="case2", render_mode="rgb_array")
    env.reset(seed=0)
    for _ in range(12):
        env.step(np.zeros(2))
    assert env.render().ndim == 3  # rgb_array frames still work
    env.unwrapped.to_html(tmp_path / "episode.html")
    html = (tmp_path / "episode.html").read_text()
    assert html.startswith("<!DOCTYPE html>") and "https://" not in html
    start = html.index('id="skfacl-data">') + len('id="skfacl-data">')
    data = json.loads(html[start : html.index("</script>", start)])
    # The start and twelve steps.
    assert data["episodes"][0]["instants"] == 13
    plain = gymnasium.make(skfacl.ENV_ID, preset="case2")
    plain.reset(seed=0)
    with pytest.raises(RuntimeError, match="render_mode"):
        plain.unwrapped.to_html(tmp_path / "nothing.html")
