"""ASHA and population-based training (skfacl.ray.tune) against skfacl tune's random
search, SK-FACL on case2, one learning seed, the same episodes per trial: prints a
Markdown table (docs/learning.md, "Ray Tune").

    python python/benchmarks/ray_tune.py --cli target/release/skfacl [--trials 8] [--episodes 3000]

Runs a local Ray of this machine (``--cpus``, default 2) unless RAY_ADDRESS is set.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import tempfile
from pathlib import Path


def random_search(cli: str, trials: int, episodes: int, out: Path) -> dict:
    subprocess.run(
        [cli, "tune", "--trials", str(trials - 2), "--seeds", "1", "--episodes", str(episodes),
         "--quiet", "--out", str(out)],
        check=True,
    )
    rows = json.loads((out / "tune.json").read_text())
    rows = rows["results"] if isinstance(rows, dict) else rows
    rows = [r for r in rows if r["method"] == "sk-facl"]
    best = min(rows, key=lambda r: r["score"])
    facl = best["config"]["facl"]
    return {
        "trials": len(rows),
        "episodes": len(rows) * episodes,
        "score": best["score"],
        "miss": best["mean_final"],
        "params": {k: facl[k] for k in ("critic_rate", "actor_rate", "sigma", "gamma")},
    }


def ray_search(scheduler: str, trials: int, episodes: int, seed: int, storage: Path) -> dict:
    import skfacl.ray

    report = skfacl.ray.tune(scheduler, num_samples=trials, episodes=episodes, seed=seed,
                             storage_path=storage)
    return {
        "trials": trials,
        "episodes": report.episodes,
        "score": report.best_metrics["score"],
        "miss": report.best_metrics["miss"],
        "params": report.best_config,
    }


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--cli", default=os.environ.get("SKFACL_CLI", "skfacl"))
    parser.add_argument("--trials", type=int, default=8)
    parser.add_argument("--episodes", type=int, default=3000)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--cpus", type=int, default=2)
    args = parser.parse_args()
    import ray

    work = Path(tempfile.mkdtemp(prefix="skfacl-tune-compare-"))
    # Workers import the installed package, not sources beside this script.
    os.chdir(work)
    if "RAY_ADDRESS" not in os.environ:
        ray.init(num_cpus=args.cpus, log_to_driver=False, configure_logging=False,
                 include_dashboard=False)
    rows = [
        ("skfacl tune (random search)", random_search(args.cli, args.trials, args.episodes,
                                                       work / "random")),
        ("ASHA", ray_search("asha", args.trials, args.episodes, args.seed, work / "asha")),
        (f"ASHA, {3 * args.trials} trials", ray_search("asha", 3 * args.trials, args.episodes,
                                                         args.seed, work / "asha3")),
        ("PBT", ray_search("pbt", args.trials, args.episodes, args.seed, work / "pbt")),
    ]
    print("| search | trials | episodes trained | best score | its final miss | its parameters (critic, actor, sigma, gamma) |")
    print("|---|---:|---:|---:|---:|---|")
    for name, r in rows:
        p = r["params"]
        print(f"| {name} | {r['trials']} | {r['episodes']} | {r['score']:.1f} | {r['miss']:.1f} | "
              f"{p.get('critic_rate')}, {p.get('actor_rate')}, {p.get('sigma')}, {p.get('gamma')} |")


if __name__ == "__main__":
    main()
