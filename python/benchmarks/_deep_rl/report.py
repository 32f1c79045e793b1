"""What the baselines write: files written atomically, the learning-curve
figure, the tables of docs/baselines.md and of the search, the versions of the
packages used."""

from __future__ import annotations

import sys
from importlib import metadata
from pathlib import Path

import numpy as np
from skfacl._files import write_atomic  # noqa: F401 (the scripts write through it)


LABELS = {
    "sk-facl": "SK-FACL",
    "facl": "pure FACL",
    "ppo-residual": "PPO residual on the guide",
    "ppo-scratch": "PPO from scratch",
}
COLOURS = {"sk-facl": "C0", "facl": "C2", "ppo-residual": "C3", "ppo-scratch": "C1"}


def figure(records: list, path: Path):
    """One column per game, the greedy score against environment steps (top) and
    training episodes (bottom), both on log scales: each method's median over
    seeds as a line and the seeds' range as a band, from the first evaluation
    after training starts; knowledge control dashed (where residuals start)."""
    import io

    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    games = [g for g in ["case2", "turning", "duel-evader"] if any(r["game"] == g for r in records)]
    fig, axes = plt.subplots(2, len(games), figsize=(5.2 * len(games), 7.6), squeeze=False)
    titles = {
        "case2": "Case 2: mean miss of both pursuers",
        "turning": "Turning evaders: mean held-out miss",
        "duel-evader": "Duel, evader vs KC pursuers: payoff",
    }
    for column, g in enumerate(games):
        rows = [r for r in records if r["game"] == g]
        for row, key in enumerate(["env_steps", "episodes"]):
            ax = axes[row][column]
            for method in LABELS:
                runs = [r for r in rows if r["method"] == method]
                if not runs:
                    continue
                n = min(len(r["curve"]["score"]) for r in runs)
                x = np.array(runs[0]["curve"][key][1:n], dtype=float)
                ys = np.array([r["curve"]["score"][1:n] for r in runs])
                ax.plot(x, np.median(ys, axis=0), color=COLOURS[method],
                        label=f"{LABELS[method]} ({len(runs)} seeds)")
                ax.fill_between(x, ys.min(axis=0), ys.max(axis=0), color=COLOURS[method], alpha=0.2)
            ax.axhline(rows[0]["kc"], color="k", linestyle="--", linewidth=1, label="knowledge control")
            ax.set_xscale("log")
            ax.set_xlabel("environment steps" if key == "env_steps" else "training episodes")
            ax.set_title(titles[g], fontsize=10)
            ax.grid(alpha=0.3)
            if g != "duel-evader":
                ax.set_yscale("log")
            if row == 0:
                ax.legend(fontsize=7)
    fig.tight_layout()
    buffer = io.BytesIO()
    fig.savefig(buffer, format="png", dpi=100, metadata={"Software": None})
    plt.close(fig)
    write_atomic(path, buffer.getvalue())


def _fmt(x, digits=1):
    return "never" if x is None else (f"{x:,.{digits}f}" if isinstance(x, float) else f"{x:,}")


def _spread(values, digits=1):
    values = [v for v in values]
    if any(v is None for v in values):
        done = [v for v in values if v is not None]
        return f"{len(done)} of {len(values)} seeds" + (f" ({', '.join(_fmt(v, digits) for v in done)})" if done else "")
    if len(values) == 1:
        return _fmt(values[0], digits)
    mean = sum(values) / len(values)
    return f"{_fmt(float(mean), digits)} ({_fmt(min(values), digits)}–{_fmt(max(values), digits)})"


GAME_TITLES = {
    "case2": "Case 2, both pursuers learn (greedy miss, mean of P0 and P1; lower is better)",
    "turning": "Turning evaders, held-out behaviours (mean held-out miss of P0 and P1; lower is better)",
    "duel-evader": "The duel's evader against knowledge-control pursuers (payoff; higher is better)",
}


def at_episodes(rec: dict, episodes: int):
    """The score of the last evaluation after at most ``episodes`` episodes."""
    done = [s for e, s in zip(rec["curve"]["episodes"], rec["curve"]["score"]) if e <= episodes]
    return done[-1] if done else None


def summary_markdown(records: list, quick: bool) -> str:
    """The tables of docs/baselines.md, from the records alone."""
    lines = [
        "# Deep-RL baselines: the script's tables",
        "",
        "Written by `python python/benchmarks/deep_rl.py" + (" --quick" if quick else "")
        + "` with docs/data/baselines.json. Per method: mean over seeds (range); episodes to a threshold "
        "per seed (the first evaluation at which every pursuer's miss is at most that fraction of knowledge "
        "control's; for the evader, the first at which its payoff is at least KC's divided by it: 1.43x "
        "and 2x the goal-seeking payoff).",
        "",
    ]
    for game in ["case2", "turning", "duel-evader"]:
        rows = [r for r in records if r["game"] == game]
        if not rows:
            continue
        kc = rows[0]
        # PPO's budget: every method's score after that many episodes, side by side.
        budget = max([r["episodes"] for r in rows if r["method"].startswith("ppo")] or [0])
        lines += [
            f"## {GAME_TITLES[game]}",
            "",
            f"Knowledge control: {_fmt(kc['kc'])} (" + " / ".join(_fmt(p) for p in kc["kc_parts"]) + ")"
            f" over {kc['eval_episodes']} greedy evaluation episode" + ("s." if kc["eval_episodes"] > 1 else "."),
            "",
            f"| method | seeds | episodes to 0.7x KC | episodes to 0.5x KC | at {_fmt(budget)} episodes | final | best | episodes | env steps | wall s | env steps/s (training) |",
            "|---|---:|---|---|---|---|---|---:|---:|---:|---:|",
        ]
        for method in LABELS:
            runs = [r for r in rows if r["method"] == method]
            if not runs:
                continue
            rate = [r.get("env_steps_per_s") for r in runs]
            lines.append(
                f"| {LABELS[method]} | {len(runs)} "
                f"| {', '.join(_fmt(r['episodes_to_0.7kc']) for r in runs)} "
                f"| {', '.join(_fmt(r['episodes_to_0.5kc']) for r in runs)} "
                f"| {_spread([at_episodes(r, budget) for r in runs])} "
                f"| {_spread([r['final'] for r in runs])} | {_spread([r['best'] for r in runs])} "
                f"| {_fmt(runs[0]['episodes'])} | {_fmt(runs[0]['env_steps'])} "
                f"| {_spread([r['wall_s'] for r in runs])} "
                f"| {_spread(rate, 0) if rate[0] is not None else '—'} |"
            )
        lines.append("")
    return "\n".join(lines)


def search_markdown(results: list) -> str:
    """The search's ranked table per method, from its results alone."""
    lines = [
        "# Hyperparameter search on Case 2: the script's table",
        "",
        "Written by `python python/benchmarks/deep_rl.py --search` with docs/data/baselines_search.json. "
        "Score: `skfacl tune`'s (mean over seeds and pursuers of the worse of the final greedy miss and the "
        "worst of the last quarter of evaluations; lower is better). Candidate 0 is skrl's defaults for PPO, "
        "the paper's configuration for the Rust methods (1 is the project's default).",
        "",
        "| method | candidate | score | mean final miss | what |",
        "|---|---:|---:|---:|---|",
    ]
    for method in ["sk-facl", "facl", "facl-abs", "ppo-residual", "ppo-scratch"]:
        rows = sorted((r for r in results if r["method"] == method), key=lambda r: r["score"])
        for r in rows:
            h = r["hyperparameters"]
            if method.startswith("ppo"):
                what = (f"rollouts {h['rollouts']}, epochs {h['learning_epochs']}, mini-batches {h['mini_batches']}, "
                        f"gamma {h['discount_factor']}, lambda {h['gae_lambda']}, lr {h['learning_rate']:.2g}, "
                        f"entropy {h['entropy_loss_scale']}, width {h['hidden']}, initial std {h['initial_std_used']:.3g}")
            else:
                f = h["facl"]
                what = (f"reward {h['reward']['kind']}, s2 {h['features']['angle']}, rates {f['critic_rate']:.3g} / "
                        f"{f['actor_rate']:.3g}, gamma {f['gamma']}, sigma {f['sigma']}, "
                        f"traces {'none' if h['traces'] is None else h['traces']}")
            lines.append(f"| {method} | {r['candidate']} | {r['score']:.1f} | {r['mean_final']:.1f} | {what} |")
    return "\n".join(lines)


def versions() -> dict:
    out = {"python": sys.version.split()[0]}
    for name in ["skfacl", "skrl", "jax", "jaxlib", "flax", "optax", "numpy", "pettingzoo", "gymnasium"]:
        try:
            out[name] = metadata.version(name)
        except metadata.PackageNotFoundError:
            out[name] = None
    return out
