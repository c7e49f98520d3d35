"""How often would issue #36's growth condition hold by the luck of the seeds? A bootstrap over pooled runs.

    python benchmarks/hindsight.py results/structure/acrobot.json results/structure/acrobot_seeds10-19.json \
        [--methods fixed-15 default ...] [--within 1.25] [--draw 10] [--resamples 10000] [--alias A=B]

The condition: on a set of seeds, a method reaches the target on at least as many seeds as the best
fixed size chosen in hindsight (structure.py's rule: most seeds reached, then fewest median env steps),
at no more than `--within` x that size's median env steps. Each JSON is a structure.py or compare.py
table (its "runs"); the runs of all files are pooled over the seeds every method has. Draws of `--draw`
seeds with replacement then say how often the condition holds for each method (`--methods`, else
every method of the tables), the fixed sizes (those named leaf-cma or fixed-N) included: where every
size is as fast as the others, even the best one in expectation passes only about half the draws, so
a miss on one set of seeds says little.
"""

from __future__ import annotations

import argparse
import json
import statistics
import sys
from pathlib import Path

import numpy as np

from structure import FIXED_SIZES, best_fixed

from treevo.atomic import atomic_write_text


def pooled(paths: list[Path], aliases: dict[str, str]) -> dict[str, dict[int, dict]]:
    """method -> seed -> run, from every file; a method and seed twice is an error (which file to trust?)."""
    by: dict[str, dict[int, dict]] = {}
    for path in paths:
        for run in json.loads(path.read_text())["runs"]:
            name = aliases.get(run["variant"], run["variant"])
            if run["seed"] in by.setdefault(name, {}):
                raise SystemExit(f"hindsight.py: {path}: {name} seed {run['seed']} is in an earlier file too")
            by[name][run["seed"]] = {**run, "variant": name}
    return by


def holds(runs: list[dict], method: str, best: str, within: float) -> bool:
    """Whether `method` meets the condition against the fixed size `best` on the draw's `runs`."""
    reached = {name: [r["env_steps"] for r in runs if r["variant"] == name and r["reached"]] for name in (method, best)}
    if len(reached[method]) < len(reached[best]):
        return False
    # Where no fixed size reached the target in the draw, reaching it as often (maybe never) is enough.
    return not reached[best] or statistics.median(reached[method]) <= within * statistics.median(reached[best])


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("tables", nargs="+", type=Path, help="structure.py or compare.py JSON tables")
    parser.add_argument("--methods", nargs="+", metavar="METHOD", help="only these (default: every method of the "
                        "tables); pooled over the seeds all of them have")
    parser.add_argument("--within", type=float, default=1.25, help="of the best fixed size's median env steps")
    parser.add_argument("--draw", type=int, default=10, help="seeds per draw (the issue's claim sets have 10)")
    parser.add_argument("--resamples", type=int, default=10_000)
    parser.add_argument("--seed", type=int, default=0, help="of the draws")
    parser.add_argument("--out", type=Path, metavar="PATH", help="also write the table to PATH.md and its rows to PATH.json")
    parser.add_argument("--alias", action="append", default=[], metavar="NAME=METHOD",
                        help="read a compare.py variant as a structure.py method (e.g. fixed15=fixed-15)")
    args = parser.parse_args()
    if bad := [a for a in args.alias if "=" not in a]:
        parser.error(f"--alias {bad[0]}: expected NAME=METHOD")
    aliases = dict(a.split("=", 1) for a in args.alias)
    by = pooled(args.tables, aliases)
    names = args.methods or list(by)
    if unknown := sorted(set(names) - set(by)):
        parser.error(f"--methods {' '.join(unknown)}: not in the tables, which have {sorted(by)}")
    fixed = [name for name in names if name.startswith(FIXED_SIZES)]
    if not fixed:
        parser.error(f"no fixed size among {names} (a method named leaf-cma or fixed-N)")
    seeds = sorted(set.intersection(*(set(by[name]) for name in names)))
    if not seeds:
        parser.error(f"no seed has a run of every method {names}")
    rng = np.random.default_rng(args.seed)
    runs_of = lambda chosen: [by[name][int(s)] for s in chosen for name in names]  # a seed drawn twice counts twice
    # Each draw's runs and its best fixed size in hindsight, the same bar for every method.
    draws = [(runs, best_fixed(runs, fixed)) for runs in
             (runs_of(rng.choice(seeds, size=args.draw)) for _ in range(args.resamples))]
    best = best_fixed(runs_of(seeds), fixed)
    best_done = [by[best][s]["env_steps"] for s in seeds if by[best][s]["reached"]]
    span = f"{seeds[0]}-{seeds[-1]}" if seeds == list(range(seeds[0], seeds[-1] + 1)) else ", ".join(map(str, seeds))
    lines = [f"{len(seeds)} seeds pooled ({span}) from {len(args.tables)} tables; fixed sizes {', '.join(fixed)}, "
             f"the best over all seeds {best}; {args.resamples:,} draws of {args.draw} seeds", "",
             f"| method | reached | median env steps | / {best} | P(within {args.within:g} x the best of the fixed sizes "
             f"in hindsight) |", "|---|---|---|---|---|"]
    rows = []
    for name in names:
        done = [by[name][s]["env_steps"] for s in seeds if by[name][s]["reached"]]
        median = f"{statistics.median(done):,.0f}" if done else "-"
        ratio = f"{statistics.median(done) / statistics.median(best_done):.2f}" if done and best_done else "-"
        share = float(np.mean([holds(runs, name, bar, args.within) for runs, bar in draws]))
        lines.append(f"| {name} | {len(done)}/{len(seeds)} | {median} | {ratio} | {share:.2f} |")
        rows.append({"method": name, "reached": len(done), "seeds": len(seeds), "p_within": share})
    text = "\n".join(lines) + "\n"
    print(text, end="")
    if args.out:
        command = " ".join(["python benchmarks/hindsight.py", *sys.argv[1:]])
        atomic_write_text(Path(f"{args.out}.md"), f"# How often #36's growth condition holds on draws of {args.draw} "
                                                       f"seeds\n\n`{command}`\n\n{text}")
        atomic_write_text(Path(f"{args.out}.json"), json.dumps(
            {"tables": list(map(str, args.tables)), "seeds": seeds, "best_fixed": best, "within": args.within,
             "draw": args.draw, "resamples": args.resamples, "rows": rows}, indent=1) + "\n")


if __name__ == "__main__":
    main()
