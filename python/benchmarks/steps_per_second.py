"""Steps per second of the Python environments, with random actions.

    python python/benchmarks/steps_per_second.py [--seconds 3] [--repeats 5]

Prints one line per measurement: the median rate over the repeats, and the
spread (min-max). Measured:

- the PettingZoo parallel environment (Case 2, two pursuers), actions drawn by
  ``action_space(agent).sample()`` at every step, and drawn beforehand with numpy
  (the environment's own cost): agent-steps per second (one pursuer moved once);
- the Gymnasium environment made by ``gymnasium.make`` (with its checker and
  order wrappers), actions drawn beforehand: env-steps per second;
- the vector environment of ``gymnasium.make_vec(..., vectorization_mode=
  "vector_entry_point")`` with 256 environments, a fresh random action array per
  call: env-steps per second (one environment stepped once), on the caller's
  thread and on two threads.
"""

from __future__ import annotations

import argparse
import statistics
import time

import gymnasium
import numpy as np

import skfacl


def measure(run, seconds: float, repeats: int):
    """Runs ``run(deadline) -> steps`` ``repeats`` times; returns the rates."""
    rates = []
    for _ in range(repeats):
        start = time.perf_counter()
        steps = run(start + seconds)
        rates.append(steps / (time.perf_counter() - start))
    return rates


def parallel_sampled(deadline):
    env = skfacl.parallel_env("case2")
    env.action_space("pursuer_0").seed(0)
    env.action_space("pursuer_1").seed(1)
    steps = 0
    env.reset(seed=0)
    while time.perf_counter() < deadline:
        if not env.agents:
            env.reset()
        env.step({a: env.action_space(a).sample() for a in env.agents})
        steps += 2
    return steps


def parallel_predrawn(deadline):
    env = skfacl.parallel_env("case2")
    actions = np.random.default_rng(0).uniform(-1, 1, size=(200, 2, 1))
    agents = env.possible_agents
    steps = 0
    while time.perf_counter() < deadline:
        env.reset()
        for a0, a1 in actions:
            env.step({agents[0]: a0, agents[1]: a1})
        steps += 2 * len(actions)
    return steps


def gymnasium_single(deadline):
    env = gymnasium.make(skfacl.ENV_ID, preset="case2")
    actions = np.random.default_rng(0).uniform(-1, 1, size=(200, 2))
    steps = 0
    while time.perf_counter() < deadline:
        env.reset()
        for a in actions:
            env.step(a)
        steps += len(actions)
    return steps


def vector(num_envs, threads=1):
    def run(deadline):
        env = gymnasium.make_vec(
            skfacl.ENV_ID, num_envs=num_envs, vectorization_mode="vector_entry_point",
            preset="case2", threads=threads,
        )
        env.reset(seed=0)
        rng = np.random.default_rng(0)
        steps = 0
        while time.perf_counter() < deadline:
            for _ in range(50):
                env.step(rng.uniform(-1, 1, size=(num_envs, 2)))
            steps += 50 * num_envs
        return steps

    return run


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seconds", type=float, default=3.0, help="per repeat")
    parser.add_argument("--repeats", type=int, default=5)
    args = parser.parse_args()
    cases = [
        ("PettingZoo parallel, action_space.sample()", "agent-steps/s", parallel_sampled),
        ("PettingZoo parallel, pre-drawn actions", "agent-steps/s", parallel_predrawn),
        ("Gymnasium make, pre-drawn actions", "env-steps/s", gymnasium_single),
        ("Gymnasium make_vec, 256 envs", "env-steps/s", vector(256)),
        ("Gymnasium make_vec, 256 envs, threads=2", "env-steps/s", vector(256, threads=2)),
    ]
    for name, unit, run in cases:
        rates = measure(run, args.seconds, args.repeats)
        print(
            f"{name}: {statistics.median(rates):,.0f} {unit} "
            f"(min {min(rates):,.0f}, max {max(rates):,.0f}, {args.repeats} x {args.seconds:g} s)"
        )


if __name__ == "__main__":
    main()
