"""A race of tree sizes by successive halving (issue #36's idea), replayed from a structure table's fixed-size runs.

    python benchmarks/race_replay.py RUNS TABLE [TABLE ...] [--sizes leaf-cma fixed-3 fixed-7 fixed-15]
        [--first 500000 ...] [--factor 2 3 4] [--eta 2 3] [--key overall_best best] [--out OUT]

A size's run can be paused at an env-step budget and resumed exactly, so a race that gives every surviving
size the same budget rung by rung (`--first` env steps, then `--factor` times more each rung), keeps the top
1/eta of them by their score at the rung (the metrics row's `overall_best`, the run's best so far, or `best`,
its search's), and ends when one reaches its target, spends the env steps these runs spent up to those points.
A paused run stops as a budget stops it: after the first generation at or past the budget, and a target reached
in that generation counts. Within a rung the sizes run best first, so the winner's rung ends the race before the
others'. The replay leaves out what a pause itself does: a budget stop may play a confirmation
(`budget.confirm_episodes` episodes, in stages), which costs env steps and may confirm the target there.

Each TABLE is a structure.py JSON (its "runs", pooled), RUNS their run folders (RUNS/METHOD-seedS/metrics.jsonl).
Prints per schedule: seeds reached, the race's median env steps to the target against the best fixed size's in hindsight
(structure.py's rule), and each seed's winner; with --out, OUT.md and OUT.json too.
"""

from __future__ import annotations

import argparse
import itertools
import json
import math
import shlex
import statistics
import sys
from pathlib import Path

from structure import best_fixed

from treevo.atomic import atomic_write_text
from treevo.rundir import read_metrics


def race(runs: dict[str, tuple[list[dict], float]], rungs: list[float], key: str, eta: int) -> tuple[float, str | None]:
    """The env steps a race spends and its winner (math.inf, None: no size reached the target).
    `runs`: size -> (its metrics rows, env steps at which it reached the target or math.inf)."""
    alive, spent = list(runs), dict.fromkeys(runs, 0.0)
    score = dict.fromkeys(runs, -math.inf)
    for budget in rungs:
        for size in sorted(alive, key=lambda s: -score[s]):
            rows, reached = runs[size]
            # the pause: after the first generation at or past the budget (the run's last, if it ended before)
            stop = next((k for k, r in enumerate(rows) if r["env_steps"] >= budget), len(rows) - 1)
            if reached <= rows[stop]["env_steps"]:
                spent[size] = reached
                return sum(spent.values()), size
            spent[size] = rows[stop]["env_steps"]
            score[size] = max((r[key] for r in rows[:stop + 1] if r.get(key) is not None), default=-math.inf)
        alive = sorted(alive, key=lambda s: -score[s])[:max(1, math.ceil(len(alive) / eta))]
    size = alive[0]  # past the last rung the best one left runs on to its target, or its run's end
    if runs[size][1] == math.inf:
        return math.inf, None
    spent[size] = runs[size][1]
    return sum(spent.values()), size


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("runs", type=Path, help="the tables' run folders (RUNS/METHOD-seedS)")
    parser.add_argument("tables", nargs="+", type=Path, help="structure.py JSON tables")
    parser.add_argument("--sizes", nargs="+", default=["leaf-cma", "fixed-3", "fixed-7", "fixed-15"],
                        help="the table's methods that race")
    parser.add_argument("--first", nargs="+", type=float, default=[2e5, 5e5, 1e6, 2e6],
                        help="the first rung's env steps")
    parser.add_argument("--factor", nargs="+", type=float, default=[2, 3, 4], help="each rung's budget over the last")
    parser.add_argument("--eta", nargs="+", type=int, default=[2, 3], help="1/eta of the sizes go on at each rung")
    parser.add_argument("--key", nargs="+", default=["overall_best", "best"], choices=["overall_best", "best"])
    parser.add_argument("--out", help="also write OUT.md and OUT.json")
    args = parser.parse_args()

    table = [run for path in args.tables for run in json.loads(path.read_text())["runs"]]
    missing = sorted(set(args.sizes) - {r["variant"] for r in table})
    if missing:
        raise SystemExit(f"race_replay.py: {' '.join(map(str, args.tables))} hold no runs of {missing}")
    fixed = [r for r in table if r["variant"] in args.sizes]
    seeds = sorted({r["seed"] for r in fixed})
    by_seed: dict[int, dict[str, tuple[list[dict], float]]] = {}
    for r in fixed:
        run_dir = args.runs / f"{r['variant']}-seed{r['seed']}"
        rows = read_metrics(run_dir)
        if not rows:
            raise SystemExit(f"race_replay.py: {run_dir}: no metrics.jsonl rows for {r['variant']} seed {r['seed']}")
        by_seed.setdefault(r["seed"], {})[r["variant"]] = (rows, r["env_steps"] if r["reached"] else math.inf)
    best = best_fixed(fixed, args.sizes)
    best_median = statistics.median(r["env_steps"] for r in fixed if r["variant"] == best and r["reached"])
    best_reached = sum(r["reached"] for r in fixed if r["variant"] == best)
    rows = []
    for key, first, factor, eta in itertools.product(args.key, args.first, args.factor, args.eta):
        rungs = [first * factor**k for k in range(64) if first * factor**k < 1e12]
        results = [race(by_seed[s], rungs, key, eta) for s in seeds]
        done = [steps for steps, _ in results if steps < math.inf]
        rows.append({"key": key, "first": first, "factor": factor, "eta": eta, "reached": len(done),
                     "median_env_steps": statistics.median(done) if done else None,
                     "winners": [w for _, w in results]})
    lines = [f"seeds {seeds}; sizes {args.sizes}; the best fixed size in hindsight: {best}, "
             f"{best_reached}/{len(seeds)} at a median of {best_median:,.0f} env steps", "",
             "| key | first rung | factor | eta | reached | median env steps | / best fixed | winners |",
             "|---|---|---|---|---|---|---|---|"]
    for r in rows:
        median = r["median_env_steps"]
        lines.append(f"| {r['key']} | {r['first']:,.0f} | {r['factor']:g} | {r['eta']} | {r['reached']}/{len(seeds)} | "
                     + (f"{median:,.0f} | {median / best_median:.2f}" if median is not None else "- | -")
                     + f" | {' '.join(w or '-' for w in r['winners'])} |")
    text = "\n".join(lines) + "\n"
    print(text, end="")
    if args.out:
        command = shlex.join(["python", "benchmarks/race_replay.py", *sys.argv[1:]])
        title = "# A race of sizes, replayed (`benchmarks/race_replay.py`)"
        atomic_write_text(f"{args.out}.md", f"{title}\n\n`{command}`\n\n{text}")
        saved = {"seeds": seeds, "sizes": args.sizes, "best_fixed": best, "best_fixed_reached": best_reached,
                 "best_fixed_median": best_median, "rows": rows}
        atomic_write_text(f"{args.out}.json", json.dumps(saved, indent=1) + "\n")

if __name__ == "__main__":
    main()
