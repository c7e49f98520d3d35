"""BipedalWalker: the default config against ARS on a one-leaf linear tree, same seeds, side by side.

    python benchmarks/vs_ars.py [--seeds 0 1 2] [--modes default ars] [--seconds 900] [--episodes 100]
                                [--out runs/vs_ars]

For each seed, trains `configs/bipedal_walker.toml` as it is ("default") and
the same config as plain ARS ("ars": optimizer.kind = "ars" on one linear
leaf that never grows, observations normalised, rewards clipped while
training, 16 antithetic directions, step 0.02, noise 0.03: Mania et al.'s
V2-t as the reference run used it), one after the other on the same machine,
each until its confirmed target or --seconds. Then each run's best policy is scored on --episodes
held-out episodes of Gymnasium's own BipedalWalker-v3 (the config trains on treevo's native port).
Prints and writes (OUT.md, OUT.json) per run: wall time and env steps at the stop,
held-out mean ± std, min, share of episodes >= 300; and per mode: the success rate (held-out mean >= 300) and the medians.
A run folder that already holds a finished run is read, not run again.
The committed run is results/bipedal_walker/vs_ars/ (OUT.md, OUT.json, each run's best policy).
"""

from __future__ import annotations

import argparse
import json
import platform
import statistics
from pathlib import Path

from treevo.atomic import atomic_write_text
from treevo.config import load_config
from treevo.held_out import evaluate_policy
from treevo.policy import Policy
from treevo.rundir import RunDir, read_metrics
from treevo.train import train

CONFIG = Path(__file__).resolve().parent.parent / "configs" / "bipedal_walker.toml"
ARS = ["optimizer.kind=ars", "tree.leaf=linear", "tree.box_leaves=centred", "growth.strategy=none",
       "optimizer.popsize=32", "optimizer.sigma0=0.03", "optimizer.step_size=0.02", "optimizer.top_directions=0",
       "optimizer.normalize_observations=true", "optimizer.x0_range=[-1e-6, 1e-6]", "env.shaping=clip",
       "env.episodes=1", "budget.mean_average=0", "budget.confirm_best=true"]  # theta itself, and the best sample
MODES = {"default": [], "ars": ARS}
SOLVED = 300.0
HELD_OUT_ENV = "BipedalWalker-v3"  # Gymnasium's own walker, whichever env the runs trained on


def run_once(mode: str, seed: int, seconds: float, episodes: int, out: Path) -> dict:
    run_dir = out / "runs" / f"{mode}-seed{seed}"
    try:
        state = RunDir(run_dir).load_checkpoint()
        finished = state.stop_reason is not None
    except ValueError:
        finished = False
    if not finished:
        config = load_config(CONFIG, MODES[mode] + [f"seed={seed}", f"budget.seconds={seconds}",
                                                    "budget.generations=1000000", "budget.env_steps=0"])
        run_dir.mkdir(parents=True, exist_ok=True)
        train(config, run_dir)
    last = read_metrics(run_dir)[-1]
    report = evaluate_policy(Policy.load(run_dir / "policies" / "best.json"), HELD_OUT_ENV, episodes=episodes,
                             workers=0)
    held_out = report.as_dict()
    return {"mode": mode, "seed": seed, "seconds": last["elapsed_s"], "env_steps": last["env_steps"],
            "nodes": last["nodes"], "weights": last["weights"], "held_out": held_out["mean"], "std": held_out["std"],
            "min": held_out["min"], "share_300": held_out["share_above_threshold"],
            "solved": held_out["mean"] >= SOLVED}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--seeds", type=int, nargs="+", default=[0, 1, 2])
    parser.add_argument("--modes", nargs="+", choices=sorted(MODES), default=list(MODES))
    parser.add_argument("--seconds", type=float, default=900.0, help="wall-time budget per run")
    parser.add_argument("--episodes", type=int, default=100, help="held-out episodes per run")
    parser.add_argument("--out", default="runs/vs_ars")
    args = parser.parse_args()
    out = Path(args.out)
    rows = [run_once(mode, seed, args.seconds, args.episodes, out) for seed in args.seeds for mode in args.modes]
    lines = [f"# BipedalWalker-v3: default config vs ARS on a linear leaf ({platform.node()}, "
             f"{args.seconds:.0f} s per run, {args.episodes} held-out episodes)", "",
             "| mode | seed | solved | held-out | min | share >= 300 | nodes | weights | seconds | env steps |",
             "|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        lines.append(f"| {r['mode']} | {r['seed']} | {'yes' if r['solved'] else 'no'} | {r['held_out']:.1f} ± "
                     f"{r['std']:.1f} | {r['min']:.1f} | {100 * r['share_300']:.0f} % | {r['nodes']} | {r['weights']} | "
                     f"{r['seconds']:.0f} | {r['env_steps']:,} |")
    lines += ["", "| mode | solved | median held-out | median seconds | median env steps |", "|---|---|---|---|---|"]
    for mode in args.modes:
        mine = [r for r in rows if r["mode"] == mode]
        lines.append(f"| {mode} | {sum(r['solved'] for r in mine)}/{len(mine)} | "
                     f"{statistics.median(r['held_out'] for r in mine):.1f} | "
                     f"{statistics.median(r['seconds'] for r in mine):.0f} | "
                     f"{statistics.median(r['env_steps'] for r in mine):,.0f} |")
    text = "\n".join(lines) + "\n"
    print(text)
    atomic_write_text(out.parent / f"{out.name}.md", text)  # not with_suffix: "sf0.75" is a name
    atomic_write_text(out.parent / f"{out.name}.json", json.dumps(rows, indent=1) + "\n")


if __name__ == "__main__":
    main()
