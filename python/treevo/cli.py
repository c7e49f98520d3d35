"""The `treevo` command line: train, eval, plot, show, export, simplify, distill, prune, refine, config."""

from __future__ import annotations

import argparse
import importlib
import inspect
import json
import os
import signal
import sys
from collections.abc import Callable
from pathlib import Path

from .config import Config, ConfigError, dump_config, load_config, reference_markdown
from .runner import EvaluationError

EXIT_USAGE = 2
EXIT_FAILURE = 1  # the input was fine, but the work failed (an episode that raises)


def _prepare_out(run_dir: Path, overwrite: bool) -> None:
    """Refuse a folder that holds a run (training into it would append to its
    metrics and replace its policies), unless asked to clear it first."""
    from .rundir import CHECKPOINT, RunDir

    run = RunDir(run_dir)
    found = run.holds_run()
    if found and not overwrite:
        resume = (f"continue it with --resume {run_dir}, or" if CHECKPOINT in found
                  else "it stopped before its first checkpoint, so there is nothing to resume;")  # --resume would fail
        raise ValueError(f"{run_dir}: --out expected a new or empty run folder, got one that holds a run "
                         f"({', '.join(found)}); {resume} pass --overwrite to replace it")
    if found:
        run.clear()


def _train(args: argparse.Namespace) -> int:
    from .progress import Progress
    from .rundir import CONFIG, RunDir, new_run_dir
    from .train import train

    if args.overwrite and (args.resume or not args.out):
        raise ValueError("--overwrite: expected with --out DIR (a new run into an existing folder), "
                         + ("got --resume" if args.resume else "got no --out"))
    if args.resume:
        run_dir, created = Path(args.resume), False
        config_path = run_dir / CONFIG
        if not config_path.exists():
            raise ValueError(f"{run_dir}: not a run folder (no {CONFIG})")
        config = load_config(config_path, args.set)
    else:
        if args.config is None:
            raise ValueError("train needs a CONFIG file, or --resume RUN_DIR")
        overrides = list(args.set) + ([f"seed={args.seed}"] if args.seed is not None else [])
        config = load_config(args.config, overrides)
        run_dir = Path(args.out) if args.out else new_run_dir("runs", config.name)
        created = not args.out or not run_dir.exists()
        run_dir.mkdir(parents=True, exist_ok=True)
    progress = Progress(quiet=args.quiet)
    try:
        with RunDir(run_dir).locked():  # before looking inside: two runs must not both find it empty
            if args.out:
                _prepare_out(run_dir, args.overwrite)
            progress.note(f"run folder: {run_dir}")
            if config.race.sizes:  # a race of tree sizes: resumes by itself, from its race.json
                from .race import run_race

                summary = run_race(config, run_dir, progress)
            else:
                summary = train(config, run_dir, resume=bool(args.resume), progress=progress)
    except BaseException:
        if created and not any(run_dir.iterdir()):
            run_dir.rmdir()  # a run that failed before writing anything leaves no folder it made behind
        raise
    print(f"{summary.run_dir}: stopped on {summary.stop_reason} after {summary.generations} generations, "
          f"{summary.evaluations} evaluations, {summary.env_steps:,} env steps, {summary.elapsed_s:.0f} s; "
          f"best fitness {summary.best:.2f} with {summary.nodes} nodes")
    return 0


def _eval(args: argparse.Namespace) -> int:
    from . import _core
    from .atomic import check_writable
    from .held_out import evaluate_policy, record_gif

    # Checked here, as one line, rather than deep in the evaluation.
    if not 1 <= args.episodes <= 2**31 - 1:
        raise ValueError(f"--episodes: expected an integer in [1, {2**31 - 1}], got {args.episodes}")
    max_seed = 2**64 - 1 - _core.HELD_OUT_SEED_BASE - args.episodes  # held-out seeds 2^31 + seed + i fit 64 bits
    if not 0 <= args.seed <= max_seed:
        raise ValueError(f"--seed: expected an integer in [0, {max_seed}] (for {args.episodes} episodes), "
                         f"got {args.seed}")
    policy = _fitting(args.policy, args.env)
    if args.gif_steps is not None and args.gif_steps < 1:
        raise ValueError(f"--gif-steps: expected a positive number of steps, got {args.gif_steps}")
    if args.gif_steps is not None and not args.gif:
        raise ValueError("--gif-steps: records a GIF's steps; give --gif FILE too")
    if args.gif:
        check_writable(args.gif)  # now, not after all the episodes
    try:
        report = evaluate_policy(policy, args.env, args.episodes, args.seed, workers=args.workers)
    except (ValueError, EvaluationError) as e:  # an episode that fails, say: name the policy's file
        raise type(e)(f"{args.policy}: {e}") from None
    print(json.dumps(report.as_dict()) if args.json else report.text(), flush=True)  # the score, whatever the GIF
    if args.gif:
        record_gif(policy, report.env_id, args.seed, args.gif, limit=args.gif_steps)
    return 0


def _plot(args: argparse.Namespace) -> int:
    from .plots import plot_run
    from .rundir import TREE_PNG, RunDir

    run = RunDir(args.run)
    out = Path(args.out) if args.out else run.plots
    for path in plot_run(args.run, out):
        print(path)
    if run.best_policy.exists():  # the run's best policy, drawn
        from .picture import draw_png
        from .policy import Policy

        policy = Policy.load(run.best_policy)
        try:
            print(draw_png(policy.tree, out / TREE_PNG, _names(policy), **_action_labels(policy)))
        except ValueError as e:  # the plots are written; say why the picture is not
            print(f"treevo plot: no tree.png: {e}", file=sys.stderr)
    return 0


def _names(policy) -> list[str] | None:
    """The env's observation names for the policy's inputs, if treevo knows them."""
    from .envs import OBSERVATION_NAMES

    names = OBSERVATION_NAMES.get(policy.env_id or "")
    return names if names is not None and len(names) == policy.tree.inputs else None


def _action_labels(policy, raw: bool = False) -> dict:
    """What prints a constant leaf of a discrete policy as the action it chooses: named if treevo
    knows the env's actions (and not `raw`), else "action k"."""
    from .envs import ACTION_NAMES

    return {"actions": policy.action_space, "action_names": None if raw else ACTION_NAMES.get(policy.env_id or "")}


def _show(args: argparse.Namespace) -> int:
    from .policy import Policy

    policy = Policy.load(args.policy)
    tree = policy.tree
    names = None if args.raw_names else _names(policy)
    labels = _action_labels(policy, raw=args.raw_names)
    if args.dot:
        print(tree.to_dot(names=names, precision=args.precision, **labels), end="")
        return 0
    if args.png:
        from .picture import draw_png

        print(draw_png(tree, args.png, names, args.precision, **labels))
        return 0
    print(_rules_text(args.policy, policy, args.precision, args.raw_names), end="")
    return 0


def _rules_text(path: str, policy, precision: int = 3, raw_names: bool = False) -> str:
    """What `treevo show POLICY` prints: a line of counts, then the rules."""
    import numpy as np

    tree, space = policy.tree, policy.action_space
    names = None if raw_names else _names(policy)
    weights = tree.get_weights()
    return (f"{path}: {policy.env_id or 'no env'}, {tree.num_nodes} nodes, depth {tree.depth}, "
            f"{tree.num_weights} weights ({np.count_nonzero(weights)} nonzero, "
            f"{np.count_nonzero(weights[tree.input_terms()])} input terms); {space.type} actions"
            + (f" (argmax of {space.n} outputs)" if space.type == "discrete" else " (outputs in [0, 1] rescaled)")
            + "\n" + tree.rules(names=names, precision=precision, **_action_labels(policy, raw=raw_names)))


def _export(args: argparse.Namespace) -> int:
    from .atomic import atomic_write_text
    from .export import check_name, export, header_comment
    from .policy import Policy

    if args.to == "python" and (args.name is not None or args.precision != "double"):
        raise ValueError(f"{'--name' if args.name is not None else '--float'}: expected with --to c "
                         "(a Python module is named by its file and computes in double)")
    if args.overwrite and not args.out:
        raise ValueError("--overwrite: expected with --out FILE, got no --out")
    name = check_name("treevo_policy" if args.name is None else args.name)
    out = _free_out(args, Path(args.out)) if args.out else None
    policy = Policy.load(args.policy)
    source = export(policy, args.to, name=name, precision=args.precision,
                    comment=header_comment(args.policy, policy, _rules_text(args.policy, policy)))
    if out is None:
        print(source, end="")
        return 0
    atomic_write_text(out, source)
    print(f"{out}: {'a C99 header' if args.to == 'c' else 'a Python module'} of {len(source.encode()):,} bytes "
          f"({args.precision}) acting as {args.policy}", file=sys.stderr)
    return 0


def _fitting(path: str | Path, env_id: str | None, role: str = "policy"):
    """The policy file at `path`, checked against the env it is to play; a misfit is an error naming the file."""
    from .envs import env_id_for
    from .policy import Policy

    policy = Policy.load(path)
    try:
        env_id_for(policy, env_id, role)
    except ValueError as e:
        raise ValueError(f"{path}: {e}") from None
    return policy


def _free_out(args: argparse.Namespace, default: Path) -> Path:
    """Where a command that writes one policy writes it: --out, else `default`; refused if it exists."""
    out = Path(args.out) if args.out else default
    if out.exists() and not args.overwrite:
        raise ValueError(f"--out: {out} exists; pass --overwrite to replace it")
    return out


def _progress(args: argparse.Namespace) -> Callable[[str], None]:
    return (lambda _: None) if args.quiet else (lambda line: print(line, file=sys.stderr))


def _written(result, out: Path) -> int:
    """Saves a simplify, distill, refine or prune result's policy (atomically) and says what it is."""
    result.policy.save(out)
    print(f"{out}: {result.text()}")
    return 0


def _tool(args: argparse.Namespace) -> int:
    """simplify, distill, refine, prune: the policy read and checked against the env, the library function
    called with the options of its parameters' names, and its result written to --out (`args.suffix`)."""
    run = getattr(importlib.import_module(f".{args.command}", __package__), args.command)
    role = "teacher" if args.command == "distill" else "policy"
    source = Path(getattr(args, role))
    out = _free_out(args, source.with_name(f"{source.stem}-{args.suffix.format(**vars(args))}.json"))
    options = {k: v for k, v in vars(args).items() if k in inspect.signature(run).parameters}
    options.update({role: _fitting(source, args.env, role), "env_id": args.env, "note": _progress(args)})
    if args.command == "refine":  # a teacher of its own, and a long search loses nothing on a crash
        options.update(teacher=args.teacher and _fitting(args.teacher, args.env, "teacher"),
                       on_round=lambda policy: policy.save(out))
    return _written(run(**options), out)


def _config(args: argparse.Namespace) -> int:
    if args.schema:
        print(json.dumps(Config.model_json_schema(), indent=2))
    elif args.reference:
        print(reference_markdown(), end="")
    elif args.config is None:
        raise ValueError("config: expected a config file (or --schema, --reference)")
    else:
        print(dump_config(load_config(args.config, args.set)), end="")
    return 0


def _policy_writer_args(p: argparse.ArgumentParser, out_help: str) -> None:
    """The options of a command that plays training-range episodes and writes one policy."""
    p.add_argument("--seed", type=int, default=0, help="draws the episode seeds (below 2^31, never held-out)")
    p.add_argument("--out", help=out_help)
    p.add_argument("--overwrite", action="store_true", help="replace --out if it exists")
    p.add_argument("--quiet", action="store_true", help="no progress output")


def _as_flags(error: Exception, parser: argparse.ArgumentParser | None) -> str:
    """A library function's ValueError names its parameters first ("rounds: expected ...",
    "teacher and rollout: ..."); on the command line they are the flags whose dest they are."""
    flags = {a.dest: a.option_strings[-1] for a in parser._actions if a.option_strings} if parser else {}
    head, colon, rest = str(error).partition(": ")
    if isinstance(error, ConfigError) or not colon or not all(name in flags for name in head.split(" and ")):
        return str(error)
    return " and ".join(flags[name] for name in head.split(" and ")) + colon + rest


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="treevo", description="Grow readable binary-tree policies by evolution.")
    sub = parser.add_subparsers(dest="command", required=True)

    p = sub.add_parser("train", help="train a tree on an environment")
    p.add_argument("config", nargs="?", help="experiment TOML (see configs/)")
    p.add_argument("--out", help="run folder (default runs/<name>-<time>)")
    p.add_argument("--set", action="append", default=[], metavar="SECTION.KEY=VALUE", help="override a config key")
    p.add_argument("--seed", type=int, help="same as --set seed=N")
    p.add_argument("--resume", metavar="RUN_DIR", help="continue a run from its last checkpoint")
    p.add_argument("--overwrite", action="store_true",
                   help="with --out: replace the run already in that folder (its files are deleted first)")
    p.add_argument("--quiet", action="store_true", help="no progress output")
    p.set_defaults(func=_train)

    p = sub.add_parser("eval", help="evaluate a saved policy on held-out episode seeds")
    p.add_argument("policy")
    p.add_argument("--env", help="environment id (default: the policy's)")
    p.add_argument("--episodes", type=int, default=100)
    p.add_argument("--seed", type=int, default=0, help="first held-out seed offset")
    p.add_argument("--gif", help="record the first episode to this GIF file")
    p.add_argument("--gif-steps", type=int, metavar="N",
                   help="record only the episode's first N steps (default: all of it; a long episode is a large GIF)")
    p.add_argument("--workers", type=int, default=1, help="processes for the episodes (1: this one; 0: one per core)")
    p.add_argument("--json", action="store_true", help="machine-readable output")
    p.set_defaults(func=_eval)

    p = sub.add_parser("plot", help="write a run's plots (PNG)")
    p.add_argument("run")
    p.add_argument("--out", help="folder for the PNGs (default RUN/plots)")
    p.set_defaults(func=_plot)

    p = sub.add_parser("show", help="print a policy's rules (or Graphviz DOT, or a PNG picture)")
    p.add_argument("policy")
    p.add_argument("--dot", action="store_true")
    p.add_argument("--png", metavar="FILE", help="draw the tree into this PNG (needs Graphviz's dot)")
    p.add_argument("--precision", type=int, default=3)
    p.add_argument("--raw-names", action="store_true",
                   help="x0, x1, ... and action k instead of the env's observation and action names")
    p.set_defaults(func=_show)

    p = sub.add_parser("export", help="write a policy as a dependency-free C99 header or a plain Python module")
    p.add_argument("policy")
    p.add_argument("--to", choices=["c", "python"], required=True, help="the language")
    p.add_argument("--name", help="prefix of the C header's names: NAME_act, NAME_OBSERVATION_DIM (upper case), "
                                  "... (default treevo_policy)")
    precision = p.add_mutually_exclusive_group()
    precision.add_argument("--double", dest="precision", action="store_const", const="double", default="double",
                           help="C in double: the same actions as Policy.act, bit for bit (default)")
    precision.add_argument("--float", dest="precision", action="store_const", const="float",
                           help="C in float (for FPUs without double; see docs/cli.md for how far it may differ)")
    p.add_argument("-o", "--out", help="the file to write (default: standard output)")
    p.add_argument("--overwrite", action="store_true", help="replace --out if it exists")
    p.set_defaults(func=_export, parser=p)

    p = sub.add_parser("simplify", help="remove a policy's terms while its score stays within a tolerance")
    p.add_argument("policy")
    p.add_argument("--env", help="environment id (default: the policy's)")
    p.add_argument("--episodes", type=int, default=10, help="episodes each candidate is scored on")
    p.add_argument("--tolerance", type=float, default=5.0, help="how far below the original score it may fall")
    p.add_argument("--refit", type=int, default=0, metavar="GENERATIONS", dest="refit_generations",
                   help="CMA-ES generations re-fitting the weights left (0: none)")
    p.add_argument("--keep-biases", action="store_true", help="remove only weights that multiply an input")
    p.add_argument("--substitute", choices=["mean", "zero"], default="mean",
                   help="a removed input term becomes its input's mean over the policy's episodes, in the bias "
                        "(mean), or nothing (zero)")
    p.add_argument("--order", choices=["score", "effect"], default="score",
                   help="which terms go first: the cheapest single removal, scored (score), or the smallest "
                        "|weight| x std of its input, in batches (effect; for noisy episodes)")
    p.add_argument("--workers", type=int, default=0, help="processes (0: one per core)")
    _policy_writer_args(p, "the simplified policy (default POLICY-simplified.json)")
    p.set_defaults(func=_tool, parser=p, suffix="simplified")

    p = sub.add_parser("distill", help="fit an axis-split tree with constant leaves to a policy's actions (DAgger)")
    p.add_argument("teacher", help="the policy to imitate (discrete actions)")
    p.add_argument("--leaves", type=int, required=True, help="at most this many leaves")
    p.add_argument("--env", help="environment id (default: the teacher's)")
    p.add_argument("--rounds", type=int, default=10, help="DAgger rounds after the teacher's own")
    p.add_argument("--episodes", type=int, default=50, help="episodes played per round")
    p.add_argument("--workers", type=int, default=0, help="processes (0: one per core; 1: this one)")
    _policy_writer_args(p, "the tree's policy file (default TEACHER-axisN.json)")
    p.set_defaults(func=_tool, parser=p, suffix="axis{leaves}")

    p = sub.add_parser("refine", help="improve an axis tree's thresholds and leaf actions by a paired local search")
    p.add_argument("policy", help="a policy with axis splits or constant leaves (e.g. from treevo distill)")
    p.add_argument("--env", help="environment id (default: the policy's)")
    p.add_argument("--rounds", type=int, default=20, help="rounds of screen, verify, check")
    p.add_argument("--screen", type=int, default=10,
                   help="episodes every move is played on first, each round; the better half then plays twice as "
                        "many, down to --candidates")
    p.add_argument("--verify", type=int, default=100,
                   help="fresh episodes the best moves are played on, then as many for their combination")
    p.add_argument("--candidates", type=int, default=16, help="best screened moves that are verified")
    p.add_argument("--threshold-steps", type=float, nargs="+", default=[0.1, 0.3], metavar="STEP",
                   help="how far a threshold move goes, down and up, in stds of the split's feature")
    p.add_argument("--teacher", help="a policy (e.g. the one the tree was distilled from) whose actions propose "
                                     "splits of constant leaves as further moves")
    p.add_argument("--rollout-splits", action="store_true", dest="rollout",
                   help="split moves without a teacher: a state's label is the action after which its episode "
                        "returns most, the tree playing the rest (tried by replaying the episode)")
    p.add_argument("--teacher-episodes", type=int, default=100,
                   help="episodes the tree plays each round for the labels (with --teacher or --rollout-splits) "
                        "and for --feature-moves' thresholds")
    p.add_argument("--split-focus", type=float, default=0.25,
                   help="the share of those episodes, the worst by return, whose states propose splits")
    p.add_argument("--split-features", type=int, default=2,
                   help="best features per leaf whose splits are moves (with --teacher or --rollout-splits)")
    p.add_argument("--split-window", type=int, default=0,
                   help="only the last this many states of each of those episodes propose splits (0: all of them)")
    p.add_argument("--feature-moves", action="store_true",
                   help="moves that make an axis split test another feature, at the threshold that routes most of "
                        "the split's states as before")
    p.add_argument("--workers", type=int, default=0, help="processes (0: one per core)")
    _policy_writer_args(p, "the refined policy (default POLICY-refined.json), written after every round that "
                           "changes it")
    p.set_defaults(func=_tool, parser=p, suffix="refined")

    p = sub.add_parser("prune", help="remove the branches of a tree that its own episodes never reach")
    p.add_argument("policy", help="a policy file")
    p.add_argument("--env", help="environment id (default: the policy's)")
    p.add_argument("--episodes", type=int, default=300,
                   help="episodes whose states decide what is reached (on them the pruned tree acts the same)")
    p.add_argument("--tolerance", type=float, default=0.0,
                   help="collapse axis splits too, the cheapest first, while the score on those episodes stays "
                        "within this of the given tree's")
    p.add_argument("--workers", type=int, default=0, help="processes for --tolerance (0: one per core)")
    _policy_writer_args(p, "the pruned policy (default POLICY-pruned.json)")
    p.set_defaults(func=_tool, parser=p, suffix="pruned")

    p = sub.add_parser("config", help="print a config as resolved (defaults and overrides applied)")
    p.add_argument("config", nargs="?")
    p.add_argument("--schema", action="store_true", help="print the JSON schema of every config instead")
    p.add_argument("--reference", action="store_true", help="print docs/config.md, the key reference, instead")
    p.add_argument("--set", action="append", default=[], metavar="SECTION.KEY=VALUE")
    p.set_defaults(func=_config)
    return parser


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    try:
        return args.func(args)
    except BrokenPipeError:  # `treevo show ... | head -1`: the reader has all it wants; quiet, as Unix tools are
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())  # no second error flushing stdout at exit
        return 128 + signal.SIGPIPE
    except (ConfigError, ValueError, OSError) as e:
        print(f"treevo {args.command}: error: {_as_flags(e, getattr(args, 'parser', None))}", file=sys.stderr)
        return EXIT_USAGE
    except EvaluationError as e:
        print(f"treevo {args.command}: error: {e}", file=sys.stderr)
        return EXIT_FAILURE
    except KeyboardInterrupt as e:
        signum = getattr(e, "signum", signal.SIGINT)  # train.Stopped names its signal
        try:  # after a SIGHUP the terminal may be gone
            print(f"\ntreevo {args.command}: " + ("interrupted" if signum == signal.SIGINT
                                                  else f"stopped by {signal.Signals(signum).name}"), file=sys.stderr)
        except OSError:
            pass
        return 128 + signum


if __name__ == "__main__":
    sys.exit(main())
