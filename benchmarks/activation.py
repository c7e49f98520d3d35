"""Activation cost: C++ per activation, per Python call, beside numpy of the same sizes.

    python benchmarks/activation.py [--repeats 7]

Prints medians over repeats; the machine is noisy, so compare ratios measured
in this one run rather than absolute numbers across runs. Goals (issue #2): a
15-node tree on a 24-d input <= 100 ns per activation in C++ and <= 0.6 us per
Python `activate` call with a float32 observation.
"""

from __future__ import annotations

import argparse
import platform
import statistics
import time
import timeit

import numpy as np

import treevo

OUTPUTS = 4
SIZES = (1, 3, 7, 15, 31)
INPUTS = (8, 24)


def balanced_tree(inputs: int, nodes: int, seed: int = 0) -> treevo.Tree:
    """A tree grown to `nodes` with random weights; observations spread over its leaves."""
    tree = treevo.Tree(inputs, OUTPUTS, leaf="perceptron", seed=seed)
    growth = 0
    while tree.num_nodes < nodes:
        tree.add_node(seed + growth)
        growth += 1
    tree.set_weights(np.random.default_rng(seed).uniform(-1, 1, tree.num_weights))
    return tree


def median_seconds(fn, number: int, repeats: int) -> float:
    return statistics.median(timeit.repeat(fn, number=number, repeat=repeats)) / number


def batch_ns(tree: treevo.Tree, obs: np.ndarray, repeats: int) -> float:
    """ns per activation inside C++: one activate_batch call over many rows."""
    samples = []
    for _ in range(repeats):
        start = time.perf_counter_ns()
        tree.activate_batch(obs)
        samples.append((time.perf_counter_ns() - start) / len(obs))
    return statistics.median(samples)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--repeats", type=int, default=7)
    parser.add_argument("--rows", type=int, default=200_000, help="observations per activate_batch call")
    parser.add_argument("--calls", type=int, default=50_000, help="Python calls per timing")
    args = parser.parse_args()

    rng = np.random.default_rng(0)
    print(f"treevo {treevo.__version__}, numpy {np.__version__}, Python {platform.python_version()}, "
          f"{platform.machine()}; medians of {args.repeats} repeats")
    header = (f"{'inputs':>6} {'nodes':>5} {'depth':>5} | {'C++ f64':>8} {'C++ f32':>8} | "
              f"{'py f32':>7} {'py f64':>7} | {'np 1x':>7} {'np batch':>8} | {'py/np':>5}")
    print(header)
    print(f"{'':>18} | {'ns/act':>17} | {'us/call':>15} | {'us/call':>7} {'ns/row':>8} |")
    print("-" * len(header))
    results = {}
    for inputs in INPUTS:
        obs64 = rng.standard_normal((args.rows, inputs))
        obs32 = obs64.astype(np.float32)
        one32, one64 = obs32[0].copy(), obs64[0].copy()
        w = rng.standard_normal((inputs, OUTPUTS))
        np_call = median_seconds(lambda: one64 @ w, args.calls, args.repeats) * 1e6
        np_batch = batch_ns_numpy(obs64, w, args.repeats)
        for nodes in SIZES:
            tree = balanced_tree(inputs, nodes)
            cpp64 = batch_ns(tree, obs64, args.repeats)
            cpp32 = batch_ns(tree, obs32, args.repeats)
            py32 = median_seconds(lambda: tree.activate(one32), args.calls, args.repeats) * 1e6
            py64 = median_seconds(lambda: tree.activate(one64), args.calls, args.repeats) * 1e6
            results[(inputs, nodes)] = (cpp32, py32)
            print(f"{inputs:>6} {nodes:>5} {tree.depth:>5} | {cpp64:>8.1f} {cpp32:>8.1f} | "
                  f"{py32:>7.3f} {py64:>7.3f} | {np_call:>7.3f} {np_batch:>8.1f} | {py32 / np_call:>5.2f}")
    cpp, py = results[(24, 15)]
    print()
    print(f"goal, 15 nodes on 24-d: C++ {cpp:.1f} ns/activation (goal <= 100): {'met' if cpp <= 100 else 'NOT met'}; "
          f"Python float32 call {py:.3f} us (goal <= 0.6): {'met' if py <= 0.6 else 'NOT met'}")


def batch_ns_numpy(obs: np.ndarray, w: np.ndarray, repeats: int) -> float:
    samples = []
    for _ in range(repeats):
        start = time.perf_counter_ns()
        obs @ w
        samples.append((time.perf_counter_ns() - start) / len(obs))
    return statistics.median(samples)


if __name__ == "__main__":
    main()
