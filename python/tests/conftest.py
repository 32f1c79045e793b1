"""Shared fixtures: the command-line binary and scenarios with random starts."""

from __future__ import annotations

import json
import os
import subprocess
from pathlib import Path

import numpy as np
import pytest

REPO = Path(__file__).resolve().parents[2]

# Case 2 with start noise and a capture distance, so that seeds matter and
# episodes can end by a capture (data/noisy.toml).
NOISY_SCENARIO = (Path(__file__).resolve().parent / "data" / "noisy.toml").read_text()


# The duel (the two-sided game: Case 2's start, a goal for the evader, capture
# distance 10) with start noise: the scripted evader seeks the goal, and seeds
# matter.
NOISY_DUEL = (
    NOISY_SCENARIO.replace("capture_distance = 60.0", "capture_distance = 10.0")
    .replace("{ position = 300.0, heading = 0.3 }", "{ position = 100.0, heading = 0.05 }")
    .replace('kind = "straight"', 'kind = "goal_seeking"')
    + """
[goal]
position = [7251.299373685158, 1479.2316740361834]
radius = 100.0
"""
)


@pytest.fixture
def replayed_actions():
    """``make(seed, agents)``: a maker of policies that play the same uniform random
    actions in [-1, 1] each time, one row of ``agents`` actions per step (200 at
    most) drawn from ``seed``, given to the observed agents in order."""

    def make(seed, agents):
        actions = np.random.default_rng(seed).uniform(-1, 1, size=(200, agents))

        def policy():
            steps = iter(actions)
            return lambda obs: dict(zip(obs, next(steps).reshape(agents, 1)))

        return policy

    return make


@pytest.fixture
def rejects():
    """``rejects(kind, option, call, *args, **kwargs)``: asserts that
    ``call(*args, **kwargs)`` raises ``kind`` with a message matching ``option``."""

    def check(kind, option, call, *args, **kwargs):
        with pytest.raises(kind, match=option):
            call(*args, **kwargs)

    return check


@pytest.fixture
def noisy_duel(tmp_path):
    path = tmp_path / "noisy_duel.toml"
    path.write_text(NOISY_DUEL)
    return path


@pytest.fixture
def noisy_scenario(tmp_path):
    path = tmp_path / "noisy.toml"
    path.write_text(NOISY_SCENARIO)
    return path


class Cli:
    """The `skfacl` command-line binary."""

    def __init__(self, path: Path):
        self.path = path

    def run(self, *args: str) -> str:
        done = subprocess.run(
            [str(self.path), *args], check=True, capture_output=True, text=True
        )
        return done.stdout

    def json(self, *args: str) -> dict:
        return json.loads(self.run(*args, "--json"))


@pytest.fixture(scope="session")
def cli():
    """The binary named by SKFACL_CLI (CI sets it), else the workspace's release
    build; skipped only when neither exists."""
    named = os.environ.get("SKFACL_CLI")
    if named:
        path = Path(named)
        assert path.is_file(), f"SKFACL_CLI={named} is not a file"
        return Cli(path)
    target = Path(os.environ.get("CARGO_TARGET_DIR", REPO / "target"))
    path = target / "release" / "skfacl"
    if not path.is_file():
        pytest.skip("no skfacl binary: build it (cargo build --release) or set SKFACL_CLI")
    return Cli(path)
