"""Train SK-FACL on Case 2 from Python and plot its learning curve.

    python python/examples/train_sk_facl.py --episodes 5000 --out curve.png

Without matplotlib the curve is summarised as text instead of drawn.
"""

from __future__ import annotations

import argparse

import numpy as np

import skfacl


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--preset", default="case2")
    parser.add_argument("--episodes", type=int, default=5000)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--config", default="default", choices=["default", "paper"])
    parser.add_argument("--out", default="sk_facl_curve.png", help="figure file (PNG, SVG, PDF)")
    args = parser.parse_args()

    result = skfacl.train(
        preset=args.preset,
        method="sk-facl",
        episodes=args.episodes,
        seed=args.seed,
        config=args.config,
        eval_every=max(1, args.episodes // 10),
    )
    kc = skfacl.train(preset=args.preset, method="kc", episodes=1, seed=args.seed).evaluate()

    # A moving median over 1 % of the run smooths the exploration noise.
    window = max(1, args.episodes // 100)
    smooth = np.array(
        [
            [np.median(row[max(0, k - window + 1) : k + 1]) for k in range(row.size)]
            for row in result.min_distance
        ]
    )
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        plt = None
    if plt is not None:
        fig, ax = plt.subplots(figsize=(7, 4.5))
        for i, row in enumerate(smooth):
            ax.plot(result.episode, row, label=f"P{i} (training, moving median)")
        for i, p in enumerate(kc["pursuers"]):
            ax.axhline(p["min_distance"], linestyle="--", color=f"C{i}", alpha=0.6,
                       label=f"P{i} knowledge control")
        ax.set_xlabel("episode")
        ax.set_ylabel("minimum distance")
        ax.set_yscale("log")
        ax.set_title(f"SK-FACL on {args.preset}, seed {args.seed}")
        ax.legend()
        fig.tight_layout()
        fig.savefig(args.out)
        print(f"wrote {args.out}")
    else:
        print("matplotlib is not installed: no figure")
        for k in np.linspace(0, args.episodes - 1, 6).astype(int):
            values = ", ".join(f"{v:.1f}" for v in smooth[:, k])
            print(f"episode {k + 1}: moving median of the minimum distances {values}")

    evaluation = result.evaluate()
    print(f"greedy evaluation after {args.episodes} episodes:")
    for i, (p, q) in enumerate(zip(evaluation["pursuers"], kc["pursuers"])):
        print(f"P{i}: knowledge control {q['min_distance']:.1f}, "
              f"SK-FACL min distance {p['min_distance']:.1f}")


if __name__ == "__main__":
    main()
