"""Config variants side by side on the same seeds: how often and how fast each reaches the target.

    python benchmarks/compare.py --question warm-vs-reset --config configs/cartpole_swingup.toml \
        --seeds 0 1 2 ... --evaluations 60000 [--held-out 100] [--set KEY=VALUE ...] --out runs/compare/NAME
    python benchmarks/compare.py --variant reset growth.cma=reset --variant warm growth.cma=warm ...

A question names a preset list of variants (`QUESTIONS`); `--variant NAME OVERRIDE...` gives
them by hand. Every variant runs every seed, one run after the other so all see the same
machine; `--set` overrides apply to all of them. The first variant is the baseline: each other
one gets a paired comparison with it (per-seed ratio of evaluations to the target, a run that
never reached it counted as infinitely slow; the median ratio and a bootstrap 95 % interval over
seeds). A run that does not reach the target within --evaluations (the cap that does not depend
on how busy the machine is; --seconds is only a safety net) is censored. With --held-out N the
policy each run stopped with plays N held-out episodes. Writes runs under OUT/runs and a
summary to OUT.md and OUT.json; a run folder that holds a finished run of the same config is read,
not run again, and an interrupted one is resumed where its checkpoint left it, so an interrupted
comparison can be completed (a finished run of another config is an error).
A comparison worth keeping is committed as its OUT.md and OUT.json in results/<task>/<question>/.
"""

from __future__ import annotations

import argparse
import contextlib
import json
import math
import platform
import statistics
import sys
import time
from collections import Counter
from collections.abc import Iterator
from pathlib import Path

import numpy as np

from treevo.atomic import atomic_write_text
from treevo.config import Config, load_config
from treevo.held_out import evaluate_policy
from treevo.policy import Policy
from treevo.race import run_race
from treevo.rundir import RACE, RunDir, made_by, read_metrics
from treevo.train import Stopped, Summary, Trainer, TrainState

QUESTIONS: dict[str, list[tuple[str, list[str]]]] = {
    # The thesis' reset against this project's warm start, on the same growth schedule.
    "warm-vs-reset": [("reset", ["growth.cma=reset"]), ("warm", ["growth.cma=warm"])],
    # Does growing pay, against a tree of a fixed size trained from the start?
    "fixed-vs-growing": [("growing", []),
                         *[(f"fixed-{n}", ["growth.strategy=none", f"tree.nodes={n}"]) for n in (1, 3, 7)]],
    # Which leaf to split: a random walk from the root (the thesis) or the most-activated leaf.
    "growth-strategy": [("random", ["growth.strategy=random"]),
                        ("most-activated", ["growth.strategy=most-activated"])],
}


def spread(values: list[float], digits: int = 0) -> str:
    """Median [q1, q3] of `values`."""
    if not values:
        return "-"
    if len(values) == 1:
        return f"{values[0]:,.{digits}f}"
    q = statistics.quantiles(values, n=4, method="inclusive")
    return f"{statistics.median(values):,.{digits}f} [{q[0]:,.{digits}f}, {q[2]:,.{digits}f}]"


def cost(run: dict, key: str = "evaluations") -> float:
    """Evaluations (or `key`) to the target; a run that never reached it costs infinitely much."""
    return run[key] if run["reached"] else math.inf


def median_interval(values: list[float], resamples: int) -> tuple[float, float]:
    """A bootstrap 95 % interval of the median of `values` (resampled with a fixed seed)."""
    rng = np.random.default_rng(0)
    boot = np.sort([np.median(rng.choice(values, len(values))) for _ in range(resamples)])
    return boot[int(0.025 * resamples)], boot[int(0.975 * resamples) - 1]


def paired(runs: list[dict], variant: str, baseline: str, resamples: int = 10_000, key: str = "evaluations") -> str:
    """`variant` against `baseline` seed by seed: the median of the per-seed ratios of `cost`
    with a bootstrap 95 % interval over seeds (both censored, inf/inf, is left out), and the
    ratio of the two medians."""
    by = {(r["seed"], r["variant"]): r for r in runs}
    seeds = sorted({r["seed"] for r in runs})
    ratios = [cost(by[s, variant], key) / cost(by[s, baseline], key) for s in seeds
              if not (math.isinf(cost(by[s, variant], key)) and math.isinf(cost(by[s, baseline], key)))]
    medians = {v: statistics.median(cost(by[s, v], key) for s in seeds) for v in (variant, baseline)}
    of_medians = medians[variant] / medians[baseline] if math.isfinite(medians[baseline]) else math.nan
    if not ratios:
        return f"| {variant} / {baseline} | - | - | {of_medians:.2f} |"
    low, high = median_interval(ratios, resamples)
    return (f"| {variant} / {baseline} | {statistics.median(ratios):.2f} [{low:.2f}, {high:.2f}] | "
            f"{len(ratios)} | {of_medians:.2f} |")


def paired_difference(runs: list[dict], variant: str, baseline: str, key: str = "held_out",
                      resamples: int = 10_000) -> str:
    """`variant` minus `baseline` on `key` (a score: more is better) seed by seed: the median per-seed
    difference with a bootstrap 95 % interval over seeds, and the seeds where `variant` is ahead."""
    by = {(r["seed"], r["variant"]): r for r in runs}
    diffs = [by[s, variant][key] - by[s, baseline][key] for s in sorted({r["seed"] for r in runs})]
    low, high = median_interval(diffs, resamples)
    return (f"| {variant} - {baseline} | {statistics.median(diffs):+.1f} [{low:+.1f}, {high:+.1f}] | "
            f"{sum(d > 0 for d in diffs)}/{len(diffs)} |")


HELD_OUT_CACHE = "held_out_"  # held_out's score files in a run folder: HELD_OUT_CACHE + episodes [+ _env] + .json


def finished_state(run_dir: Path) -> TrainState | None:
    """The final state of a finished run in `run_dir`, or None."""
    try:
        state = RunDir(run_dir).load_checkpoint()
    except ValueError:
        return None
    return state if state.stop_reason is not None else None


def finished_run(run_dir: Path, config: Config, refused: str) -> TrainState | None:
    """`finished_state`, if the run there is of `config`; a finished run of other settings would pass
    for this one's result, so it is refused with `refused` (which script, which config, which option)."""
    state = finished_state(run_dir)
    if state is not None and load_config(run_dir / "config.toml") != config:
        raise SystemExit(refused.format(run_dir=run_dir))
    return state


@contextlib.contextmanager
def holding(run_dir: Path) -> Iterator[RunDir]:
    """The run folder, held for this script (the lock `treevo train` takes: two suites over one --runs must not
    both write one run). A stopping signal inside ends the script with 128 + its number and a line saying how to
    resume (the trainer has checkpointed; a traceback would read as a crash)."""
    run_dir.mkdir(parents=True, exist_ok=True)
    run = RunDir(run_dir)
    with run.locked(Path(sys.argv[0]).name):  # the script's name, where a refusal names the holder
        try:
            yield run
        except Stopped as stop:
            print(f"{Path(sys.argv[0]).name}: stopped by {stop}; {run_dir} is checkpointed, and the same command "
                  "resumes it", file=sys.stderr, flush=True)
            sys.exit(128 + stop.signum)


def start_afresh(run: RunDir) -> None:
    """Remove what a run of another config left: its files and the held-out scores cached beside them."""
    run.clear()
    for cached in run.path.glob(f"{HELD_OUT_CACHE}*.json"):
        cached.unlink()


def completed_run(run_dir: Path, config: Config, refused: str) -> TrainState:
    """The finished state of `config`'s run in `run_dir`: read back if it finished, resumed where its
    checkpoint left it if it was interrupted (exact resume: the result of a run never stopped), else
    run afresh, `holding` the folder. A finished run of another config is refused with `refused` (see
    `finished_run`), and so is a folder another process is training in."""
    with holding(run_dir) as run:
        state = finished_run(run_dir, config, refused)
        if state is not None:
            return state
        trainer = None
        if load_config_or_none(run_dir) == config:
            try:
                trainer = Trainer(config, run_dir, resume=True)
                print(f"{Path(sys.argv[0]).name}: resuming {run_dir}", file=sys.stderr, flush=True)
            except ValueError as e:  # a checkpoint of another treevo, or none yet: the run starts again
                print(f"{Path(sys.argv[0]).name}: not resuming {run_dir} ({e}); starting it again", file=sys.stderr,
                      flush=True)
        if trainer is None:
            start_afresh(run)
            trainer = Trainer(config, run_dir)
        trainer.run_loop()
        return finished_state(run_dir)


def completed_race(run_dir: Path, config: Config, refused: str) -> Summary:
    """`completed_run` for a race of tree sizes (config [race]): a race replays what it played from its race.json
    and resumes its contestants, so running it again is reading it back, or completing it."""
    with holding(run_dir) as run:
        same = load_config_or_none(run_dir) == config
        if (run_dir / RACE).exists() and not same:
            raise SystemExit(refused.format(run_dir=run_dir))
        if not same:
            start_afresh(run)
        return run_race(config, run_dir)


def load_config_or_none(run_dir: Path) -> Config | None:
    """The config a run folder holds, or None where it has none or one this treevo cannot read."""
    try:
        return load_config(run_dir / "config.toml")
    except ValueError:
        return None


def held_out(run_dir: Path, episodes: int, env_id: str | None = None) -> dict:
    """The run's best policy on `episodes` held-out episodes of `env_id` (None: the env it was trained
    on), cached in the run folder."""
    on = "" if env_id is None else "_" + env_id.replace("/", "_")
    cached = run_dir / f"{HELD_OUT_CACHE}{episodes}{on}.json"
    if cached.exists():
        return json.loads(cached.read_text())
    report = evaluate_policy(Policy.load(run_dir / "policies" / "best.json"), env_id, episodes=episodes, workers=0)
    atomic_write_text(cached, json.dumps(report.as_dict(), indent=1) + "\n")
    return report.as_dict()


def run_variant(config_path: str, overrides: list[str], seed: int, args: argparse.Namespace,
                run_dir: Path) -> dict:
    config = load_config(config_path, [*args.set, *overrides, f"seed={seed}",
                                       f"budget.evaluations={args.evaluations}", f"budget.seconds={args.seconds}"])
    refused = (f"compare.py: {{run_dir}} holds a finished run of another config than {config_path} with "
               f"{[*args.set, *overrides]}; remove it or choose another --out")
    if config.race.sizes:
        s = completed_race(run_dir, config, refused)
        stop_reason, generations, evaluations, env_steps, seconds, best = \
            s.stop_reason, s.generations, s.evaluations, s.env_steps, s.elapsed_s, s.best
    else:
        state = completed_run(run_dir, config, refused)
        stop_reason, generations, evaluations, env_steps, seconds, best = (state.stop_reason, state.generation,
            state.evaluations, state.env_steps, state.elapsed_s, state.overall.score)
    rows = read_metrics(run_dir)
    run = {"seed": seed, "reached": stop_reason == "target", "evaluations": evaluations,
           "env_steps": env_steps, "seconds": round(seconds, 1), "generations": generations,
           "nodes": rows[-1].get("nodes_after", rows[-1]["nodes"]),
           "growths": sum(1 for r in rows if r.get("grew")), "restarts": sum(1 for r in rows if r.get("restarted")),
           "best": best, "made_by": made_by(run_dir)}
    if args.held_out:
        run["held_out"] = held_out(run_dir, args.held_out, args.held_out_env)["mean"]
    return run


def made_by_line(runs: list[dict]) -> str:
    """Which treevo made the runs of a table (a re-run on other code plays other runs), counted."""
    counts = Counter(r.get("made_by") or "unrecorded" for r in runs)
    return "Runs made by " + "; ".join(f"{name} ({n} runs)" for name, n in counts.items()) + "."


def parse_variants(args: argparse.Namespace, parser: argparse.ArgumentParser) -> list[tuple[str, list[str]]]:
    variants = list(QUESTIONS[args.question]) if args.question else []
    variants += [(v[0], v[1:]) for v in args.variant]
    names = [name for name, _ in variants]
    if len(variants) < 2:
        parser.error("give a --question or at least two --variant NAME [OVERRIDE ...]")
    if len(set(names)) != len(names):
        parser.error(f"variant names must differ, got {names}")
    return variants


def report(args: argparse.Namespace, variants: list[tuple[str, list[str]]], runs: list[dict]) -> str:
    names = [name for name, _ in variants]
    seeds = args.seeds
    contiguous = seeds == list(range(seeds[0], seeds[0] + len(seeds)))
    lines = [f"# {args.question or ' vs '.join(names)}: `{args.config}`", "",
             f"{platform.node()} ({platform.machine()}), {time.strftime('%Y-%m-%d')}; {len(seeds)} seeds "
             f"{f'{seeds[0]}-{seeds[-1]}' if contiguous else seeds}; cap {args.evaluations:,} evaluations per run; target and "
             f"confirmation as in the config; overrides for all: {args.set or 'none'}.", "",
             "| variant | overrides | reached target | evaluations to target: median [q1, q3] | env steps to target "
             "| wall s to target |" + (" held-out mean: median [min] |" if args.held_out else ""),
             "|---|---|---|---|---|---|" + ("---|" if args.held_out else "")]
    for name, overrides in variants:
        mine = [r for r in runs if r["variant"] == name]
        done = [r for r in mine if r["reached"]]
        line = (f"| {name} | {' '.join(overrides) or '-'} | {len(done)}/{len(mine)} | "
                f"{spread([r['evaluations'] for r in done])} | {spread([r['env_steps'] for r in done])} | "
                f"{spread([r['seconds'] for r in done])} |")
        if args.held_out:
            scores = [r["held_out"] for r in mine]
            line += f" {statistics.median(scores):.1f} [{min(scores):.1f}] |"
        lines.append(line)
    lines += ["", f"Paired with the baseline ({names[0]}), a run that never reached the target counted as "
                  "infinitely slow:", "",
              "| ratio | median per-seed ratio [bootstrap 95 %] | seeds | ratio of median evaluations |",
              "|---|---|---|---|"]
    lines += [paired(runs, name, names[0]) for name in names[1:]]
    lines += ["", "| seed | variant | reached | evaluations | env steps | seconds | nodes | growths | restarts |"
              + (" held-out |" if args.held_out else ""),
              "|---|---|---|---|---|---|---|---|---|" + ("---|" if args.held_out else "")]
    lines += [f"| {r['seed']} | {r['variant']} | {'yes' if r['reached'] else 'no'} | {r['evaluations']:,} | "
              f"{r['env_steps']:,} | {r['seconds']:.0f} | {r['nodes']} | {r['growths']} | {r['restarts']} |"
              + (f" {r['held_out']:.1f} |" if args.held_out else "") for r in runs]
    lines += ["", "Same seed = same initial weights and episode seeds; medians of evaluations, steps and "
                  "seconds are over the runs that reached the target.", "", made_by_line(runs)]
    return "\n".join(lines) + "\n"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--config", default="configs/lunar_lander.toml")
    parser.add_argument("--question", choices=sorted(QUESTIONS), help="a preset list of variants")
    parser.add_argument("--variant", nargs="+", action="append", default=[], metavar=("NAME", "OVERRIDE"),
                        help="a variant: its name, then its config overrides (the first variant is the baseline)")
    parser.add_argument("--seeds", type=int, nargs="+", default=[0, 1, 2, 3, 4])
    parser.add_argument("--evaluations", type=int, default=10_000, help="evaluation cap per run")
    parser.add_argument("--seconds", type=float, default=1800.0, help="wall-time safety cap per run")
    parser.add_argument("--held-out", type=int, default=0, metavar="N",
                        help="play each run's final policy on N held-out episodes")
    parser.add_argument("--held-out-env", metavar="ENV", help="of this env (e.g. Gymnasium's twin of a treevo/ "
                        "env, where claims are made); default: the env trained on")
    parser.add_argument("--set", action="append", default=[], help="config overrides for every variant")
    parser.add_argument("--out", required=True, help="OUT.md, OUT.json and OUT/runs/VARIANT-seedS")
    args = parser.parse_args()
    variants = parse_variants(args, parser)
    if args.question in ("warm-vs-reset", "fixed-vs-growing") and load_config(args.config, args.set).growth.strategy == "none":
        parser.error(f'--question {args.question} compares growth, but {args.config} does not grow '
                     '(growth.strategy = "none"): add --set growth.strategy=random')

    out = Path(args.out)
    runs: list[dict] = []
    for seed in args.seeds:
        for name, overrides in variants:
            run = {"variant": name, **run_variant(args.config, overrides, seed, args, out / "runs" / f"{name}-seed{seed}")}
            runs.append(run)
            print(f"seed {seed} {name}: {'reached' if run['reached'] else 'NOT reached'} after "
                  f"{run['evaluations']:,} evaluations, {run['env_steps']:,} steps, {run['seconds']:.0f} s, "
                  f"{run['nodes']} nodes" + (f", held-out {run['held_out']:.1f}" if args.held_out else ""), flush=True)
    text = report(args, variants, runs)
    atomic_write_text(out.parent / f"{out.name}.md", text)  # not with_suffix: "sf0.75" is a name
    atomic_write_text(out.parent / f"{out.name}.json", json.dumps(
        {"config": args.config, "variants": dict(variants), "overrides": args.set, "runs": runs}, indent=1) + "\n")
    print(text)


if __name__ == "__main__":
    main()
