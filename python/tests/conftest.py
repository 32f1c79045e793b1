"""Shared fixtures: the command-line binary and scenarios with random starts."""

from __future__ import annotations

import json
import os
import subprocess
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]

# Case 2 with start noise and a capture distance, so that seeds matter and
# episodes can end by a capture.
NOISY_SCENARIO = """\
dt = 1.0
horizon = 200.0
capture_distance = 60.0
capture_check = "sampled"
start_noise = { position = 300.0, heading = 0.3 }

[delta_v]
reading = "actuation"
fraction = 0.3

[evader]
position = [-500.0, -500.0]
heading = 0.25
speed = 50.0

[evader.behaviour]
kind = "straight"

[[pursuers]]
position = [2500.0, -1500.0]
heading = 0.0
speed = 45.0

[[pursuers]]
position = [3200.0, 2500.0]
heading = 3.0
speed = 45.0
"""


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
