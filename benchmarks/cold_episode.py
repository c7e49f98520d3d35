"""How much slower an episode runs when something else ran just before it.

    python benchmarks/cold_episode.py [--repeats 20] [--env CartPole-v1] [--evict-mb 8]

A pool worker runs the first episode of each generation right after the
parent's work between generations (collecting results, CMA-ES, pickling),
which shares the machine's cores with it. This replays that in one process:
each episode of the throughput benchmark's population (its 7-node tree, its
seeds), then the same episode again at once, after each of

  none:   nothing in between;
  spin:   1 ms of a busy Python loop (the core stays busy, little memory);
  sleep:  1 ms asleep (the core is free for anything else);
  evict:  touching --evict-mb MB of memory (the caches filled with other data);

in turn, --repeats times. Printed: the median over episodes and repeats of
(first run's time / the same episode's time run again at once) per gap.
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from throughput import CASES, make_case  # noqa: E402 - the same population and seeds

from treevo.runner import EpisodeRunner  # noqa: E402


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--env", default="CartPole-v1", choices=list(CASES))
    parser.add_argument("--repeats", type=int, default=20)
    parser.add_argument("--evict-mb", type=float, default=8.0)
    args = parser.parse_args()

    case = make_case(args.env, 7, None, None)
    runner = EpisodeRunner(case.settings)
    runner.set_structure(case.tree.to_dict())
    episodes = [(weights, seed) for weights in case.population for seed in case.seeds]
    memory = np.ones(int(args.evict_mb * 2**20) // 8)

    def spin() -> None:
        start = time.perf_counter()
        while time.perf_counter() - start < 1e-3:
            pass

    def evict() -> None:
        memory[::8] += 1.0  # one write per 64-byte line

    gaps = {"none": lambda: None, "spin": spin, "sleep": lambda: time.sleep(1e-3), "evict": evict}
    ratios: dict[str, list[float]] = {name: [] for name in gaps}
    for _ in range(args.repeats):
        for weights, seed in episodes:
            for name, gap in gaps.items():
                gap()
                start = time.perf_counter()
                runner.episode(weights, seed)
                first = time.perf_counter() - start
                start = time.perf_counter()
                runner.episode(weights, seed)
                ratios[name].append(first / (time.perf_counter() - start))
    print(f"{args.env}: an episode after a gap / the same episode again at once, medians over "
          f"{len(episodes)} episodes x {args.repeats} repeats ({case.steps} steps in all)")
    for name, values in ratios.items():
        print(f"  after {name:<5} {statistics.median(values):.2f}")


if __name__ == "__main__":
    main()
