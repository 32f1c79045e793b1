"""The trainer and saved policies against the command line: the same seed gives
the same bits."""

from __future__ import annotations

import csv
import math
import sys
import subprocess
from pathlib import Path

import numpy as np
import pytest

import skfacl

RUNS = [
    # (Python keywords, command-line flags)
    (
        {"preset": "case2", "method": "sk-facl", "episodes": 60, "seed": 5, "eval_every": 20},
        ["--preset", "case2", "--method", "sk-facl", "--episodes", "60", "--seed", "5",
         "--eval-every", "20"],
    ),
    (
        {"preset": "case1", "method": "facl", "facl_base": "abs", "config": "paper",
         "episodes": 25, "seed": 1, "dv": 0.2, "dt": 0.5},
        ["--preset", "case1", "--method", "facl", "--facl-base", "abs", "--config", "paper",
         "--episodes", "25", "--seed", "1", "--dv", "0.2", "--dt", "0.5"],
    ),
    (
        {"preset": "case2", "method": "sk-facl", "episodes": 40, "seed": 2,
         "guard_every": 10, "guard_episodes": 3},
        ["--preset", "case2", "--method", "sk-facl", "--episodes", "40", "--seed", "2",
         "--guard-every", "10", "--guard-episodes", "3"],
    ),
    (
        {"preset": "case2", "method": "facl-los", "episodes": 30, "seed": 4, "guard": False},
        ["--preset", "case2", "--method", "facl", "--facl-base", "los", "--episodes", "30",
         "--seed", "4", "--no-guard"],
    ),
]


def read_curve(path: Path, pursuers: int):
    with path.open() as f:
        rows = list(csv.DictReader(f))
    return tuple(
        np.array([[float(r[f"p{i}_{what}"]) for r in rows] for i in range(pursuers)])
        for what in ("min_distance", "min_distance_exact")
    )


@pytest.mark.parametrize("keywords, flags", RUNS)
def test_training_is_the_command_lines_bit_for_bit(cli, tmp_path, keywords, flags):
    result = skfacl.train(**keywords)
    saved, curve = tmp_path / "cli.json", tmp_path / "curve.csv"
    expected = cli.json("train", *flags, "--quiet", "--save", str(saved), "--curve", str(curve))
    assert result.summary == expected
    if keywords.get("guard", True):
        guard = result.summary["guard"]
        assert len(guard["deployed_from"]) == 2
        assert guard["validation_episodes"] >= keywords.get("guard_episodes", 100) * 2
    else:
        assert result.summary["guard"] is None
    minimum, exact = read_curve(curve, 2)
    assert np.array_equal(result.min_distance, minimum)
    assert np.array_equal(result.min_distance_exact, exact)
    assert result.min_distance.shape == (2, keywords["episodes"])
    assert list(result.episode) == list(range(1, keywords["episodes"] + 1))
    assert result.steps == expected["steps"]

    mine = tmp_path / "python.json"
    result.save(mine)
    assert mine.read_bytes() == saved.read_bytes()
    assert result.rules() == cli.run("rules", "--policy", str(saved))
    extra = []
    for option in ("--dv", "--dt"):
        if option in flags:
            extra += [option, flags[flags.index(option) + 1]]
    simulate = cli.json("simulate", "--preset", keywords["preset"], *extra,
                        "--policy", str(saved), "--seed", "7")
    options = {k: keywords[k] for k in ("dv", "dt") if k in keywords}
    assert result.evaluate(seed=7, preset=keywords["preset"], **options) == simulate
    if not options:
        assert result.evaluate(seed=7) == simulate

    policy = skfacl.load_policy(saved)
    assert policy.method == expected["method"]
    other = cli.json("simulate", "--preset", "case3", "--policy", str(saved), "--seed", "2")
    assert policy.simulate(preset="case3", seed=2) == other


def test_knowledge_control_and_the_evaluation_of_a_run(cli):
    result = skfacl.train(preset="case3", method="kc", episodes=1, seed=0)
    assert result.evaluate() == cli.json("simulate", "--preset", "case3", "--method", "kc")
    with pytest.raises(ValueError, match="method"):
        result.save("never.json")
    with pytest.raises(ValueError, match="method"):
        result.rules()


def test_a_policy_replays_the_clis_episode_in_the_environment(cli, tmp_path):
    result = skfacl.train(preset="case2", episodes=40, seed=9)
    path = tmp_path / "p.json"
    result.save(path)
    expected = cli.json("simulate", "--preset", "case2", "--policy", str(path), "--seed", "9")

    # Headings flown exactly (`step_headings`): the same episode, bit for bit, in
    # the parallel and the single-agent environment.
    policy = skfacl.load_policy(path)
    env = skfacl.parallel_env("case2")
    obs, _ = env.reset(seed=9)
    while env.agents:
        obs, _, _, _, infos = env.step_headings(policy.headings(obs))
    for agent, p in zip(env.possible_agents, expected["pursuers"]):
        assert infos[agent]["min_distance"] == p["min_distance"]
        assert infos[agent]["min_distance_exact"] == p["min_distance_exact"]
    single = skfacl.PursuitEnv("case2")
    obs, _ = single.reset(seed=9)
    done = False
    while not done:
        obs, _, terminated, truncated, info = single.step_headings(policy.headings(obs))
        done = terminated or truncated
    assert list(info["min_distance"]) == [p["min_distance"] for p in expected["pursuers"]]

    # Through the normalised actions of each action meaning: the same episode up to
    # the rounding of the normalisation.
    for action, options in [("correction", {}), ("correction", {"max_correction": 2.0}),
                            ("heading", {})]:
        policy = skfacl.load_policy(path, action=action, **options)
        env = skfacl.parallel_env("case2", action=action, **options)
        obs, _ = env.reset(seed=9)
        while env.agents:
            obs, _, _, _, infos = env.step(policy(obs))
        for agent, p in zip(env.possible_agents, expected["pursuers"]):
            assert infos[agent]["min_distance"] == pytest.approx(p["min_distance"], rel=1e-9)

    # A batch of rows keeps one memory per row.
    policy = skfacl.load_policy(path)
    vec = skfacl.PursuitVectorEnv(num_envs=3, preset="case2")
    obs, _ = vec.reset(seed=9)
    for _ in range(200):
        obs, _, _, truncations, infos = vec.step(policy(obs))
    assert truncations.all()
    for row in infos["min_distance"]:
        assert list(row) == pytest.approx([p["min_distance"] for p in expected["pursuers"]],
                                          rel=1e-9)


def test_the_learning_curve_and_progress():
    calls = []
    result = skfacl.train(preset="case2", episodes=250, seed=2, config="paper",
                          progress=lambda done, total: calls.append((done, total)))
    assert calls == [(100, 250), (200, 250), (250, 250)]
    assert result.min_distance.dtype == np.float64
    assert np.all(result.min_distance_exact <= result.min_distance)
    assert np.all(np.isfinite(result.min_distance))
    assert repr(result) == "TrainResult(method='sk-facl', scenario='case2', episodes=250, seed=2)"


@pytest.mark.parametrize(
    "keywords, kind, name",
    [
        ({"method": "ppo"}, ValueError, "method"),
        ({"method": "facl", "guide": "apollonius"}, ValueError, "guide"),
        ({"facl_base": "abs"}, ValueError, "facl_base"),
        ({"episodes": 0}, ValueError, "episodes"),
        ({"episodes": "10"}, TypeError, "episodes"),
        ({"episodes": 10**12}, ValueError, "episodes"),
        ({"seed": -1}, ValueError, "seed"),
        ({"seed": 1.5}, TypeError, "seed"),
        ({"eval_every": 0}, ValueError, "eval_every"),
        ({"config": "best"}, ValueError, "config"),
        ({"config": {"facl": {"critic_rate": 5.0}}}, ValueError, "critic_rate"),
        ({"config": {"colour": 1}}, ValueError, "colour"),
        ({"preset": "case9"}, ValueError, "preset"),
        ({"dt": 0.0}, ValueError, "dt"),
        ({"colour": 1}, TypeError, "colour"),
        ({"progress": 3}, TypeError, "progress"),
        ({"guard": "yes"}, TypeError, "guard"),
        ({"guard_every": 0}, ValueError, "guard_every"),
        ({"guard_episodes": 10**6}, ValueError, "guard_episodes"),
    ],
)
def test_bad_training_options_name_the_option(keywords, kind, name):
    with pytest.raises(kind, match=name):
        skfacl.train(**{"episodes": 2, **keywords})


def test_a_failing_progress_callback_is_raised_after_the_run():
    def progress(done, total):
        raise KeyError("stop")

    with pytest.raises(KeyError, match="stop"):
        skfacl.train(preset="case1", episodes=100, progress=progress)


def test_bad_policy_files(tmp_path):
    with pytest.raises(ValueError, match="path"):
        skfacl.load_policy(tmp_path / "missing.json")
    bad = tmp_path / "bad.json"
    bad.write_text('{"format": "something-else", "version": 1}')
    with pytest.raises(ValueError, match="format"):
        skfacl.load_policy(bad)
    result = skfacl.train(preset="case1", episodes=3)
    good = tmp_path / "good.json"
    result.save(good)
    with pytest.raises(ValueError, match="action"):
        skfacl.load_policy(good, action="turn")
    policy = skfacl.load_policy(good)
    with pytest.raises(ValueError, match="obs"):
        policy(np.zeros(5))
    with pytest.raises(ValueError, match="pursuer_1"):
        policy({"pursuer_0": np.zeros(12)})
    with pytest.raises(ValueError, match="preset"):
        policy.simulate(preset="nope")
    with pytest.raises(ValueError, match="path"):
        result.save(tmp_path / "no" / "such" / "folder" / "p.json")


def test_the_example_script_runs(tmp_path):
    example = Path(__file__).resolve().parents[1] / "examples" / "train_sk_facl.py"
    done = subprocess.run(
        [sys.executable, str(example), "--episodes", "50", "--out", str(tmp_path / "curve.png")],
        check=True, capture_output=True, text=True,
    )
    assert "greedy evaluation" in done.stdout
    lines = [line for line in done.stdout.splitlines() if "min distance" in line]
    assert len(lines) == 2 and all(math.isfinite(float(l.split()[-1])) for l in lines)
