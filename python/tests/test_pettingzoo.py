"""The PettingZoo environments: PettingZoo's own conformance tests, determinism,
the meaning of actions, rewards, infos, frames and errors."""

from __future__ import annotations

import json
import math
import warnings
from pathlib import Path

import numpy as np
import pytest
from pettingzoo.test import api_test, parallel_api_test, parallel_seed_test, seed_test

import skfacl


def run_episode(env, policy, seed=None):
    obs, infos = env.reset(seed=seed)
    trace = []
    while env.agents:
        obs, rewards, terminations, truncations, infos = env.step(policy(obs))
        trace.append((obs, rewards, terminations, truncations, infos))
    return trace


@pytest.mark.parametrize("preset", ["case1", "case2", "case3"])
def test_parallel_api(preset):
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        parallel_api_test(skfacl.parallel_env(preset), num_cycles=1000)


def test_parallel_api_with_captures_and_random_starts(noisy_scenario):
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        parallel_api_test(
            skfacl.parallel_env(scenario=str(noisy_scenario), action="heading"), num_cycles=1000
        )


@pytest.mark.parametrize("options", [{}, {"action": "heading", "reward": "paper"}])
def test_parallel_seed(noisy_scenario, options):
    parallel_seed_test(lambda: skfacl.parallel_env(scenario=str(noisy_scenario), **options))
    parallel_seed_test(lambda: skfacl.parallel_env("case3", **options))


def test_aec_api_and_seed(noisy_scenario):
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        api_test(skfacl.env("case2"), num_cycles=500)
    seed_test(lambda: skfacl.env(scenario=str(noisy_scenario)), num_cycles=500)


def test_agents_spaces_and_observations():
    env = skfacl.parallel_env("case2")
    assert env.possible_agents == ["pursuer_0", "pursuer_1"]
    obs, infos = env.reset(seed=0)
    assert env.agents == env.possible_agents
    for i, agent in enumerate(env.agents):
        space = env.observation_space(agent)
        assert space.shape == (len(skfacl.OBSERVATION_FIELDS),) and space.dtype == np.float64
        assert obs[agent] in space
        assert env.action_space(agent).shape == (1,)
        row = dict(zip(skfacl.OBSERVATION_FIELDS, obs[agent]))
        start = [(2500.0, -1500.0, 0.0), (3200.0, 2500.0, 3.0)][i]
        assert (row["x"], row["y"], row["heading"]) == start
        assert (row["evader_x"], row["evader_y"], row["evader_heading"]) == (-500.0, -500.0, 0.25)
        assert row["distance"] == math.hypot(start[0] + 500.0, start[1] + 500.0)
        # Case 2's pursuers believe the nominal speeds (the 30 % error is actuation).
        assert (row["believed_speed"], row["believed_evader_speed"]) == (45.0, 50.0)
        assert (row["time"], row["dt"]) == (0.0, 1.0)
        assert infos[agent]["min_distance"] == row["distance"]
        assert infos[agent]["captured_at"] is None


def test_heading_actions_fly_the_heading():
    env = skfacl.parallel_env("case1", action="heading")
    env.reset(seed=0)
    before = env.reset(seed=0)[0]
    obs, *_ = env.step({"pursuer_0": np.array([0.5]), "pursuer_1": np.array([-1.0])})
    for agent, heading in [("pursuer_0", math.pi / 2), ("pursuer_1", -math.pi)]:
        row, start = obs[agent], before[agent]
        assert row[2] == pytest.approx(heading) or abs(abs(row[2]) - math.pi) < 1e-12
        assert row[0] == pytest.approx(start[0] + 45.0 * math.cos(heading), abs=1e-9)
        assert row[1] == pytest.approx(start[1] + 45.0 * math.sin(heading), abs=1e-9)
        assert row[10] == 1.0


def test_zero_corrections_are_knowledge_control(cli):
    # a = 0 flies the guide law's heading: the knowledge controller of the CLI,
    # bit for bit.
    for preset in ["case1", "case2", "case3"]:
        env = skfacl.parallel_env(preset, max_correction=0.7)
        trace = run_episode(env, lambda obs: {a: np.zeros(1) for a in obs}, seed=0)
        infos = trace[-1][4]
        expected = cli.json("simulate", "--preset", preset, "--method", "kc")
        for agent, p in zip(env.possible_agents, expected["pursuers"]):
            assert infos[agent]["min_distance"] == p["min_distance"]
            assert infos[agent]["min_distance_exact"] == p["min_distance_exact"]
        assert len(trace) == 200 and all(trace[-1][3].values())


def test_seeded_resets_replay_and_unseeded_ones_continue(noisy_scenario, replayed_actions):
    env = skfacl.parallel_env(scenario=str(noisy_scenario), reward="paper")
    policy = replayed_actions(1, 2)

    first = run_episode(env, policy(), seed=11)
    second = run_episode(env, policy())
    replay = run_episode(env, policy(), seed=11)
    assert len(first) == len(replay)
    for a, b in zip(first, replay):
        for x, y in zip(a, b):
            assert x.keys() == y.keys()
        assert all(np.array_equal(a[0][k], b[0][k]) for k in a[0])
        assert a[1] == b[1] and a[4] == b[4]
    # Random starts: an unseeded reset draws another start.
    assert not np.array_equal(first[0][0]["pursuer_0"], second[0][0]["pursuer_0"])
    # The same seed in a new environment gives the same start.
    other = skfacl.parallel_env(scenario=str(noisy_scenario))
    obs, _ = other.reset(seed=11)
    start, _ = env.reset(seed=11)
    assert all(np.array_equal(obs[k], start[k]) for k in obs)


def test_rewards_of_the_configured_reward():
    env = skfacl.parallel_env(
        "case2", reward={"kind": "terminal-miss", "scale": 0.5, "miss": "exact"}
    )
    trace = run_episode(env, lambda obs: {a: np.zeros(1) for a in obs}, seed=0)
    # Terminal miss: 0 until the last step, then -scale * exact miss.
    for _, rewards, *_ in trace[:-1]:
        assert set(rewards.values()) == {0.0}
    _, rewards, _, _, infos = trace[-1]
    for agent in env.possible_agents:
        assert rewards[agent] == pytest.approx(-0.5 * infos[agent]["min_distance_exact"], rel=1e-12)


def test_captures_terminate_every_agent(noisy_scenario):
    # Knowledge control catches the evader from most starts of this scenario.
    env = skfacl.parallel_env(scenario=str(noisy_scenario))
    ended = []
    for seed in range(10):
        trace = run_episode(env, lambda obs: {a: np.zeros(1) for a in obs}, seed=seed)
        _, _, terminations, truncations, infos = trace[-1]
        assert len(set(terminations.values())) == 1 and len(set(truncations.values())) == 1
        if all(terminations.values()):
            captured = [i["captured_at"] for i in infos.values() if i["captured_at"] is not None]
            assert captured and min(captured) <= len(trace)
            assert min(i["distance"] for i in infos.values()) <= 60.0
        ended.append(all(terminations.values()))
    assert any(ended), "no capture in ten episodes"


def test_rgb_frames_show_the_trajectories():
    env = skfacl.parallel_env("case1", render_mode="rgb_array", render_size=(320, 240))
    env.reset(seed=0)
    first = env.render()
    assert first.dtype == np.uint8 and first.ndim == 3 and first.shape[2] == 3
    assert first.shape[0] >= 240 and first.shape[1] >= 320
    for _ in range(60):
        env.step({a: np.zeros(1) for a in env.agents})
    later = env.render()
    assert later.shape == first.shape and not np.array_equal(first, later)
    # No frames without a render mode.
    plain = skfacl.parallel_env("case1")
    plain.reset(seed=0)
    with warnings.catch_warnings(record=True):
        warnings.simplefilter("always")
        assert plain.render() is None


@pytest.mark.parametrize(
    "options, kind, option",
    [
        ({"preset": "nope"}, ValueError, "preset"),
        ({"preset": 3}, TypeError, "preset"),
        ({"dt": -1.0}, ValueError, "dt"),
        ({"dt": "fast"}, TypeError, "dt"),
        ({"dv": 1.5}, ValueError, "dv"),
        ({"dv_reading": "sideways"}, ValueError, "dv_reading"),
        ({"scenario": "/nonexistent/scenario.toml"}, ValueError, "scenario"),
        ({"action": "turn"}, ValueError, "action"),
        ({"max_correction": 4.0}, ValueError, "max_correction"),
        ({"guide": "magic"}, ValueError, "guide"),
        ({"reward": "dense"}, ValueError, "reward"),
        ({"reward": {"kind": "zem-shaping", "scale": "big"}}, ValueError, "reward"),
        ({"reward": 3}, TypeError, "reward"),
        ({"render_mode": "human"}, ValueError, "render_mode"),
        ({"render_size": (10, 10), "render_mode": "rgb_array"}, ValueError, "render_size"),
        ({"colour": "red"}, TypeError, "colour"),
    ],
)
def test_bad_options_name_the_option(options, kind, option, rejects):
    rejects(kind, option, skfacl.parallel_env, **options)


def test_bad_actions_and_steps_after_the_end(rejects):
    env = skfacl.parallel_env("case1")
    env.reset(seed=0)
    rejects(ValueError, "pursuer_1", env.step, {"pursuer_0": np.zeros(1)})
    rejects(ValueError, "actions", env.step, {"pursuer_0": np.zeros(1), "pursuer_1": np.array([np.nan])})
    rejects(ValueError, "shape", env.step, {"pursuer_0": np.zeros(2), "pursuer_1": np.zeros(1)})
    rejects((ValueError, TypeError), "seed", env.reset, seed=-1)
    while env.agents:
        env.step({a: np.zeros(1) for a in env.agents})
    rejects(RuntimeError, "reset", env.step, {a: np.zeros(1) for a in env.possible_agents})
    # The environment is still usable.
    obs, _ = env.reset(seed=0)
    assert obs["pursuer_0"][10] == 0.0


@pytest.mark.parametrize("preset", ["case2", "duel"])
def test_space_dicts_and_the_global_state(preset):
    # The attributes multi-agent libraries read every step (skrl's PettingZoo
    # wrapper, MAPPO's centralised critic): the space dicts and the state.
    env = skfacl.parallel_env(preset)
    assert set(env.observation_spaces) == set(env.possible_agents) == set(env.action_spaces)
    for agent in env.possible_agents:
        assert env.observation_spaces[agent] is env.observation_space(agent)
        assert env.action_spaces[agent] is env.action_space(agent)
    sizes = [env.observation_spaces[a].shape[0] for a in env.possible_agents]
    assert env.state_space.shape == (sum(sizes),) and env.state_space.dtype == np.float64
    assert sizes == ([12, 12, 21] if preset == "duel" else [12, 12])
    with pytest.raises(RuntimeError, match="reset"):
        env.state()
    obs, _ = env.reset(seed=0)
    states = [env.state()]
    while env.agents:
        obs, *_ = env.step({a: env.action_space(a).sample() for a in env.agents})
        states.append(env.state())
        expected = np.concatenate([obs[a] for a in env.possible_agents])
        assert np.array_equal(states[-1], expected)
    assert all(s in env.state_space for s in states)
    # After the episode, the state is the final observations' until the next reset.
    assert np.array_equal(env.state(), states[-1])
    env.reset(seed=0)
    assert np.array_equal(env.state(), states[0])


def test_pettingzoos_state_test(noisy_scenario):
    from pettingzoo.test import state_test

    with warnings.catch_warnings():
        warnings.simplefilter("error")
        state_test(skfacl.env("case2"), skfacl.parallel_env("case2"), num_cycles=300)
        state_test(
            skfacl.env(scenario=str(noisy_scenario)), skfacl.parallel_env(scenario=str(noisy_scenario))
        )
        state_test(skfacl.env("duel"), skfacl.parallel_env("duel"), num_cycles=300)


def _page_data(path):
    html = Path(path).read_text()
    start = html.index('<script type="application/json" id="skfacl-data">')
    start = html.index(">", start) + 1
    return json.loads(html[start : html.index("</script>", start)])


def test_to_html_writes_the_page_of_the_cli_for_the_same_episode(cli, tmp_path):
    # Zero corrections fly knowledge control: the page of this episode holds the
    # same tracks, bit for bit, as the page `skfacl simulate --html` writes.
    env = skfacl.parallel_env("case2", render_mode="rgb_array")
    run_episode(env, lambda obs: {a: np.zeros(1) for a in obs}, seed=0)
    env.to_html(tmp_path / "episode.html")
    cli.run("simulate", "--preset", "case2", "--method", "kc", "--html", str(tmp_path / "cli.html"))
    ours = _page_data(tmp_path / "episode.html")["episodes"][0]
    theirs = _page_data(tmp_path / "cli.html")["episodes"][0]
    assert ours["instants"] == theirs["instants"] == 201
    for key in ["time", "index", "evader", "capture_distance", "goal", "closest"]:
        assert ours[key] == theirs[key], key
    for p, q in zip(ours["pursuers"], theirs["pursuers"]):
        for key in ["x", "y", "heading", "distance", "speed"]:
            assert p[key] == q[key], key
    # No page without a recorded trajectory.
    plain = skfacl.parallel_env("case2")
    plain.reset(seed=0)
    with pytest.raises(RuntimeError, match="render_mode"):
        plain.to_html(tmp_path / "nothing.html")
    assert not (tmp_path / "nothing.html").exists()
