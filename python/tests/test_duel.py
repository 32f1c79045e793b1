"""The two-sided game (preset ``duel``) in PettingZoo and Gymnasium: the evader as
agent ``evader_0``, its spaces, observations, actions, rewards and infos, the same
game as the command line, and the evader kept scripted."""

from __future__ import annotations

import math
import warnings

import gymnasium
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env
from pettingzoo.test import api_test, parallel_api_test, parallel_seed_test

import skfacl

AGENTS = ["pursuer_0", "pursuer_1", "evader_0"]


def run_episode(env, policy, seed=None):
    obs, infos = env.reset(seed=seed)
    trace = [(obs, None, None, None, infos)]
    while env.agents:
        trace.append(env.step(policy(obs if len(trace) == 1 else trace[-1][0])))
    return trace


def zeros(obs):
    return {a: np.zeros(1) for a in obs}


@pytest.mark.parametrize("options", [{}, {"action": "heading"}, {"evader_action": "heading"}])
def test_parallel_api_with_the_evader(options, noisy_duel):
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        env = skfacl.parallel_env("duel", **options)
        assert env.possible_agents == AGENTS
        parallel_api_test(env, num_cycles=1000)
        parallel_api_test(skfacl.parallel_env(scenario=str(noisy_duel), **options), num_cycles=1000)


def test_parallel_seed_with_the_evader(noisy_duel):
    parallel_seed_test(lambda: skfacl.parallel_env("duel"))
    parallel_seed_test(lambda: skfacl.parallel_env(scenario=str(noisy_duel), evader_action="heading"))


def test_aec_api_with_the_evader():
    env = skfacl.env("duel")
    assert env.possible_agents == AGENTS
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        api_test(env, num_cycles=500)
    # The only remarks: the evader observes more than a pursuer, by design.
    assert {str(w.message) for w in caught} == {
        "Agents have different observation space sizes",
        "Observations are different shapes",
    }


def test_seeded_resets_replay_the_duel(noisy_duel, replayed_actions):
    env = skfacl.parallel_env(scenario=str(noisy_duel))
    policy = replayed_actions(3, len(AGENTS))

    first = run_episode(env, policy(), seed=5)
    other = run_episode(env, policy(), seed=6)
    replay = run_episode(env, policy(), seed=5)
    assert len(first) == len(replay)
    for a, b in zip(first, replay):
        assert all(np.array_equal(a[0][k], b[0][k]) for k in a[0])
        assert a[1:] == b[1:]
    assert not np.array_equal(first[0][0]["evader_0"], other[0][0]["evader_0"])


def test_spaces_contain_every_observation(noisy_duel):
    env = skfacl.parallel_env(scenario=str(noisy_duel))
    fields = env.observation_fields("evader_0")
    assert env.observation_fields("pursuer_0") == list(skfacl.OBSERVATION_FIELDS)
    assert env.observation_space("evader_0").shape == (len(fields),) == (21,)
    assert env.observation_space("pursuer_0").shape == (len(skfacl.OBSERVATION_FIELDS),)
    for agent in AGENTS:
        assert env.action_space(agent) == gymnasium.spaces.Box(-1.0, 1.0, (1,), np.float64)
    rng = np.random.default_rng(0)
    for seed in range(3):
        obs, _ = env.reset(seed=seed)
        while env.agents:
            for agent in AGENTS:
                assert obs[agent] in env.observation_space(agent), agent
            obs, *_ = env.step({a: rng.uniform(-1, 1, size=1) for a in env.agents})
        for agent in AGENTS:
            assert obs[agent] in env.observation_space(agent), agent


def test_the_evader_observes_itself_its_goal_and_the_pursuers():
    env = skfacl.parallel_env("duel", evader_action="heading")
    obs, infos = env.reset(seed=0)
    fields = env.observation_fields("evader_0")
    row = dict(zip(fields, obs["evader_0"]))
    assert (row["x"], row["y"], row["heading"], row["speed"]) == (-500.0, -500.0, 0.25, 50.0)
    # The duel's goal lies on the evader's start course, 160 s ahead.
    goal = (-500.0 + 8000.0 * math.cos(0.25), -500.0 + 8000.0 * math.sin(0.25))
    assert row["goal_x"] == pytest.approx(goal[0]) and row["goal_y"] == pytest.approx(goal[1])
    assert row["goal_radius"] == 100.0
    assert row["goal_distance"] == pytest.approx(8000.0)
    assert row["guide_heading"] == pytest.approx(0.25)
    for i, p in enumerate(["pursuer_0", "pursuer_1"]):
        mine = dict(zip(skfacl.OBSERVATION_FIELDS, obs[p]))
        assert (row[f"pursuer_{i}_x"], row[f"pursuer_{i}_y"]) == (mine["x"], mine["y"])
        assert row[f"pursuer_{i}_heading"] == mine["heading"]
        assert row[f"pursuer_{i}_distance"] == mine["distance"]
        # The truth: 30 % slower than the 45 the pursuers believe.
        assert row[f"pursuer_{i}_speed"] == pytest.approx(31.5)
    assert (row["time"], row["dt"]) == (0.0, 1.0)
    info = infos["evader_0"]
    assert info["distance"] == min(row["pursuer_0_distance"], row["pursuer_1_distance"])
    assert info["reached_goal"] is False and info["payoff"] == 0.0
    # A heading action flies the heading: straight up.
    obs, *_ = env.step({"pursuer_0": np.zeros(1), "pursuer_1": np.zeros(1), "evader_0": np.array([0.5])})
    after = dict(zip(fields, obs["evader_0"]))
    assert after["heading"] == pytest.approx(math.pi / 2)
    assert after["x"] == pytest.approx(-500.0, abs=1e-9)
    assert after["y"] == pytest.approx(-450.0)


@pytest.mark.parametrize("options", [{"evader_max_correction": 0.4}, {"evader": "scripted"}])
def test_the_goal_seeking_evader_is_the_command_lines_duel(cli, options):
    # No correction for anyone: knowledge control against the evader's goal-seeking
    # guide, which is the duel's scripted evader of `skfacl simulate`, bit for bit.
    env = skfacl.parallel_env("duel", **options)
    trace = run_episode(env, zeros, seed=0)
    infos, terminations = trace[-1][4], trace[-1][2]
    expected = cli.json("simulate", "--preset", "duel", "--method", "kc")
    for agent, p in zip(["pursuer_0", "pursuer_1"], expected["pursuers"]):
        assert infos[agent]["min_distance"] == p["min_distance"]
        assert infos[agent]["min_distance_exact"] == p["min_distance_exact"]
        assert infos[agent]["captured_at"] == p["captured_at"]
    evader = expected["evader"]
    assert evader["reached_goal"] and all(terminations.values())
    assert len(trace) - 1 == evader["reached_goal_at"]
    if "evader_0" in env.possible_agents:
        info = infos["evader_0"]
        for key in ["min_distance", "min_distance_exact", "captured_at", "payoff", "reached_goal"]:
            assert info[key] == evader[key], key
        assert info["reached_goal_at"] == evader["reached_goal_at"]
        assert info["goal_distance"] <= 100.0
    else:
        assert env.possible_agents == ["pursuer_0", "pursuer_1"]


def test_the_evaders_return_is_the_payoff_up_to_start_constants():
    # The evader's reward shapes with its predicted payoff: an episode that reaches
    # the goal returns scale * (payoff - m_0 + D_0 - D_T) (docs/two-sided.md).
    scale = 0.02
    env = skfacl.parallel_env("duel", evader_reward={"scale": scale})
    trace = run_episode(env, zeros, seed=0)
    first, last = trace[0], trace[-1]
    returns = sum(step[1]["evader_0"] for step in trace[1:])
    info = last[4]["evader_0"]
    assert info["reached_goal"]
    d0, dt = first[0]["evader_0"][7], last[0]["evader_0"][7]
    m0 = first[4]["evader_0"]["min_distance"]
    assert returns == pytest.approx(scale * (info["payoff"] - m0 + d0 - dt), rel=1e-9)
    # Failing the goal costs the failure penalty on top: flying away for good.
    away = run_episode(
        skfacl.parallel_env("duel", evader_action="heading", evader_reward={"scale": scale}),
        lambda obs: {**zeros(obs), "evader_0": np.array([1.0])},
        seed=0,
    )
    end = away[-1][4]["evader_0"]
    assert not end["reached_goal"] and all(away[-1][3].values())
    assert away[-1][1]["evader_0"] < -scale * 1000.0


def test_a_capture_ends_the_duel_for_every_agent():
    # The evader flies straight at pursuer_0 (absolute headings) and is caught.
    env = skfacl.parallel_env("duel", evader_action="heading")
    fields = env.observation_fields("evader_0")
    x, y = fields.index("x"), fields.index("y")
    px, py = fields.index("pursuer_0_x"), fields.index("pursuer_0_y")

    def into_pursuer_0(obs):
        e = obs["evader_0"]
        heading = math.atan2(e[py] - e[y], e[px] - e[x])
        return {**zeros(obs), "evader_0": np.array([heading / math.pi])}

    trace = run_episode(env, into_pursuer_0, seed=0)
    _, rewards, terminations, truncations, infos = trace[-1]
    assert set(terminations) == set(AGENTS) and all(terminations.values())
    assert not any(truncations.values())
    info = infos["evader_0"]
    assert info["captured_at"] == len(trace) - 1 == infos["pursuer_0"]["captured_at"]
    assert info["distance"] <= 10.0 and info["min_distance"] == info["distance"]
    assert info["payoff"] == 0.0 and not info["reached_goal"]


def test_rgb_frames_of_the_duel():
    env = skfacl.parallel_env("duel", render_mode="rgb_array", render_size=(320, 240))
    env.reset(seed=0)
    first = env.render()
    for _ in range(40):
        env.step(zeros(env.agents))
    later = env.render()
    assert later.dtype == np.uint8 and later.shape == first.shape and later.shape[2] == 3
    assert not np.array_equal(first, later)


@pytest.mark.parametrize(
    "options, kind, option",
    [
        ({"evader": "boss"}, ValueError, "evader"),
        ({"evader": 1}, TypeError, "evader"),
        ({"evader_action": "turn"}, ValueError, "evader_action"),
        ({"evader_max_correction": 9.0}, ValueError, "evader_max_correction"),
        ({"action": "heading", "evader_max_correction": 0.5}, ValueError, "evader_max_correction"),
        ({"evader_reward": "dense"}, ValueError, "evader_reward"),
        ({"evader_reward": {"failure": -1.0}}, ValueError, "evader_reward"),
        ({"evader_reward": {"colour": 1}}, ValueError, "evader_reward"),
        ({"evader_reward": 3}, TypeError, "evader_reward"),
        ({"evader": "scripted", "evader_action": "heading"}, ValueError, "evader_action"),
        ({"preset": "case2", "evader": "agent"}, ValueError, "evader"),
        ({"preset": "case2", "evader_reward": "default"}, ValueError, "evader_reward"),
    ],
)
def test_bad_evader_options_name_the_option(options, kind, option, rejects):
    rejects(kind, option, skfacl.parallel_env, **{"preset": "duel", **options})


def test_bad_evader_actions(rejects):
    env = skfacl.parallel_env("duel")
    env.reset(seed=0)
    pursuers = {"pursuer_0": np.zeros(1), "pursuer_1": np.zeros(1)}
    rejects(ValueError, "evader_0", env.step, pursuers)
    rejects(ValueError, "evader_0", env.step, {**pursuers, "evader_0": np.array([np.inf])})
    obs, *_ = env.step(zeros(AGENTS))
    assert obs["evader_0"][-2] == 1.0


def test_the_paper_cases_have_no_evader_agent():
    for preset in ["case1", "case2", "case3"]:
        assert skfacl.parallel_env(preset).possible_agents == ["pursuer_0", "pursuer_1"]


def test_gymnasium_plays_the_duels_evader_scripted():
    env = gymnasium.make(skfacl.ENV_ID, preset="duel")
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        check_env(env.unwrapped)
    assert [str(w.message) for w in caught] == []
    assert env.action_space.shape == (2,)
    parallel = skfacl.parallel_env("duel", evader="scripted")
    obs, _ = env.reset(seed=0)
    pobs, _ = parallel.reset(seed=0)
    rng = np.random.default_rng(1)
    while parallel.agents:
        action = rng.uniform(-1, 1, size=2)
        obs, reward, terminated, truncated, info = env.step(action)
        pobs, prew, pterm, *_ = parallel.step({"pursuer_0": action[:1], "pursuer_1": action[1:]})
        assert np.array_equal(obs, np.concatenate([pobs["pursuer_0"], pobs["pursuer_1"]]))
        assert reward == prew["pursuer_0"] + prew["pursuer_1"]
        assert terminated == pterm["pursuer_0"]
    with pytest.raises(ValueError, match="evader"):
        gymnasium.make(skfacl.ENV_ID, preset="duel", evader="agent")
    with pytest.raises(ValueError, match="evader_action"):
        gymnasium.make(skfacl.ENV_ID, preset="duel", evader_action="heading")


def test_the_vector_env_steps_the_duel(noisy_duel):
    vec = gymnasium.make_vec(
        skfacl.ENV_ID, num_envs=4, vectorization_mode="vector_entry_point", scenario=str(noisy_duel)
    )
    singles = [skfacl.PursuitEnv(scenario=str(noisy_duel)) for _ in range(4)]
    obs, _ = vec.reset(seed=20)
    for k, single in enumerate(singles):
        assert np.array_equal(obs[k], single.reset(seed=20 + k)[0])
    rng = np.random.default_rng(4)
    for _ in range(150):
        actions = rng.uniform(-1, 1, size=(4, 2))
        obs, rewards, terminated, truncated, infos = vec.step(actions)
        for k, single in enumerate(singles):
            o, r, te, tr, info = single.step(actions[k])
            assert np.array_equal(obs[k], o) and rewards[k] == r and terminated[k] == te
            assert np.array_equal(infos["min_distance"][k], info["min_distance"])
    with pytest.raises(ValueError, match="evader"):
        gymnasium.make_vec(
            skfacl.ENV_ID, num_envs=2, vectorization_mode="vector_entry_point", preset="duel",
            evader="agent",
        )
