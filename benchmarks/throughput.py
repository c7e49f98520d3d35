"""Env steps per second: the bare simulator beside treevo's evaluation backends, and the CMA-ES share.

    python benchmarks/throughput.py [--envs CASE ...] [--repeats 5] [--nodes 7] [--workers 2] [--no-ray]

For each case (LunarLander-v3, BipedalWalker-v3, CartPole-v1 with its config's
leaf, popsize, episodes and max_steps, and "CartPole-v1 late", a population
that balances) one generation is timed, repeatedly, in these modes:

  (a)  raw: the same episodes on `env.unwrapped.step` in a plain loop, with
       actions recorded beforehand;
  (a2) raw in --workers processes at once: the machine's own parallel ceiling;
  (b)  serial: SerialEvaluator;
  (c)  process: ProcessEvaluator, a ProcessPoolExecutor with persistent workers;
  (d)  ray: RayEvaluator on a local Ray (with Ray running, against (a) again).

The modes are interleaved within each repeat so that load changes hit them
alike. Printed: medians of steps/s and of the per-repeat ratios, then what
acting adds to a step and the share of a generation spent in CMA-ES ask/tell.
benchmarks/README.md explains the modes and holds the results.
"""

from __future__ import annotations

import argparse
import multiprocessing as mp
import os
import platform
import statistics
import sys
import time
import timeit
from dataclasses import dataclass
from multiprocessing.connection import Connection
from pathlib import Path

import cma
import numpy as np
from threadpoolctl import threadpool_limits

import treevo
from treevo.config import load_config
from treevo.envs import episode_limit, make_env, reset_episode
from treevo.seeds import generation_seeds
from treevo.evaluation import Evaluator, ProcessEvaluator, SerialEvaluator
from treevo.runner import Episodes, EpisodeSettings
from treevo.optimizers import _cma_options, make_optimizer

CONFIGS = Path(__file__).resolve().parent.parent / "configs"
# name -> (env id, config, population). "random": uniform random weights, as
# early in a run. "late": around a policy that balances, as late in a run,
# where CartPole's episodes last 500 steps instead of tens.
CASES = {"LunarLander-v3": ("LunarLander-v3", "lunar_lander.toml", "random"),
         "BipedalWalker-v3": ("BipedalWalker-v3", "bipedal_walker.toml", "random"),
         "CartPole-v1": ("CartPole-v1", "cartpole.toml", "random"),
         "CartPole-v1 late": ("CartPole-v1", "cartpole.toml", "late")}
LATE_SPREAD = 0.05  # the late population's spread around the balancing weights
SIZES = (1, 3, 5, 7, 9, 11, 13, 15)


@dataclass
class Case:
    """One environment's benchmark population, and the actions its policies take."""

    name: str  # a key of CASES
    env_id: str
    env: object  # the env the actions were recorded on; (a) replays them on it
    settings: EpisodeSettings
    tree: treevo.Tree
    population: np.ndarray
    seeds: list[int]
    popsize: int
    actions: list[list[list]]  # [individual][seed] -> the episode's actions
    returns: list[list[float]]
    steps: int  # env steps in one generation


def grown_tree(inputs: int, outputs: int, leaf: str, split: str, nodes: int) -> treevo.Tree:
    tree = treevo.Tree(inputs, outputs, leaf=leaf, split=split, seed=0)
    growth = 0
    while tree.num_nodes < nodes:
        tree.add_node(growth)
        growth += 1
    return tree


def record(env, policy: treevo.Policy, seed: int, max_steps: int) -> tuple[list, float]:
    """The actions of one episode, as run_episode plays it (untimed)."""
    core = env.unwrapped
    obs = reset_episode(env, seed)
    actions, ret = [], 0.0
    for _ in range(max_steps):
        action = policy.act(obs)
        actions.append(action)
        obs, reward, terminated, truncated, _ = core.step(action)
        ret += reward
        if terminated or truncated:
            break
    return actions, ret


def balancing_weights(env, policy: treevo.Policy, seeds: list[int], max_steps: int) -> np.ndarray:
    """Random search (the thesis' RWG) for weights that last `max_steps` on every seed."""
    rng = np.random.default_rng(2)
    for _ in range(100_000):
        weights = rng.uniform(-1, 1, policy.tree.num_weights)
        policy.tree.set_weights(weights)
        if all(len(record(env, policy, s, max_steps)[0]) == max_steps for s in seeds):
            return weights
    sys.exit(f"{env.spec.id}: no balancing weights in 100 000 random draws")


def make_case(name: str, nodes: int, episodes: int | None, popsize: int | None) -> Case:
    env_id, config_file, kind = CASES[name]
    config = load_config(CONFIGS / config_file)
    env = make_env(env_id)
    space = env.action_space
    outputs = int(space.n) if hasattr(space, "n") else int(np.prod(space.shape))
    tree = grown_tree(int(np.prod(env.observation_space.shape)), outputs, config.tree.leaf, config.tree.split, nodes)
    popsize = popsize or config.optimizer.popsize
    seeds = generation_seeds(0, 0, episodes or config.env.episodes)
    settings = EpisodeSettings(env_id, config.env.max_steps)
    max_steps = episode_limit(env, config.env.max_steps)
    policy = treevo.Policy(tree, space)
    rng = np.random.default_rng(1)
    if kind == "late":
        center = balancing_weights(env, policy, seeds, max_steps)
        population = center + LATE_SPREAD * rng.standard_normal((popsize, tree.num_weights))
    else:
        population = rng.uniform(-1, 1, (popsize, tree.num_weights))
    actions, returns = [], []
    for weights in population:
        tree.set_weights(weights)
        episodes_ = [record(env, policy, s, max_steps) for s in seeds]
        actions.append([a for a, _ in episodes_])
        returns.append([r for _, r in episodes_])
    steps = sum(len(a) for per_seed in actions for a in per_seed)
    return Case(name, env_id, env, settings, tree, population, seeds, config.optimizer.popsize, actions, returns,
                steps)


def raw_generation(case: Case) -> int:
    """(a): the same episodes with the env alone; returns the env steps taken.

    Gymnasium's own reset, not reset_episode: its fresh Box2D world for
    BipedalWalker is treevo's cost, so it belongs in (b)-(d) only. (Without it
    the walker's episodes may drift from the recorded ones, hence the steps
    are counted, not assumed.)
    """
    core = case.env.unwrapped
    reset, step = core.reset, core.step
    steps = 0
    for per_seed in case.actions:
        for seed, actions in zip(case.seeds, per_seed):
            reset(seed=seed)
            ret = 0.0
            for action in actions:
                _, reward, terminated, truncated, _ = step(action)
                steps += 1
                ret += reward
                if terminated or truncated:
                    break
    return steps


def _parallel_raw_main(conn: Connection, name: str, nodes: int, episodes: int | None, popsize: int | None) -> None:
    case = make_case(name, nodes, episodes, popsize)  # the same population: make_case is deterministic
    conn.send(case.steps)
    while (min_seconds := conn.recv()) is not None:
        conn.send(timed(lambda: raw_generation(case), min_seconds)[0])


class ParallelRaw:
    """(a2): (a) in several processes at once, each on its own copy of the case."""

    def __init__(self, case: Case, args: argparse.Namespace) -> None:
        context = mp.get_context("spawn")
        self._conns, self._processes = [], []
        for _ in range(args.workers):
            conn, child = context.Pipe()
            process = context.Process(target=_parallel_raw_main, daemon=True,
                                      args=(child, case.name, args.nodes, args.episodes, args.popsize))
            process.start()
            self._conns.append(conn)
            self._processes.append(process)
        if any(conn.recv() != case.steps for conn in self._conns):
            sys.exit(f"{case.name}: the parallel raw processes recorded other episodes")

    def timed(self, min_seconds: float) -> tuple[float, float]:
        """Total steps per second of all the processes, started together."""
        for conn in self._conns:
            conn.send(min_seconds)
        return sum(conn.recv() for conn in self._conns), float("nan")

    def close(self) -> None:
        for conn, process in zip(self._conns, self._processes):
            conn.send(None)
            process.join(timeout=10)


def timed(generation, min_seconds: float) -> tuple[float, float]:
    """(steps per second, seconds per generation), repeating the generation for min_seconds."""
    steps, runs = 0, 0
    start = time.perf_counter()
    while True:
        steps += generation()
        runs += 1
        elapsed = time.perf_counter() - start
        if elapsed >= min_seconds:
            return steps / elapsed, elapsed / runs


def check_same_episodes(case: Case, episodes: Episodes) -> None:
    """The replayed table and the evaluators must simulate the same episodes."""
    if episodes.steps != case.steps or not np.array_equal(episodes.returns, np.array(case.returns)):
        sys.exit(f"{case.name}: the evaluator's episodes differ from the recorded ones")


def repeated(runs: dict, repeats: int) -> dict[str, list[float]]:
    """steps/s and s/generation ("MODE_s") per mode, one entry per repeat, the modes interleaved."""
    out: dict[str, list[float]] = {}
    for _ in range(repeats):
        for mode, run in runs.items():
            rate, per_generation = run()
            out.setdefault(mode, []).append(rate)
            out.setdefault(mode + "_s", []).append(per_generation)
    return out


def evaluator_run(case: Case, ev: Evaluator, min_seconds: float):
    ev.set_tree(case.tree)
    check_same_episodes(case, ev.evaluate(case.population, case.seeds))  # also warms up the workers
    return lambda: timed(lambda: ev.evaluate(case.population, case.seeds).steps, min_seconds)


def raw_run(case: Case, min_seconds: float):
    return lambda: timed(lambda: raw_generation(case), min_seconds)


def measure(case: Case, args: argparse.Namespace) -> dict[str, list[float]]:
    """(a), (a2), (b), (c) for one env, with Ray not running: its idle processes take
    CPU (about 0.08 of a core here), which would slow the two-process modes most."""
    evaluators: dict[str, Evaluator] = {}
    parallel_raw = ParallelRaw(case, args)
    try:
        evaluators["serial"] = SerialEvaluator(case.settings)
        evaluators["process"] = ProcessEvaluator(case.settings, args.workers)
        runs = {"raw": raw_run(case, args.min_seconds), "raw2": lambda: parallel_raw.timed(args.min_seconds)}
        runs.update({mode: evaluator_run(case, ev, args.min_seconds) for mode, ev in evaluators.items()})
        out = repeated(runs, args.repeats)
        out["acting_us"] = list(acting_us(case))
        return out
    finally:
        for ev in evaluators.values():
            ev.close()
        parallel_raw.close()


def measure_ray(case: Case, args: argparse.Namespace) -> dict[str, list[float]]:
    """(d) for one env, interleaved with (a) measured again while Ray runs ("raw_ray"): d/a is
    their ratio, so Ray's own idle CPU is charged to Ray alone."""
    from treevo.ray_backend import RayEvaluator

    ev = RayEvaluator(case.settings, args.workers)
    try:
        return repeated({"raw_ray": raw_run(case, args.min_seconds), "ray": evaluator_run(case, ev, args.min_seconds)},
                        args.repeats)
    finally:
        ev.close()


def acting_us(case: Case, calls: int = 20_000, repeats: int = 5) -> tuple[float, float]:
    """Microseconds per Policy.act and per call of Policy.actor (the episode loop's) on
    the benchmark tree and a real observation (medians of `repeats` timings)."""
    policy = treevo.Policy(case.tree, case.env.action_space)
    case.tree.set_weights(case.population[0])
    obs = reset_episode(case.env, case.seeds[0])
    actor = policy.actor()
    return tuple(statistics.median(timeit.repeat(lambda f=f: f(obs), number=calls, repeat=repeats)) / calls * 1e6
                 for f in (policy.act, actor))


def print_acting_costs(cases: list[Case], results: dict[str, dict[str, list[float]]]) -> None:
    print("\nWhat acting adds to a step: Policy.act and Policy.actor (how run_episode's C++ loop acts) per call, against")
    print("the env's own step time in (a) (its steps per second inverted, resets included):")
    print(f"{'env':<17} | {'step us':>8} | {'act us':>7} {'share':>6} | {'actor us':>8} {'share':>6}")
    for case in cases:
        act_us, actor_us = results[case.name]["acting_us"]
        step_us = 1e6 / statistics.median(results[case.name]["raw"])
        print(f"{case.name:<17} | {step_us:>8.2f} | {act_us:>7.3f} {100 * act_us / step_us:>5.1f}% | "
              f"{actor_us:>8.3f} {100 * actor_us / step_us:>5.1f}%")


def cma_seconds(dim: int, popsize: int, generations: int, diagonal: bool = False) -> float:
    """Mean seconds of one ask + tell, over enough generations to include pycma's
    lazy eigendecompositions (it decomposes C only every few generations)."""
    rng = np.random.default_rng(0)
    x0 = rng.uniform(-1, 1, dim)
    if diagonal:  # pycma's separable CMA-ES with the options treevo uses
        es = cma.CMAEvolutionStrategy(x0, 0.3, {**_cma_options(popsize, np.random.default_rng(0)),
                                                "CMA_diagonal": True})
        ask, tell = es.ask, lambda X, f: es.tell(list(X), (-f).tolist())
    else:
        opt = make_optimizer("cma", x0, popsize=popsize, sigma0=0.3, x0_range=(-1.0, 1.0), seed=0)
        ask, tell = opt.ask, opt.tell
    target = rng.standard_normal(dim)
    start = time.perf_counter()
    for _ in range(generations):
        X = np.asarray(ask())
        tell(X, -((X - target) ** 2).sum(axis=1))  # cheap synthetic fitness: only ask/tell is timed
    return (time.perf_counter() - start) / generations


def weights_at(env_id: str, nodes: int) -> int:
    """Learnable weights of a full tree of `nodes` nodes with the config's leaves."""
    leaves, splits = (nodes + 1) // 2, (nodes - 1) // 2
    if env_id == "LunarLander-v3":  # perceptron leaves: 8 inputs -> 4 outputs = 36; splits 8 + 1
        return leaves * 36 + splits * 9
    return leaves * 4 + splits * 25  # BipedalWalker, constant leaves: 4 outputs; splits 24 + 1


def cma_timings(dims: list[int], popsize: int, generations: int) -> dict[int, tuple[float, float, float]]:
    """dim -> seconds per generation: full CMA-ES with numpy's default BLAS threads,
    the same on one BLAS thread (what treevo's training loop uses), and pycma's
    separable variant on one BLAS thread."""
    out = {}
    for n in dims:
        default = cma_seconds(n, popsize, generations)
        with threadpool_limits(limits=1, user_api="blas"):
            out[n] = (default, cma_seconds(n, popsize, generations),
                      cma_seconds(n, popsize, generations, diagonal=True))
    return out


def cma_share(cases: list[Case], results: dict[str, dict[str, list[float]]], args: argparse.Namespace) -> None:
    print(f"\nCMA-ES ask+tell per generation (mean over {args.cma_generations} generations) and its share of a "
          "generation's time.")
    print("Generation time: the median measured above for this population (random weights, short episodes:")
    print("an upper bound on the share for a run whose policies last longer). full = treevo's CMA-ES with")
    print("numpy's default BLAS threads, 1 thr = the same with one BLAS thread (what a training run uses),")
    print("sep = pycma's separable (diagonal) CMA-ES, one BLAS thread.")
    for case in cases:
        if case.env_id == "CartPole-v1":  # at most 115 weights and generations of milliseconds
            continue
        gen = {mode: statistics.median(results[case.name][mode + "_s"]) for mode in ("serial", "process")}
        dims = [weights_at(case.env_id, nodes) for nodes in SIZES]
        timings = cma_timings(dims, case.popsize, args.cma_generations)
        print(f"\n{case.env_id}: popsize {case.popsize}; generation {gen['serial'] * 1e3:.0f} ms serial, "
              f"{gen['process'] * 1e3:.0f} ms with {args.workers} process workers")
        columns = " ".join(f"{c:>8}" for c in ("full", "1 thr", "sep"))
        print(f"{'nodes':>5} {'weights':>7} | {columns} | " + " ".join(f"{c:>6}" for c in ("full", "1 thr", "sep")))
        print(f"{'':>13} | {'ms per generation':^26} | share of a {args.workers}-worker generation")
        for nodes, n in zip(SIZES, dims):
            times = timings[n]
            ms = " ".join(f"{t * 1e3:>8.2f}" for t in times)
            shares = " ".join(f"{100 * t / (t + gen['process']):>5.1f}%" for t in times)
            print(f"{nodes:>5} {n:>7} | {ms} | {shares}")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--envs", nargs="+", default=list(CASES), choices=list(CASES), metavar="CASE",
                        help=f"cases to measure, of {list(CASES)} (default: all)")
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--nodes", type=int, default=7, help="tree size of the population (odd)")
    parser.add_argument("--workers", type=int, default=2, help="workers for (c) and (d)")
    parser.add_argument("--popsize", type=int, default=None, help="individuals (default: the config's)")
    parser.add_argument("--episodes", type=int, default=None, help="episodes per individual (default: the config's)")
    parser.add_argument("--min-seconds", type=float, default=0.5, help="minimum duration of one measurement")
    parser.add_argument("--cma-generations", type=int, default=40)
    parser.add_argument("--no-ray", action="store_true", help="skip (d)")
    args = parser.parse_args()

    print(f"treevo, Python {platform.python_version()}, numpy {np.__version__}, cma {cma.__version__}, "
          f"{platform.machine()}, {os.cpu_count()} CPUs, load average {' '.join(f'{x:.2f}' for x in os.getloadavg())}")
    cases, results = [], {}
    try:
        for name in args.envs:
            started = time.perf_counter()
            case = make_case(name, args.nodes, args.episodes, args.popsize)
            cases.append(case)
            results[name] = measure(case, args)
            print(f"  {name}: {time.perf_counter() - started:.0f} s", file=sys.stderr, flush=True)
        if not args.no_ray:
            from treevo.ray_backend import init_ray

            ray_started = init_ray(args.workers)  # once for all envs: starting Ray takes seconds
            try:
                for case in cases:
                    started = time.perf_counter()
                    results[case.name].update(measure_ray(case, args))
                    print(f"  {case.name}, ray: {time.perf_counter() - started:.0f} s", file=sys.stderr, flush=True)
            finally:
                if ray_started:
                    import ray

                    ray.shutdown()
    finally:
        for case in cases:
            case.env.close()
    modes = ["raw", "raw2", "serial", "process"] + ([] if args.no_ray else ["ray", "raw_ray"])
    ratios = {"b/a": ("serial", "raw"), "c/a": ("process", "raw"), "d/a": ("ray", "raw_ray"), "a2/a": ("raw2", "raw"),
              "c/a2": ("process", "raw2")}
    ratios = {name: pair for name, pair in ratios.items() if pair[0] in modes}
    print(f"\nenv steps per second, medians of {args.repeats} repeats; tree of {args.nodes} nodes; "
          f"{args.workers} workers for process and ray, {args.workers} processes for raw2")
    header = (f"{'env':<17} {'pop x ep':>8} {'steps':>6} | " + " ".join(f"{m:>8}" for m in modes) + " | "
              + " ".join(f"{r:>5}" for r in ratios))
    print(header)
    print("-" * len(header))
    for case in cases:
        r = results[case.name]
        rates = " ".join(f"{statistics.median(r[m]):>8.0f}" for m in modes)
        shown = " ".join(f"{statistics.median(np.array(r[top]) / np.array(r[bottom])):>5.2f}"
                         for top, bottom in ratios.values())
        shape = f"{len(case.population)}x{len(case.seeds)}"
        print(f"{case.name:<17} {shape:>8} {case.steps:>6} | {rates} | {shown}")
    print("\na2/a is the most any pool of that many workers can reach here")
    print_acting_costs(cases, results)
    if any(c.env_id != "CartPole-v1" for c in cases):
        cma_share(cases, results, args)
    print(f"\nload average at the end: {' '.join(f'{x:.2f}' for x in os.getloadavg())}")


if __name__ == "__main__":
    main()
