"""``python -m skfacl.ray run JOBS.jsonl --out DIR [--address ADDR] [--collect "SWEEP OPTIONS"]``."""

from __future__ import annotations

import argparse
import os
import sys

from . import SweepError, run


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(
        prog="python -m skfacl.ray",
        description="Run the lines of `skfacl jobs <sweep>` as tasks on a Ray cluster.",
    )
    commands = parser.add_subparsers(dest="command", required=True)
    p = commands.add_parser(
        "run",
        help="run each job line as one Ray task through `skfacl run-job`",
        description=(
            "Runs each line of JOBS (the output of `skfacl jobs <sweep> [options]`; - for "
            "standard input) as one Ray task through `skfacl run-job`, retried when its "
            "worker or node dies, and writes each result to OUT/runs/. With --collect, "
            "`skfacl collect` then writes the sweep's files to OUT: the same bytes as the "
            "sweep command run in one process."
        ),
    )
    p.add_argument("jobs", metavar="JOBS", help="the job lines (a file, or - for standard input)")
    p.add_argument("--out", required=True, metavar="DIR", help="the sweep's output folder")
    p.add_argument(
        "--address",
        metavar="ADDR",
        help="the Ray cluster: HOST:PORT of `ray start --head`, ray://HOST:PORT or auto "
        "(default: RAY_ADDRESS, else a cluster on this machine)",
    )
    p.add_argument(
        "--collect",
        metavar="SWEEP",
        help='the sweep and the options given to `skfacl jobs`, quoted ("reproduce --quick"): '
        "then `skfacl collect` writes the sweep's files",
    )
    p.add_argument(
        "--cli",
        metavar="PATH",
        help="the skfacl command line on every node (default: SKFACL_CLI, else skfacl on PATH)",
    )
    p.add_argument(
        "--resume",
        action="store_true",
        help="keep the results of this version already in OUT/runs/ and run only the others",
    )
    p.add_argument(
        "--max-retries",
        type=int,
        default=3,
        metavar="N",
        help="runs of a task again when its worker or node dies (default: 3)",
    )
    p.add_argument(
        "--timeout",
        type=float,
        metavar="SECONDS",
        help="give up after this long, cancelling the tasks left (default: no limit)",
    )
    p.add_argument(
        "--connect-timeout",
        type=float,
        default=10.0,
        metavar="SECONDS",
        help="give up on an address nobody answers at after this long (default: 10)",
    )
    p.add_argument("--quiet", action="store_true", help="no line per finished job")
    a = parser.parse_args(argv)
    # The first failure is reported below; Ray's own log of the others' is noise.
    os.environ.setdefault("RAY_IGNORE_UNHANDLED_ERRORS", "1")
    try:
        report = run(
            a.jobs,
            a.out,
            address=a.address,
            cli=a.cli,
            collect=a.collect,
            resume=a.resume,
            max_retries=a.max_retries,
            timeout=a.timeout,
            connect_timeout=a.connect_timeout,
            progress=None if a.quiet else lambda line: print(line, flush=True),
        )
    except SweepError as e:
        print(f"error: {e}", file=sys.stderr)
        return 1
    nodes = ", ".join(f"{n} on {node[:8]}" for node, n in sorted(report.nodes.items()))
    print(f"{report.ran} jobs ran ({nodes or 'none'}), {report.kept} kept: {a.out}/runs/")
    if report.collected:
        print(report.collected, end="")
    return 0


if __name__ == "__main__":
    sys.exit(main())
