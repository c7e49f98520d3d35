"""Trajectories (a tree's states and episodes) and replays in this process against the process pool.

    python benchmarks/trajectories.py [--policy FILE] [--episodes 200] [--window 60] [--workers 2] [--repeats 5]

`treevo refine` plays the current tree's episodes on every stage's seeds to pair its moves
with, and the tree's worst episodes for its split labels; `treevo distill` plays DAgger's.
Those need the states, not only the returns. Measured side by side on the same seeds, each
--repeats times, in turn:

  serial:    ``envs.trajectories`` in this process (what refine did before);
  pool:      ``ProcessEvaluator.trajectories`` on --workers workers (what refine does now);
  evaluate:  ``ProcessEvaluator.evaluate`` of the same tree on the same seeds, returns only:
             the floor, what the states cost to bring back;
  replay-serial: the first episode replayed once for every other action at each of its last
             --window steps (`refine --rollout-splits`' labels), ``envs.replayed_episode`` in this
             process (what refine did before);
  replay-pool: the same replays, ``ProcessEvaluator.replays`` on the workers (what it does now).

Printed: each one's median seconds and env steps per second, and the ratios of the medians.
The pool's trajectories and replays are checked equal to the serial ones.
"""

from __future__ import annotations

import argparse
import statistics
import time
from pathlib import Path

import numpy as np

from treevo.envs import episode_limit, make_env, replayed_episode, trajectories
from treevo.seeds import draw as training_seeds
from treevo.evaluation import ProcessEvaluator
from treevo.policy import Policy
from treevo.refine import other_actions
from treevo.runner import EpisodeSettings

DEFAULT_POLICY = Path(__file__).resolve().parents[1] / "results" / "lunar_lander" / "axis_refined" / "window3.json"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--policy", type=Path, default=DEFAULT_POLICY)
    parser.add_argument("--episodes", type=int, default=200)
    parser.add_argument("--window", type=int, default=60, help="steps of the first episode whose other actions are replayed")
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--repeats", type=int, default=5)
    args = parser.parse_args()

    policy = Policy.load(args.policy)
    seeds = training_seeds([0, 99], args.episodes)
    env = make_env(policy.env_id)
    limit = episode_limit(env, 10**9)
    pool = ProcessEvaluator(EpisodeSettings(policy.env_id), args.workers)
    try:
        pool.set_tree(policy.tree)
        pool.evaluate(policy.tree.get_weights()[None, :], seeds[:args.workers])  # the workers' envs built
        expected = trajectories(env, policy, seeds, limit)
        got = pool.trajectories(policy.tree, seeds)
        assert [e for _, e in got] == [e for _, e in expected], "the pool's episodes differ from this process's"
        assert all(np.array_equal(np.asarray(a), np.asarray(b)) for (a, _), (b, _) in zip(got, expected))
        steps = sum(e.steps for _, e in expected)
        act = policy.actor()
        taken = [act(x) for x in expected[0][0]]
        branches = other_actions(policy, taken, max(0, len(taken) - args.window))

        def replay_serial() -> list:
            return [replayed_episode(env, policy, seeds[0], [*taken[:t], b], limit) for t, b in branches]

        replayed = replay_serial()
        assert pool.replays(policy.tree, seeds[0], taken, branches) == replayed, "the pool's replays differ"
        replay_steps = sum(e.steps for e in replayed)
        ways = {
            "serial": lambda: trajectories(env, policy, seeds, limit),
            "pool": lambda: pool.trajectories(policy.tree, seeds),
            "evaluate": lambda: pool.evaluate(policy.tree.get_weights()[None, :], seeds),
            "replay-serial": replay_serial,
            "replay-pool": lambda: pool.replays(policy.tree, seeds[0], taken, branches),
        }
        seconds: dict[str, list[float]] = {name: [] for name in ways}
        for _ in range(args.repeats):
            for name, play in ways.items():  # in turn, so that a slow minute slows them all
                start = time.perf_counter()
                play()
                seconds[name].append(time.perf_counter() - start)
    finally:
        pool.close()
    median = {name: statistics.median(s) for name, s in seconds.items()}
    print(f"{policy.env_id}, {args.policy.name}: {args.episodes} episodes, {steps} env steps, "
          f"{args.workers} workers, median of {args.repeats}")
    print(f"replays: {len(branches)} of the first episode, {replay_steps} env steps")
    for name, s in median.items():
        print(f"  {name:<13} {s:8.3f} s  {(replay_steps if name.startswith('replay') else steps) / s:10,.0f} steps/s")
    print(f"  serial / pool                {median['serial'] / median['pool']:.2f}")
    print(f"  pool / evaluate              {median['pool'] / median['evaluate']:.2f}")
    print(f"  replay-serial / replay-pool  {median['replay-serial'] / median['replay-pool']:.2f}")


if __name__ == "__main__":
    main()
