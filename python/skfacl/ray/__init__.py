"""A sweep's runs on a Ray cluster (the optional extra ``pip install "./python[ray]"``).

``skfacl jobs <sweep>`` lists a sweep's independent runs, one JSON line each;
``run(jobs, out)`` runs each line as one Ray task through ``skfacl run-job`` on
whichever node the cluster gives it, writes each result to ``OUT/runs/`` (atomically),
and with ``collect="<sweep> [options]"`` then runs ``skfacl collect`` to write the
sweep's summaries and figures: the same bytes as the sweep command run in one process.

A task whose worker or node dies is run again elsewhere (``max_retries``); a run is a
pure function of its line, so a retried task writes the same bytes. A job that fails
(a line of another version, a bad line, a node without the command line or without
this package) stops the sweep with :class:`SweepError`, and nothing is collected.

From the shell: ``python -m skfacl.ray run JOBS.jsonl --out DIR [--address ADDR]
[--collect "reproduce --quick"]`` (``--help`` for every option).

``tune(...)`` tunes the learning parameters of a training run with Ray Tune (ASHA or
population-based training over ``skfacl.Trainer``; see ``skfacl.ray.tuning``).
"""

from __future__ import annotations

import json
import os
import re
import shlex
import shutil
import socket
import subprocess
import sys
import tempfile
import time
from collections import Counter
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable, Iterable

try:
    import ray
except ImportError as e:  # the extra is not installed
    raise ImportError(
        'skfacl.ray needs Ray: pip install "./python[ray]" (or pip install ray) '
        f"on every node ({e})"
    ) from e

from .. import __version__
from .._files import write_atomic

__all__ = ["SweepError", "SweepReport", "cli_path", "read_jobs", "run", "tune"]


def __getattr__(name):
    # Ray Tune (skfacl.ray.tuning) is imported when first used: sweeps do without it.
    if name == "tune":
        from .tuning import tune

        return tune
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")

#: The field of a job line naming the version of skfacl that listed it.
VERSION_FIELD = "skfacl"

#: The folder of the per-run result files under a sweep's output folder.
RUNS_DIR = "runs"


class SweepError(RuntimeError):
    """A sweep that could not run to its end: the message says which job or node, and why."""


@dataclass
class SweepReport:
    """What :func:`run` did."""

    #: Jobs run on the cluster.
    ran: int
    #: Jobs whose valid result was already in the output folder (with ``resume``).
    kept: int
    #: Results per node id of the cluster.
    nodes: dict = field(default_factory=dict)
    #: What ``skfacl collect`` printed (empty without ``collect``).
    collected: str = ""


def cli_path(cli: str | os.PathLike | None = None) -> str:
    """The command line to run: ``cli``, else the environment variable ``SKFACL_CLI``,
    else ``skfacl`` (looked up on each node's ``PATH``)."""
    if cli is not None:
        return os.fspath(cli)
    return os.environ.get("SKFACL_CLI") or "skfacl"


def read_jobs(source) -> list[str]:
    """The job lines of ``source`` (a path, ``"-"`` for standard input, or an iterable of
    lines), each checked to be a line of ``skfacl jobs`` of this version; blank lines
    are skipped. :class:`SweepError` naming the line otherwise."""
    if isinstance(source, (str, os.PathLike)):
        if os.fspath(source) == "-":
            lines = sys.stdin.read().splitlines()
            where = "standard input"
        else:
            try:
                lines = Path(source).read_text(encoding="utf-8").splitlines()
            except (OSError, UnicodeDecodeError) as e:
                raise SweepError(f"jobs: cannot read {os.fspath(source)}: {e}") from e
            where = os.fspath(source)
    else:
        lines = list(source)
        where = "jobs"
    jobs = []
    for number, line in enumerate(lines, 1):
        line = line.strip()
        if not line:
            continue
        try:
            job = json.loads(line)
        except json.JSONDecodeError as e:
            raise SweepError(f"{where}, line {number}: not a job line of `skfacl jobs` ({e})") from e
        if not isinstance(job, dict) or "sweep" not in job:
            raise SweepError(f"{where}, line {number}: not a job line of `skfacl jobs`")
        version = job.get(VERSION_FIELD)
        if version != __version__:
            listed = "no version" if version is None else f"skfacl {json.dumps(version)}"
            raise SweepError(
                f"{where}, line {number}: a job of {listed} (field {VERSION_FIELD!r}); "
                f"this is skfacl {__version__}: list the jobs again with this version's "
                "`skfacl jobs`"
            )
        jobs.append(line)
    if not jobs:
        raise SweepError(f"{where}: no job; give the output of `skfacl jobs <sweep>`")
    return jobs


def _kept_jobs(runs: Path) -> set[str]:
    """The jobs (their lines in canonical form) whose result files in ``runs`` were
    written by this version; ``skfacl collect`` checks each result again in full."""
    kept = set()
    if not runs.is_dir():
        return kept
    for path in runs.glob("*.json"):
        if path.name.startswith("."):
            continue
        try:
            record = json.loads(path.read_bytes())
        except (OSError, ValueError):
            continue
        if isinstance(record, dict) and record.get("harness") == __version__:
            kept.add(_canonical(record.get("job")))
    return kept


def _canonical(job) -> str:
    if isinstance(job, dict):
        job = {k: v for k, v in job.items() if k != VERSION_FIELD}
    return json.dumps(job, sort_keys=True)


def _reachable(address: str, timeout: float) -> None:
    """Refuses, within ``timeout`` seconds, an address of a cluster nobody listens on."""
    if address in ("auto", "local"):
        return
    hostport = address.split("://", 1)[-1].rstrip("/")
    host, sep, port = hostport.rpartition(":")
    if not sep or not port.isdigit():
        raise SweepError(f"--address: {address!r} is not HOST:PORT (or ray://HOST:PORT, auto)")
    host = host.strip("[]")
    try:
        with socket.create_connection((host, int(port)), timeout=timeout):
            pass
    except OSError as e:
        raise SweepError(
            f"--address: no Ray cluster answers at {address} ({e}); start one with "
            "`ray start --head` or give the address `ray start` printed"
        ) from e


def _connect(address: str | None, timeout: float) -> None:
    if ray.is_initialized():
        return
    if address is not None:
        _reachable(address, timeout)
    try:
        ray.init(address=address, log_to_driver=False, configure_logging=False)
    except Exception as e:  # Ray's errors of connecting have no common base
        first = (str(e).strip().splitlines() or [""])[0]
        raise SweepError(
            f"--address: cannot connect to the Ray cluster at {address} "
            f"({type(e).__name__}: {first})"
        ) from e


class JobFailed(RuntimeError):
    """A job that ``skfacl run-job`` refused or could not run (not retried)."""


@ray.remote(num_cpus=1)
def _run_line(line: str, cli: str) -> tuple[str, bytes, str]:
    """Runs one job line with ``skfacl run-job`` in a folder of its own and returns the
    result file's name and bytes, and the node it ran on."""
    node = ray.get_runtime_context().get_node_id()
    exe = shutil.which(cli)
    if exe is None:
        raise JobFailed(
            f"node {node} ({socket.gethostname()}): no skfacl command line {cli!r}; install "
            "it on every node (`cargo install --path .` in the repository) or give its "
            "path with --cli or SKFACL_CLI"
        )
    with tempfile.TemporaryDirectory(prefix="skfacl-job-") as tmp:
        done = subprocess.run(
            [exe, "run-job", "--quiet", "--out", tmp],
            input=(line + "\n").encode(),
            capture_output=True,
            check=False,
        )
        if done.returncode != 0:
            message = done.stderr.decode(errors="replace").strip()
            raise JobFailed(f"node {node}: `skfacl run-job` failed: {message}")
        results = sorted((Path(tmp) / RUNS_DIR).glob("*.json"))
        if len(results) != 1:
            raise JobFailed(f"node {node}: `skfacl run-job` wrote {len(results)} results, not 1")
        return results[0].name, results[0].read_bytes(), node


def _explain(error: BaseException) -> str:
    """The message of a task's failure, with what to do for the usual causes."""
    cause = getattr(error, "cause", None) or error
    if isinstance(cause, JobFailed):
        return str(cause)
    missing = re.search(r"No module named '(skfacl[\w.]*)'", str(error))
    if missing:
        return (
            "the cluster's workers cannot import the Python package skfacl (No module named "
            f"{missing.group(1)!r}); install it on every node (pip install \"./python[ray]\" "
            "from the repository, the same version as here)"
        )
    text = str(cause).strip().splitlines()
    return f"{type(cause).__name__}: {text[0] if text else ''}"


def run(
    jobs,
    out: str | os.PathLike,
    *,
    address: str | None = None,
    cli: str | os.PathLike | None = None,
    collect: str | Iterable[str] | None = None,
    resume: bool = False,
    max_retries: int = 3,
    timeout: float | None = None,
    connect_timeout: float = 10.0,
    progress: Callable[[str], None] | None = None,
) -> SweepReport:
    """Runs the job lines ``jobs`` (see :func:`read_jobs`) on a Ray cluster, each as one
    task through ``skfacl run-job``, and writes each result to ``out/runs/``.

    - ``address``: the cluster (``HOST:PORT`` of ``ray start --head``, ``ray://...``,
      ``auto``); ``None`` is Ray's default (``RAY_ADDRESS``, else a local cluster).
      An address nobody answers at is refused within ``connect_timeout`` seconds.
    - ``cli``: the command line on the nodes (default :func:`cli_path`).
    - ``collect``: the sweep and its options as given to ``skfacl jobs``
      (``"reproduce --quick"``); then ``skfacl collect`` writes the sweep's files to
      ``out`` once every result is in.
    - ``resume``: keep the results of this version already in ``out/runs/``.
    - ``max_retries``: runs of a task again when its worker or node dies.
    - ``timeout``: seconds for the whole sweep, after which the tasks left are
      cancelled and :class:`SweepError` is raised (default: no limit).
    - ``progress``: called with one line per finished job.

    Raises :class:`SweepError` for a bad line, an unreachable cluster, a failed job,
    a timeout or a failed collect; the results written before stay in ``out/runs/``.
    """
    lines = read_jobs(jobs)
    if isinstance(collect, str):
        collect = shlex.split(collect)
    collect = list(collect) if collect is not None else None
    if max_retries < 0:
        raise SweepError(f"max_retries (--max-retries): {max_retries} is negative")
    if timeout is not None and not timeout > 0:
        raise SweepError(f"timeout (--timeout): {timeout} is not a positive number of seconds")
    if not connect_timeout > 0:
        raise SweepError(
            f"connect_timeout (--connect-timeout): {connect_timeout} is not a positive "
            "number of seconds"
        )
    out = Path(out)
    runs = out / RUNS_DIR
    try:
        runs.mkdir(parents=True, exist_ok=True)
    except OSError as e:
        raise SweepError(f"--out: cannot create {runs}: {e}") from e
    cli = cli_path(cli)
    kept = _kept_jobs(runs) if resume else set()
    todo = [line for line in lines if _canonical(json.loads(line)) not in kept]
    report = SweepReport(ran=0, kept=len(lines) - len(todo))
    deadline = None if timeout is None else time.monotonic() + timeout
    if todo:
        _connect(address, connect_timeout)
        task = _run_line.options(
            max_retries=max_retries, retry_exceptions=False, scheduling_strategy="SPREAD"
        )
        pending = {task.remote(line, cli): line for line in todo}
        nodes = Counter()
        try:
            while pending:
                left = None if deadline is None else deadline - time.monotonic()
                if left is not None and left <= 0:
                    raise SweepError(
                        f"timeout: {len(pending)} of {len(lines)} jobs not done after "
                        f"{timeout} s; the results so far are in {runs}"
                    )
                ready, _ = ray.wait(list(pending), num_returns=1, timeout=left)
                for ref in ready:
                    pending.pop(ref)
                    try:
                        name, data, node = ray.get(ref)
                    except ray.exceptions.RayError as e:
                        raise SweepError(
                            f"a job failed, the sweep stops ({len(pending)} not run): {_explain(e)}"
                        ) from e
                    write_atomic(runs / name, data)
                    nodes[node] += 1
                    report.ran += 1
                    if progress is not None:
                        done = report.ran + report.kept
                        progress(f"{name[:-5]} on node {node[:8]} ({done}/{len(lines)})")
        finally:
            for ref in pending:
                ray.cancel(ref, force=True)
        report.nodes = dict(nodes)
    if collect is not None:
        report.collected = _collect(cli, collect, out)
    return report


def _collect(cli: str, sweep: list[str], out: Path) -> str:
    exe = shutil.which(cli)
    if exe is None:
        raise SweepError(f"--cli: no skfacl command line {cli!r} here, for `skfacl collect`")
    done = subprocess.run(
        [exe, "collect", *sweep, "--out", os.fspath(out)], capture_output=True, check=False
    )
    if done.returncode != 0:
        message = done.stderr.decode(errors="replace").strip()
        raise SweepError(f"`skfacl collect {shlex.join(sweep)}` failed: {message}")
    return done.stdout.decode(errors="replace")
