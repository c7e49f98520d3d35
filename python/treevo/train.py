"""The Treeevolution loop: optimise a tree's weights, grow it on stagnation, log everything.

Every random choice derives from `config.seed`: the initial tree and x0, the
optimiser's generator, each generation's episode seeds and each growth.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from threadpoolctl import threadpool_limits

from ._core import Tree, native_rollouts
from .config import Config, ConfigError, dump_config
from .envs import episode_limit, generation_seeds, make_env, run_episode, shaping_for
from .evaluation import EpisodeSettings, Evaluator, NativeEvaluator, make_evaluator
from .optimizers import Optimizer, make_optimizer
from .policy import Policy
from .progress import Progress
from .rundir import RunDir

CHECKPOINT_EVERY = 10  # generations
_GROWTH_STREAM = 1  # keys of the seed streams derived from config.seed
_CONFIRM_STREAM = 2


@dataclass
class TrainState:
    """Everything a checkpoint holds: resuming from it continues the run exactly."""

    generation: int  # the next generation to run
    tree: dict[str, Any]  # structure and current weights
    optimizer: Optimizer
    best: float = -math.inf  # best fitness with the current search (reset by a thesis-style growth)
    best_weights: np.ndarray | None = None
    best_seeds: list[int] = field(default_factory=list)
    overall_best: float = -math.inf
    overall_policy: dict[str, Any] | None = None
    overall_seeds: list[int] = field(default_factory=list)
    since_improvement: int = 0
    growths: int = 0
    evaluations: int = 0
    env_steps: int = 0
    elapsed_s: float = 0.0
    stop_reason: str | None = None


@dataclass
class Summary:
    run_dir: Path
    stop_reason: str
    generations: int
    evaluations: int
    env_steps: int
    elapsed_s: float
    best: float
    nodes: int


def _leaf_functions(node: dict[str, Any]) -> set[str]:
    """The function kinds of a tree description's leaves."""
    if "left" not in node:
        return {node["function"]}
    return _leaf_functions(node["left"]) | _leaf_functions(node["right"])


def _initial_tree(config: Config, inputs: int, outputs: int) -> Tree:
    """The tree of `tree.init` (checked against the config and the env), or a new leaf."""
    if not config.tree.init:
        tree = Tree(inputs, outputs, leaf=config.tree.leaf, split=config.tree.split, seed=config.seed)
        low, high = config.optimizer.x0_range
        tree.set_weights(np.random.default_rng([config.seed, 0]).uniform(low, high, tree.num_weights))
        return tree
    policy = Policy.load(config.tree.init)  # ValueError names the file and the field
    problem = f"tree.init: {config.tree.init} "
    if policy.env_id is not None and policy.env_id != config.env.id:
        raise ConfigError(problem + f"is a policy for {policy.env_id}, the config trains on {config.env.id}")
    tree = policy.tree
    if (tree.inputs, tree.outputs) != (inputs, outputs):
        raise ConfigError(problem + f"has a tree of {tree.inputs} inputs and {tree.outputs} outputs, "
                                    f"{config.env.id} needs {inputs} and {outputs}")
    leaves = _leaf_functions(tree.to_dict())  # splits need no check: only linear splits exist
    if leaves != {config.tree.leaf}:
        raise ConfigError(problem + f"has {'/'.join(sorted(leaves))} leaves, the config says tree.leaf = "
                                    f"{config.tree.leaf!r}")
    if tree.num_nodes > config.growth.max_nodes:
        raise ConfigError(problem + f"has {tree.num_nodes} nodes, more than growth.max_nodes = "
                                    f"{config.growth.max_nodes}")
    return tree


def _initial_state(config: Config, inputs: int, outputs: int) -> TrainState:
    tree = _initial_tree(config, inputs, outputs)
    low, high = config.optimizer.x0_range
    x0 = tree.get_weights()
    optimizer = make_optimizer(
        config.optimizer.kind,
        x0,
        popsize=config.optimizer.popsize,
        sigma0=config.optimizer.sigma0,
        x0_range=(low, high),
        seed=config.seed,
        growth_cma=config.growth.cma,
    )
    return TrainState(generation=0, tree=tree.to_dict(), optimizer=optimizer)


class Trainer:
    """Runs one experiment into a run folder; `run()` returns a Summary."""

    def __init__(self, config: Config, run_dir: Path, *, resume: bool = False, progress: Progress | None = None):
        self.config = config
        self.run = RunDir(run_dir)
        self.progress = progress or Progress(quiet=True)
        self.env = make_env(config.env.id)
        space = self.env.action_space
        inputs = int(np.prod(self.env.observation_space.shape))
        outputs = int(space.n) if hasattr(space, "n") else int(np.prod(space.shape))
        if resume:
            self.state: TrainState = self.run.load_checkpoint()
            self.state.stop_reason = None  # the budget may have been raised; the loop checks it again
            self.run.truncate_metrics(self.state.generation)
            self.run.write_config(dump_config(config))
        else:
            self.state = _initial_state(config, inputs, outputs)
            self.run.write_config(dump_config(config))
        self.tree = Tree.from_dict(self.state.tree)
        self.policy = Policy(self.tree, space, env_id=config.env.id)
        self.max_steps = episode_limit(self.env, config.env.max_steps)
        self.shaping = shaping_for(config.env.shaping)
        settings = EpisodeSettings(config.env.id, config.env.max_steps, config.env.shaping)
        self.evaluator: Evaluator = make_evaluator(
            config.evaluation.backend, settings, config.evaluation.workers, config.evaluation.address
        )
        self.evaluator.set_tree(self.tree)
        self.confirmed: float | None = None  # this generation's target-check score, if one ran

    # -- the loop ---------------------------------------------------------------------------
    def run_loop(self) -> Summary:
        s = self.state
        started = time.monotonic() - s.elapsed_s
        # One BLAS thread for CMA-ES's linear algebra: its matrices (a few hundred
        # rows) gain nothing from threads, and extra threads would wait on the
        # cores the evaluation workers use (benchmarks/README.md).
        blas = threadpool_limits(limits=1, user_api="blas")
        try:
            while s.stop_reason is None:
                self.confirmed = None
                row = self._generation(started)
                # Growth before the stop check, so a run stopped here and resumed
                # with a larger budget continues exactly as an uninterrupted one.
                if self._stagnated():
                    self._grow()
                    row.update(grew=True, nodes_after=self.tree.num_nodes)
                s.stop_reason = self._stop_reason()
                row.update(best=s.best, overall_best=s.overall_best)
                if self.confirmed is not None:
                    row["confirmed"] = self.confirmed
                self.run.append_metrics(row)
                self.progress.update(row)
                if s.stop_reason is not None or s.generation % CHECKPOINT_EVERY == 0:
                    self._checkpoint(started)
        finally:
            blas.restore_original_limits()
            self.evaluator.close()
            self.run.close()
            self.progress.close()
        self._finish()
        return Summary(self.run.path, s.stop_reason, s.generation, s.evaluations, s.env_steps, s.elapsed_s,
                       s.overall_best, self.tree.num_nodes)

    def _generation(self, started: float) -> dict[str, Any]:
        s = self.state
        population = s.optimizer.ask()
        seeds = generation_seeds(self.config.seed, s.generation, self.config.env.episodes)
        results = self.evaluator.evaluate(population, seeds)
        s.optimizer.tell(population, results.fitness)
        s.evaluations += len(population)
        s.env_steps += int(results.steps.sum())
        top = int(np.argmax(results.fitness))
        if results.fitness[top] > s.best:
            s.best, s.best_weights, s.best_seeds = float(results.fitness[top]), population[top].copy(), seeds
            s.since_improvement = 0
            self._save_best(s.best_weights, s.best, seeds)
        else:
            s.since_improvement += 1
        s.generation += 1
        s.elapsed_s = time.monotonic() - started
        f = results.fitness
        row = {
            "generation": s.generation - 1,
            "evaluations": s.evaluations,
            "env_steps": s.env_steps,
            "elapsed_s": round(s.elapsed_s, 3),
            "nodes": self.tree.num_nodes,
            "weights": self.tree.num_weights,
            "best": s.best,
            "overall_best": s.overall_best,
            "generation_best": float(f.max()),
            "mean": float(f.mean()),
            "median": float(np.median(f)),
            "worst": float(f.min()),
            "sigma": float(s.optimizer.sigma),
            "grew": False,
        }
        return row

    def _stop_reason(self) -> str | None:
        s, budget = self.state, self.config.budget
        if budget.target is not None and s.best >= budget.target and self._confirmed():
            return "target"
        if s.generation >= budget.generations:
            return "generations"
        if budget.evaluations and s.evaluations >= budget.evaluations:
            return "evaluations"
        if budget.env_steps and s.env_steps >= budget.env_steps:
            return "env_steps"
        if budget.seconds and s.elapsed_s >= budget.seconds:
            return "seconds"
        return None

    def _confirmed(self) -> bool:
        """The best reached the target on its generation's few episodes, which a lucky
        individual can; it must also reach it on `confirm_episodes` fresh ones."""
        s, episodes = self.state, self.config.budget.confirm_episodes
        if episodes == 0:
            return True
        rng = np.random.default_rng([self.config.seed, _CONFIRM_STREAM, s.generation])
        seeds = [int(x) for x in rng.integers(0, 2**31, size=episodes)]
        result = self.evaluator.evaluate(s.best_weights[None, :], seeds)
        s.env_steps += int(result.steps.sum())
        confirmed = float(result.fitness[0])
        self.confirmed = confirmed
        self.progress.note(f"best {s.best:.1f} scored {confirmed:.1f} on {episodes} fresh episodes")
        if confirmed < self.config.budget.target:
            s.best = confirmed  # the better estimate: later individuals must beat this
            return False
        s.overall_best = -math.inf  # the confirmed policy is the one to keep
        self._save_best(s.best_weights, confirmed, seeds)
        return True

    def _stagnated(self) -> bool:
        g = self.config.growth
        if g.strategy == "none" or self.tree.num_nodes + 2 > g.max_nodes:
            return False
        return self.state.since_improvement >= math.ceil(g.stagnation_factor * self.tree.num_weights)

    def _grow(self) -> None:
        s, g = self.state, self.config.growth
        self.tree.set_weights(s.best_weights)  # grow the best policy, so nothing learnt is lost
        if g.strategy == "most-activated":
            self._profile(s.best_seeds)
        seed = int(np.random.default_rng([self.config.seed, _GROWTH_STREAM, s.growths]).integers(2**63))
        growth_map = self.tree.add_node(seed, strategy=g.strategy)
        s.growths += 1
        s.optimizer.grow(growth_map, self.tree.get_weights())
        if g.cma == "reset":  # the thesis: a new search and a new best
            s.best, s.best_weights = -math.inf, None
        else:  # the grown tree computes the same policy: its best is the old best
            s.best_weights = self.tree.get_weights()
            self._save_size_best()
        s.since_improvement = 0
        self.evaluator.set_tree(self.tree)
        self.progress.note(f"grew to {self.tree.num_nodes} nodes ({self.tree.num_weights} weights)")

    # -- files ------------------------------------------------------------------------------
    def _save_size_best(self) -> None:
        self.tree.reset_activation_counts()
        self.policy.save(self.run.policies / f"nodes-{self.tree.num_nodes:02d}.json")

    def _save_best(self, weights: np.ndarray, fitness: float, seeds: list[int]) -> None:
        s = self.state
        self.tree.set_weights(weights)
        self._save_size_best()
        if fitness > s.overall_best:
            s.overall_best, s.overall_seeds = fitness, seeds
            s.overall_policy = self.policy.to_dict()
            self.policy.save(self.run.policies / "best.json")

    def _profile(self, seeds: list[int]) -> None:
        """Run the tree's current weights on `seeds` here, to count activations."""
        self.tree.reset_activation_counts()
        self._play(self.policy, seeds)

    def _play(self, policy: Policy, seeds: list[int]) -> None:
        """Episodes of `policy` on `seeds`, for its activation counts."""
        if isinstance(self.evaluator, NativeEvaluator):  # the same episodes in C++
            native_rollouts(policy, self.config.env.id, seeds, self.max_steps)
        else:
            for seed in seeds:
                run_episode(self.env, policy, seed, self.max_steps, self.shaping)

    def _checkpoint(self, started: float) -> None:
        self.state.elapsed_s = time.monotonic() - started
        self.state.tree = self.tree.to_dict()
        self.run.save_checkpoint(self.state)

    def _finish(self) -> None:
        s = self.state
        if s.overall_policy is None:
            return
        best = Policy.from_dict(s.overall_policy)
        best.tree.reset_activation_counts()
        self._play(best, s.overall_seeds)  # the episodes it was selected on
        best.save(self.run.policies / "best.json")
        self.run.write_json("activations.json", {"nodes": best.tree.num_nodes,
                                                 "counts": best.tree.activation_counts().tolist()})


def train(config: Config, run_dir: Path, *, resume: bool = False, progress: Progress | None = None) -> Summary:
    return Trainer(config, run_dir, resume=resume, progress=progress).run_loop()
