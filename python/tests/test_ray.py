"""Sweeps on a real Ray cluster (``python -m skfacl.ray``): the same bytes as the sweep
run in one process, across two nodes and when one of them dies, and clear errors in a
bounded time. Runs against the cluster of ``.ci/ray-cluster`` (SKFACL_RAY_ADDRESS),
skipped without one."""

from __future__ import annotations

import filecmp
import json
import os
import re
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

import pytest

pytest.importorskip("ray")

ADDRESS = os.environ.get("SKFACL_RAY_ADDRESS")
pytestmark = pytest.mark.skipif(
    not ADDRESS, reason="needs a Ray cluster (.ci/ray-cluster sets SKFACL_RAY_ADDRESS)"
)

REPO = Path(__file__).resolve().parents[2]
CLI = os.environ.get("SKFACL_CLI", str(REPO / "target" / "release" / "skfacl"))

# A quick sweep; the kill test's runs are longer, so that jobs are in flight when the
# second node dies.
QUICK = ["reproduce", "--quick"]
LONGER = ["reproduce", "--quick", "--episodes", "3000"]


def skfacl(*args, **kwargs):
    return subprocess.run([CLI, *args], capture_output=True, text=True, timeout=600, **kwargs)


def ray_sweep(*args, timeout=300):
    """``python -m skfacl.ray ARGS`` as a user runs it, within ``timeout`` seconds."""
    return subprocess.run(
        [sys.executable, "-m", "skfacl.ray", *args],
        capture_output=True,
        text=True,
        timeout=timeout,
        env={**os.environ, "SKFACL_CLI": CLI},
        cwd=Path(args[1]).parent,  # the installed package, not the sources beside the tests
    )


def in_process(sweep, out: Path) -> Path:
    done = skfacl(*sweep, "--quiet", "--out", str(out))
    assert done.returncode == 0, done.stderr
    return out


def jobs_file(sweep, path: Path) -> Path:
    done = skfacl("jobs", *sweep)
    assert done.returncode == 0, done.stderr
    path.write_text(done.stdout)
    return path


def files(root: Path) -> list[str]:
    return sorted(str(p.relative_to(root)) for p in root.rglob("*") if p.is_file())


def assert_same_bytes(a: Path, b: Path):
    names = files(a)
    assert names == files(b)
    assert len(names) > 60
    _, mismatch, errors = filecmp.cmpfiles(a, b, names, shallow=False)
    assert mismatch == [] and errors == []


def nodes_used(stdout: str) -> int:
    found = re.search(r"^(\d+) jobs ran \(([^)]*)\)", stdout, re.M)
    assert found, stdout
    return len(found.group(2).split(", "))


@pytest.fixture(scope="module")
def quick(tmp_path_factory):
    """The quick sweep: its jobs file and its files as written by the sweep command."""
    root = tmp_path_factory.mktemp("quick")
    return jobs_file(QUICK, root / "jobs.jsonl"), in_process(QUICK, root / "in-process")


def test_a_sweep_across_both_nodes_writes_the_bytes_of_the_in_process_sweep(quick, tmp_path):
    jobs, expected = quick
    out = tmp_path / "ray"
    done = ray_sweep("run", str(jobs), "--out", str(out), "--address", ADDRESS,
                     "--collect", " ".join(QUICK), "--timeout", "240")
    assert done.returncode == 0, done.stderr
    assert nodes_used(done.stdout) == 2, done.stdout
    assert_same_bytes(expected, out)
    # Again with --resume: every result is kept, nothing runs, the same bytes.
    again = ray_sweep("run", str(jobs), "--out", str(out), "--address", ADDRESS,
                      "--collect", " ".join(QUICK), "--resume")
    assert again.returncode == 0, again.stderr
    assert again.stdout.startswith("0 jobs ran (none), 60 kept"), again.stdout
    assert_same_bytes(expected, out)


def test_an_unreachable_address_is_refused_quickly(quick, tmp_path):
    jobs, _ = quick
    start = time.monotonic()
    done = ray_sweep("run", str(jobs), "--out", str(tmp_path / "out"), "--address",
                     "127.0.0.1:1", "--connect-timeout", "5", timeout=60)
    assert done.returncode == 1
    assert "--address: no Ray cluster answers at 127.0.0.1:1" in done.stderr, done.stderr
    assert "Traceback" not in done.stderr
    assert time.monotonic() - start < 30
    assert not list((tmp_path / "out" / "runs").glob("*.json"))


def test_a_line_of_another_version_is_refused_before_anything_runs(quick, tmp_path):
    jobs, _ = quick
    lines = jobs.read_text().splitlines()
    first = json.loads(lines[0])
    version = first["skfacl"]
    first["skfacl"] = "0.0.1"
    older = tmp_path / "older.jsonl"
    older.write_text("\n".join([lines[1], json.dumps(first)]) + "\n")
    done = ray_sweep("run", str(older), "--out", str(tmp_path / "out"), "--address", ADDRESS,
                     "--collect", " ".join(QUICK), timeout=60)
    assert done.returncode == 1
    assert 'line 2: a job of skfacl "0.0.1"' in done.stderr, done.stderr
    assert f"this is skfacl {version}" in done.stderr
    assert not (tmp_path / "out" / "summary.json").exists()
    assert not list((tmp_path / "out" / "runs").glob("*.json"))


@pytest.mark.parametrize(
    "change, options, message",
    [
        (lambda job: job.pop("skfacl"), {}, "line 1: a job of no version (field 'skfacl')"),
        (lambda job: job.pop("sweep"), {}, "line 1: not a job line of `skfacl jobs`"),
        (lambda job: None, {"max_retries": -1}, "max_retries (--max-retries): -1 is negative"),
        (lambda job: None, {"timeout": 0}, "timeout (--timeout): 0 is not a positive"),
        (lambda job: None, {"connect_timeout": -1}, "connect_timeout (--connect-timeout)"),
    ],
)
def test_bad_lines_and_options_are_refused_naming_them(quick, tmp_path, change, options, message):
    from skfacl.ray import SweepError, run

    jobs, _ = quick
    job = json.loads(jobs.read_text().splitlines()[0])
    change(job)
    with pytest.raises(SweepError, match=re.escape(message)):
        run([json.dumps(job)], tmp_path / "out", address=ADDRESS, **options)
    assert not list((tmp_path / "out" / "runs").glob("*.json"))


def test_a_job_that_fails_on_the_cluster_stops_the_sweep_and_nothing_is_collected(
    quick, tmp_path
):
    jobs, _ = quick
    lines = jobs.read_text().splitlines()
    learning = next(line for line in lines if '"episodes":400,' in line)
    huge = learning.replace('"episodes":400,', '"episodes":100000000000,', 1)
    bad = tmp_path / "bad.jsonl"
    bad.write_text(huge + "\n")
    done = ray_sweep("run", str(bad), "--out", str(tmp_path / "out"), "--address", ADDRESS,
                     "--collect", " ".join(QUICK), timeout=120)
    assert done.returncode == 1
    assert "a job failed" in done.stderr and "1e10" in done.stderr, done.stderr
    assert not (tmp_path / "out" / "summary.json").exists()


def test_nodes_without_the_command_line_are_a_clear_error(quick, tmp_path):
    jobs, _ = quick
    done = ray_sweep("run", str(jobs), "--out", str(tmp_path / "out"), "--address", ADDRESS,
                     "--cli", "/nonexistent/skfacl", "--collect", " ".join(QUICK), timeout=120)
    assert done.returncode == 1
    assert "no skfacl command line '/nonexistent/skfacl'" in done.stderr, done.stderr
    assert not (tmp_path / "out" / "summary.json").exists()


@pytest.mark.skipif(
    os.environ.get("SKFACL_RAY_WORKERS_WITHOUT_PACKAGE") != "1",
    reason="needs a cluster whose workers lack the package (.ci/run's second cluster)",
)
def test_workers_without_the_package_are_a_clear_error(quick, tmp_path):
    jobs, _ = quick
    start = time.monotonic()
    done = ray_sweep("run", str(jobs), "--out", str(tmp_path / "out"), "--address", ADDRESS,
                     "--collect", " ".join(QUICK), timeout=180)
    assert done.returncode == 1
    assert "workers cannot import the Python package skfacl" in done.stderr, done.stderr
    assert "Traceback" not in done.stderr
    assert time.monotonic() - start < 120
    assert not (tmp_path / "out" / "summary.json").exists()


def test_a_sweep_past_its_timeout_stops_and_is_not_collected(tmp_path):
    jobs = jobs_file(["reproduce", "--quick", "--episodes", "50000"], tmp_path / "all.jsonl")
    slow = [line for line in jobs.read_text().splitlines() if '"episodes":50000,' in line][:2]
    assert len(slow) == 2
    (tmp_path / "slow.jsonl").write_text("\n".join(slow) + "\n")
    start = time.monotonic()
    done = ray_sweep("run", str(tmp_path / "slow.jsonl"), "--out", str(tmp_path / "out"),
                     "--address", ADDRESS, "--collect", "reproduce --quick --episodes 50000",
                     "--timeout", "2", timeout=120)
    assert done.returncode == 1
    assert "timeout: 2 of 2 jobs not done after 2.0 s" in done.stderr, done.stderr
    assert time.monotonic() - start < 60
    assert not (tmp_path / "out" / "summary.json").exists()


def second_raylet() -> int:
    """The PID of the second node's raylet (this PID namespace holds only the cluster)."""
    found = []
    for proc in Path("/proc").iterdir():
        if not proc.name.isdigit():
            continue
        try:
            argv = (proc / "cmdline").read_bytes().split(b"\0")
        except OSError:
            continue
        if argv and argv[0].endswith(b"/raylet") and any(b"skfacl_second" in a for a in argv):
            found.append(int(proc.name))
    assert len(found) == 1, found
    return found[0]


# Last: the cluster has one node after it.
@pytest.mark.skipif(
    os.environ.get("SKFACL_RAY_WORKERS_WITHOUT_PACKAGE") == "1",
    reason="the workers lack the package",
)
def test_a_node_killed_mid_sweep_costs_no_result(tmp_path):
    jobs = jobs_file(LONGER, tmp_path / "jobs.jsonl")
    total = len(jobs.read_text().splitlines())
    out = tmp_path / "ray"
    errors = (tmp_path / "stderr.txt").open("w")
    driver = subprocess.Popen(
        [sys.executable, "-m", "skfacl.ray", "run", str(jobs), "--out", str(out), "--address",
         ADDRESS, "--collect", " ".join(LONGER), "--timeout", "400"],
        stdout=subprocess.PIPE,
        stderr=errors,
        text=True,
        env={**os.environ, "SKFACL_CLI": CLI},
        cwd=tmp_path,
    )
    # The driver's lines, one per finished job: "ID on node NODE (DONE/TOTAL)".
    lines = []

    def read():
        for line in driver.stdout:
            lines.append(line)

    reader = threading.Thread(target=read, daemon=True)
    reader.start()
    try:
        # Kill the second node once both nodes have finished jobs and most are still
        # to come.
        deadline = time.monotonic() + 180
        while len(lines) < 4 or len(
            {line.split(" on node ")[1][:8] for line in lines if " on node " in line}
        ) < 2:
            assert driver.poll() is None, "the driver ended before the kill"
            assert time.monotonic() < deadline, f"not both nodes within 180 s: {lines}"
            time.sleep(0.05)
        os.kill(second_raylet(), signal.SIGKILL)
        at_kill = len(lines)
        driver.wait(timeout=420)
        reader.join(timeout=60)
    finally:
        if driver.poll() is None:
            driver.kill()
            driver.wait()
        errors.close()
    assert at_kill < total
    assert driver.returncode == 0, (tmp_path / "stderr.txt").read_text()
    assert nodes_used("".join(lines)) == 2, lines
    assert_same_bytes(in_process(LONGER, tmp_path / "in-process"), out)
