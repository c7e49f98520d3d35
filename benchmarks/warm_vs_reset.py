"""Warm start vs reset on growth: evaluations and wall time to reach the target, same seeds.

    python benchmarks/warm_vs_reset.py [--config configs/lunar_lander.toml] [--seeds 0 1 2 3 4]
                                       [--evaluations 10000] [--seconds 1800] [--out results/warm_vs_reset]

Runs every seed twice, once with `growth.cma = "warm"` (the search distribution
carried through the growth map) and once with "reset" (the thesis: a new CMA-ES
and a new best on every growth), one after the other so both see the same
machine. A run that does not reach the target within --evaluations (the cap
that does not depend on how busy the machine is; --seconds is only a safety
net) is reported as censored. Writes runs under OUT/runs and a summary to
OUT.md and OUT.json; a run folder that already holds a finished run is read,
not run again, so an interrupted comparison can be completed.
"""

from __future__ import annotations

import argparse
import json
import math
import platform
import shutil
import statistics
import time
from pathlib import Path

import numpy as np

from treevo.atomic import atomic_write_text
from treevo.config import load_config
from treevo.rundir import RunDir, read_metrics
from treevo.train import TrainState, train

MODES = ("warm", "reset")


def spread(values: list[float]) -> str:
    if not values:
        return "-"
    if len(values) == 1:
        return f"{values[0]:,.0f}"
    q = statistics.quantiles(values, n=4, method="inclusive")
    return f"{statistics.median(values):,.0f} [{q[0]:,.0f}, {q[2]:,.0f}]"


def cost(run: dict) -> float:
    """Evaluations to the target; a run that never reached it costs infinitely much."""
    return run["evaluations"] if run["reached"] else math.inf


def paired(runs: list[dict], resamples: int = 10_000) -> list[str]:
    """Per-seed warm/reset ratios of `cost`, their median and a bootstrap 95 % interval of it
    (seeds resampled; inf/inf, both censored, is left out), and the two medians' ratio."""
    by_seed = {(r["seed"], r["mode"]): r for r in runs}
    seeds = sorted({r["seed"] for r in runs})
    ratios = []
    for s in seeds:
        warm, reset = cost(by_seed[s, "warm"]), cost(by_seed[s, "reset"])
        if not (math.isinf(warm) and math.isinf(reset)):
            ratios.append(warm / reset)
    medians = {m: statistics.median(cost(by_seed[s, m]) for s in seeds) for m in MODES}
    rng = np.random.default_rng(0)
    boot = sorted(float(np.median(rng.choice(ratios, len(ratios)))) for _ in range(resamples))
    low, high = boot[int(0.025 * resamples)], boot[int(0.975 * resamples) - 1]
    return [f"Paired, a run that never reached the target counted as infinite: median of the per-seed "
            f"warm/reset ratios {statistics.median(ratios):.2f}, bootstrap 95 % interval [{low:.2f}, {high:.2f}] "
            f"({len(ratios)} seeds); median evaluations warm {medians['warm']:,.0f}, reset "
            f"{medians['reset']:,.0f}: ratio of medians {medians['warm'] / medians['reset']:.2f}."]


def finished_state(run_dir: Path) -> TrainState | None:
    """The final state of a finished run in `run_dir`, or None."""
    try:
        state = RunDir(run_dir).load_checkpoint()
    except ValueError:
        return None
    return state if state.stop_reason is not None else None


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--config", default="configs/lunar_lander.toml")
    parser.add_argument("--seeds", type=int, nargs="+", default=[0, 1, 2, 3, 4])
    parser.add_argument("--evaluations", type=int, default=10_000, help="evaluation cap per run")
    parser.add_argument("--seconds", type=float, default=1800.0, help="wall-time safety cap per run")
    parser.add_argument("--set", action="append", default=[], help="extra config overrides for both modes")
    parser.add_argument("--out", default="results/warm_vs_reset")
    args = parser.parse_args()

    out = Path(args.out)
    runs: list[dict] = []
    for seed in args.seeds:
        for mode in MODES:
            config = load_config(args.config, [*args.set, f"seed={seed}", f"growth.cma={mode}",
                                               f"budget.evaluations={args.evaluations}",
                                               f"budget.seconds={args.seconds}"])
            run_dir = out / "runs" / f"{mode}-seed{seed}"
            state = finished_state(run_dir)
            if state is None:
                shutil.rmtree(run_dir, ignore_errors=True)  # an interrupted run: start it again
                train(config, run_dir)
                state = finished_state(run_dir)
            rows = read_metrics(run_dir)
            reached = state.stop_reason == "target"
            nodes = rows[-1].get("nodes_after", rows[-1]["nodes"])
            runs.append({"seed": seed, "mode": mode, "reached": reached, "evaluations": state.evaluations,
                         "env_steps": state.env_steps, "seconds": round(state.elapsed_s, 1),
                         "generations": state.generation, "nodes": nodes,
                         "growths": sum(1 for r in rows if r.get("grew")), "best": state.overall_best})
            print(f"seed {seed} {mode:>5}: {'reached' if reached else 'NOT reached'} after "
                  f"{state.evaluations:,} evaluations, {state.elapsed_s:.0f} s, {nodes} nodes", flush=True)

    lines = [f"# Warm start vs reset on growth: `{args.config}`", "",
             f"{platform.node()} ({platform.machine()}), {time.strftime('%Y-%m-%d')}; seeds {args.seeds}; "
             f"cap {args.evaluations:,} evaluations per run; target and confirmation as in the config; "
             f"overrides {args.set or 'none'}.", "",
             "| mode | reached target | evaluations to target: median [q1, q3] | wall s to target | env steps |",
             "|---|---|---|---|---|"]
    for mode in MODES:
        done = [r for r in runs if r["mode"] == mode and r["reached"]]
        total = sum(1 for r in runs if r["mode"] == mode)
        lines.append(f"| {mode} | {len(done)}/{total} | {spread([r['evaluations'] for r in done])} | "
                     f"{spread([r['seconds'] for r in done])} | {spread([r['env_steps'] for r in done])} |")
    lines += ["", *paired(runs)]
    lines += ["", "| seed | mode | reached | evaluations | seconds | nodes | growths |", "|---|---|---|---|---|---|---|"]
    lines += [f"| {r['seed']} | {r['mode']} | {'yes' if r['reached'] else 'no'} | {r['evaluations']:,} | "
              f"{r['seconds']:.0f} | {r['nodes']} | {r['growths']} |" for r in runs]
    lines += ["", "Same seed = same initial tree, x0, episode seeds and growth points until the first growth; "
              "runs that did not reach the target are left out of the medians (censored at the cap)."]
    atomic_write_text(out.with_suffix(".md"), "\n".join(lines) + "\n")
    atomic_write_text(out.with_suffix(".json"), json.dumps({"config": args.config, "runs": runs}, indent=1) + "\n")
    print("\n".join(lines))


if __name__ == "__main__":
    main()
