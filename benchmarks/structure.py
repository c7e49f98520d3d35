"""Which tree size does a task need? The structure suite (issue #36).

    python benchmarks/structure.py [--tasks pendulum acrobot ...] [--seeds 0 1 ... 9] [--methods ...] [--env-steps N]
        [--held-out 100] [--set KEY=VALUE ...] [--runs runs/structure] [--out results/structure]

On each task of the suite (`SUITE`: its config and env-step budget), every method (`methods`) runs
every seed at the same env-step budget: the best single leaf (CMA-ES with IPOP restarts, and ARS
for box actions), fixed trees of 3, 7 and 15 nodes (with restarts), growth from one leaf with the
warm start and with the thesis' reset, and the task's config as it is (`default`). Each run's best
policy then plays --held-out episodes on seeds from 2^31. Per task it writes OUT/TASK.md and
OUT/TASK.json (OUT/TASK_seedsA-B.* for seeds other than 0-9), rewritten after every seed so an
interrupted suite leaves the seeds it finished.
The runs themselves are compare.py's (`run_variant`): a run folder RUNS/TASK/METHOD-seedS that
holds a finished run of the same config is read, not run again.
"""

from __future__ import annotations

import argparse
import json
import platform
import statistics
import time
from pathlib import Path

from compare import made_by_line, paired, paired_difference, run_variant, spread

from treevo.atomic import atomic_write_text
from treevo.config import load_config
from treevo.envs import env_spaces
from treevo.policy import Policy

# task: (config, env steps per run). Budgets from a pilot on seeds 0-1 (docs/experiments.md): a few
# times the env steps the slowest method that reached the target needed there.
SUITE = {
    "cartpole_swingup": ("configs/cartpole_swingup.toml", 30_000_000),
    "pendulum": ("configs/pendulum.toml", 20_000_000),
    "acrobot": ("configs/acrobot.toml", 5_000_000),
    "mountain_car": ("configs/mountain_car.toml", 5_000_000),
    "mountain_car_100": ("configs/mountain_car_100.toml", 10_000_000),  # a stricter target, where a leaf stops short
    "mountain_car_continuous": ("configs/mountain_car_continuous.toml", 5_000_000),
    # Box2D in Python: a run is minutes, not seconds (LunarLander-v3's default reaches 230 in 1.6 M steps).
    "lunar_lander": ("configs/lunar_lander.toml", 5_000_000),
    "lunar_lander_continuous": ("configs/lunar_lander_continuous.toml", 5_000_000),
    "bipedal_walker": ("configs/bipedal_walker.toml", 20_000_000),
}
ONE_TREE = "race.sizes=[]"  # each method trains one tree, also on a config that races sizes
FIXED = ["growth.strategy=none", "optimizer.restarts=9", ONE_TREE]  # a stuck fixed tree starts over (IPOP)
# ARS as configs/bipedal_walker.toml runs it: one centred linear leaf from zero, normalised observations.
ARS = ["optimizer.kind=ars", "tree.leaf=linear", "tree.box_leaves=centred", "optimizer.popsize=16",
       "optimizer.sigma0=0.03", "optimizer.step_size=0.02", "optimizer.normalize_observations=true",
       "optimizer.x0_range=[-1e-6, 1e-6]"]


def methods(box: bool) -> list[tuple[str, list[str]]]:
    """The methods, the best single leaf first (the baseline of the paired ratios)."""
    return [("leaf-cma", [*FIXED, "tree.nodes=1"]),
            *([("leaf-ars", [*FIXED, "tree.nodes=1", *ARS])] if box else []),
            *[(f"fixed-{n}", [*FIXED, f"tree.nodes={n}"]) for n in (3, 7, 15)],
            ("grow-warm", ["growth.strategy=random", "growth.cma=warm", "optimizer.restarts=9", ONE_TREE]),
            ("grow-reset", ["growth.strategy=random", "growth.cma=reset", "optimizer.restarts=9", ONE_TREE]),
            ("default", [])]  # the task's config as it is: what a user who never chooses a size gets


FIXED_SIZES = ("leaf-cma", "fixed-")  # the methods whose size is chosen, not grown: a leaf and fixed-N


def best_fixed(runs: list[dict], names: list[str]) -> str:
    """The fixed size (a leaf counted) chosen in hindsight: most seeds reached, then fewest median env steps."""
    def score(name: str) -> tuple[int, float]:
        done = [r["env_steps"] for r in runs if r["variant"] == name and r["reached"]]
        return len(done), -(statistics.median(done) if done else 0.0)
    return max((n for n in names if n.startswith(FIXED_SIZES)), key=score, default=names[0])


def report(task: str, config: str, args: argparse.Namespace, variants: list[tuple[str, list[str]]],
           runs: list[dict]) -> str:
    names = [name for name, _ in variants]
    seeds = sorted({r["seed"] for r in runs})
    lines = [f"# Structure suite: {task} (`{config}`)", "",
             f"{platform.node()} ({platform.machine()}), {time.strftime('%Y-%m-%d')}; seeds {seeds}; "
             f"{args.budget:,} env steps per run; target and confirmation as in the config; "
             f"{args.held_out} held-out episodes per run{' of ' + args.held_out_env if args.held_out_env else ''}; "
             f"overrides for all: {args.set or 'none'}.", "",
             "| method | reached target | env steps to target: median [q1, q3] | wall s to target | "
             "held-out mean: median [min] | nodes of the best policy: median [min, max] |",
             "|---|---|---|---|---|---|"]
    for name in names:
        mine = [r for r in runs if r["variant"] == name]
        done = [r for r in mine if r["reached"]]
        scores = [r["held_out"] for r in mine]
        nodes = [r["policy_nodes"] for r in mine]
        lines.append(f"| {name} | {len(done)}/{len(mine)} | {spread([r['env_steps'] for r in done])} | "
                     f"{spread([r['seconds'] for r in done], 1)} | {statistics.median(scores):.1f} [{min(scores):.1f}] | "
                     f"{statistics.median(nodes):g} [{min(nodes)}, {max(nodes)}] |")
    fixed = best_fixed(runs, names)
    pairs = [(name, names[0]) for name in names[1:]]
    pairs += [(g, fixed) for g in ("grow-warm", "grow-reset", "default") if fixed != names[0]]
    pairs += [("grow-warm", "grow-reset"), ("default", "grow-reset")]  # the warm start against the thesis' reset
    pairs = [(a, b) for a, b in dict.fromkeys(pairs) if a in names and b in names]  # --methods may leave some out
    lines += ["", f"Paired per seed on env steps to the target (a run that never reached it counted as infinitely "
                  f"slow: a per-seed 0.00 where only the method reached it; nan where the baseline missed on half the "
                  f"seeds or more); the best fixed size in hindsight is {fixed}:", "",
              "| ratio | median per-seed ratio [bootstrap 95 %] | seeds | ratio of median env steps |",
              "|---|---|---|---|"]
    lines += [paired(runs, a, b, key="env_steps") for a, b in pairs]
    lines += ["", "Paired per seed on the held-out mean (the score at the stop, target or budget):", "",
              "| difference | median per-seed difference [bootstrap 95 %] | seeds ahead |", "|---|---|---|"]
    lines += [paired_difference(runs, a, b) for a, b in pairs]
    lines += ["", "| seed | method | reached | env steps | seconds | nodes at the end | best policy's nodes | growths "
                  "| restarts | held-out |", "|---|---|---|---|---|---|---|---|---|---|"]
    lines += [f"| {r['seed']} | {r['variant']} | {'yes' if r['reached'] else 'no'} | {r['env_steps']:,} | "
              f"{r['seconds']:.1f} | {r['nodes']} | {r['policy_nodes']} | {r['growths']} | {r['restarts']} | "
              f"{r['held_out']:.1f} |" for r in runs]
    lines += ["", "Overrides of each method on the config:", ""]
    lines += [f"- {name}: `{' '.join(overrides)}`" for name, overrides in variants]
    lines += ["", made_by_line(runs)]
    return "\n".join(lines) + "\n"


def run_task(task: str, args: argparse.Namespace) -> None:
    config, budget = SUITE[task]
    args.budget = args.env_steps or budget
    run_args = argparse.Namespace(set=[*args.set, f"budget.env_steps={args.budget}"], evaluations=0,
                                  seconds=args.seconds, held_out=args.held_out, held_out_env=args.held_out_env)
    box = not hasattr(env_spaces(load_config(config).env.id)[1], "n")
    variants = [(m, o) for m, o in methods(box) if not args.methods or m in args.methods]
    name = task if args.seeds == list(range(10)) else f"{task}_seeds{args.seeds[0]}-{args.seeds[-1]}"
    out = Path(args.out)
    runs: list[dict] = []
    for seed in args.seeds:
        for method, overrides in variants:
            run_dir = Path(args.runs) / task / f"{method}-seed{seed}"
            run = {"variant": method, **run_variant(config, overrides, seed, run_args, run_dir),
                   "policy_nodes": Policy.load(run_dir / "policies" / "best.json").tree.num_nodes}
            runs.append(run)
            print(f"{task} seed {seed} {method}: {'reached' if run['reached'] else 'NOT reached'} after "
                  f"{run['env_steps']:,} steps, {run['seconds']:.0f} s, {run['policy_nodes']} nodes, "
                  f"held-out {run['held_out']:.1f}", flush=True)
        # After every seed: a suite stopped part-way leaves a table of the seeds it finished.
        out.mkdir(parents=True, exist_ok=True)
        text = report(task, config, args, variants, runs)
        atomic_write_text(out / f"{name}.md", text)
        atomic_write_text(out / f"{name}.json", json.dumps(
            {"task": task, "config": config, "env_steps": args.budget, "held_out": args.held_out,
             "held_out_env": args.held_out_env,
             "methods": dict(variants), "overrides": args.set, "runs": runs}, indent=1) + "\n")
    print(text)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--tasks", nargs="+", choices=sorted(SUITE), default=list(SUITE))
    parser.add_argument("--seeds", type=int, nargs="+", default=list(range(10)))
    parser.add_argument("--methods", nargs="+", choices=[m for m, _ in methods(box=True)], help="only these (e.g. leaf-cma fixed-3); the "
                        "first is the baseline of the paired ratios; default: all")
    parser.add_argument("--env-steps", type=int, default=0, help="env steps per run; 0 = the task's budget in SUITE")
    parser.add_argument("--seconds", type=float, default=1800.0, help="wall-time safety cap per run")
    parser.add_argument("--held-out", type=int, default=100, metavar="N", help="held-out episodes per run")
    parser.add_argument("--held-out-env", metavar="ENV", help="of this env (e.g. Pendulum-v1, Gymnasium's twin of "
                        "the native env trained on); default: the env trained on")
    parser.add_argument("--set", action="append", default=[], help="config overrides for every method")
    parser.add_argument("--runs", default="runs/structure", help="run folders: RUNS/TASK/METHOD-seedS")
    parser.add_argument("--out", default="results/structure", help="tables: OUT/TASK.md and OUT/TASK.json")
    args = parser.parse_args()
    if args.held_out < 1:
        parser.error(f"--held-out must be at least 1, got {args.held_out}")
    for task in args.tasks:
        run_task(task, args)


if __name__ == "__main__":
    main()
