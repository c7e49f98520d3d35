"""The optimiser's latest mean against its moving average (`budget.mean_average`), on one run.

A confirmation plays the optimiser's mean (ARS's theta); this measures what averaging it
over generations changes in the policy that plays. Step 1 trains a config with no reachable
target (so nothing stops it and no confirmation runs) and the latest mean playing each
generation (`mean_average = 0`: the averaged mean's episodes would feed the observation
normaliser and change the trajectory), and records the mean, as tree weights, after every
generation. Step 2 plays, at points spread over
the last 40 % of the run, the latest mean and its moving averages at several decays on the same
fresh episodes (seeds from 2^31 + OFFSET: never a training seed), and prints each one's mean
return and its falls (returns below --fall).

    python benchmarks/mean_average.py --config configs/bipedal_walker.toml --seed 4 \\
        --env-steps 30000000 --out /tmp/mean_average_s4
    python benchmarks/mean_average.py --score-only --out /tmp/mean_average_s4
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import numpy as np

from treevo import seeds
from treevo.config import load_config
from treevo.evaluation import opened
from treevo.policy import Policy
from treevo.rundir import read_metrics
from treevo.train import Trainer


def record(config_path: str, seed: int, env_steps: int, out: Path) -> None:
    config = load_config(config_path, [f"seed={seed}", "budget.seconds=0", f"budget.env_steps={env_steps}",
                                       "budget.target=1e9", "budget.mean_average=0"])
    trail: list[np.ndarray] = []

    class Recording(Trainer):
        def _generation(self, started: float) -> dict:
            row = super()._generation(started)
            trail.append(self._mean_weights().copy())
            return row

    Recording(config, out / "run").run_loop()
    np.save(out / "means.npy", np.array(trail))


def moving_average(trail: np.ndarray, decay: float) -> np.ndarray:
    averaged, current = np.empty_like(trail), trail[0]
    for i, latest in enumerate(trail):
        current = decay * current + (1 - decay) * latest
        averaged[i] = current
    return averaged


def score(out: Path, decays: list[float], points: int, episodes: int, offset: int, fall: float,
          workers: int) -> dict:
    trail = np.load(out / "means.npy")
    policy = Policy.load(out / "run" / "policies" / "best.json")
    grid = np.linspace(int(0.6 * len(trail)), len(trail) - 1, points).astype(int)
    series = {"latest": trail, **{str(d): moving_average(trail, d) for d in decays}}
    rows = np.stack([series[name][g] for g in grid for name in series])
    with opened(policy.env_id, workers) as evaluator:
        evaluator.set_tree(policy.tree)
        returns = evaluator.evaluate(rows, seeds.held_out(offset, episodes)).raw_returns
    returns = returns.reshape(len(grid), len(series), episodes)
    centre = [r.get("centre") for r in read_metrics(out / "run")]
    print(f"{'generation':>10} {'train':>6} | " + " | ".join(f"{name:>12}" for name in series)
          + f"   (mean over {episodes} episodes, falls < {fall:g})")
    for i, g in enumerate(grid):
        cells = [f"{returns[i, j].mean():6.1f} {int((returns[i, j] < fall).sum()):3d}f" for j in range(len(series))]
        print(f"{g:>10} {centre[g]:6.1f} | " + " | ".join(f"{c:>12}" for c in cells))
    summary = {name: {"median_mean": float(np.median(returns[:, j].mean(axis=1))),
                      "mean_falls": float((returns[:, j] < fall).sum(axis=1).mean()),
                      "last_third_mean": float(returns[len(grid) * 2 // 3:, j].mean())}
               for j, name in enumerate(series)}
    for name, s in summary.items():
        print(f"{name:>8}: median of the means {s['median_mean']:.1f}, falls per {episodes} episodes "
              f"{s['mean_falls']:.2f}, mean over the last third of the points {s['last_third_mean']:.1f}")
    result = {"generations": grid.tolist(), "series": list(series), "returns_mean": returns.mean(axis=2).tolist(),
              "falls": (returns < fall).sum(axis=2).tolist(), "summary": summary}
    (out / "scores.json").write_text(json.dumps(result, indent=1))
    return result


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--config", default="configs/bipedal_walker.toml")
    parser.add_argument("--seed", type=int, default=4)
    parser.add_argument("--env-steps", type=int, default=30_000_000)
    parser.add_argument("--out", type=Path, required=True)
    parser.add_argument("--score-only", action="store_true", help="score an earlier recording in --out")
    parser.add_argument("--decays", type=float, nargs="+", default=[0.9, 0.97, 0.99])
    parser.add_argument("--points", type=int, default=12)
    parser.add_argument("--episodes", type=int, default=100)
    parser.add_argument("--offset", type=int, default=5000, help="first episode seed, from 2^31")
    parser.add_argument("--fall", type=float, default=250.0, help="a return below this counts as a fall")
    parser.add_argument("--workers", type=int, default=0)
    args = parser.parse_args()
    if not args.score_only:
        args.out.mkdir(parents=True, exist_ok=True)
        record(args.config, args.seed, args.env_steps, args.out)
    score(args.out, args.decays, args.points, args.episodes, args.offset, args.fall, args.workers)


if __name__ == "__main__":
    main()
