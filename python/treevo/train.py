"""The Treeevolution loop: optimise a tree's weights, grow it on stagnation, log everything.

Every random choice derives from `config.seed`: the initial tree and x0, the
optimiser's generator, each generation's episode seeds and each growth.
"""

from __future__ import annotations

import math
import signal
import threading
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from threadpoolctl import threadpool_limits

from ._core import Tree
from .config import Config, ConfigError, dump_config
from .envs import env_spaces, generation_seeds, training_seeds
from .evaluation import Evaluator, make_evaluator
from .optimizers import Optimizer, make_optimizer
from .policy import Policy
from .progress import Progress
from .rundir import RunDir
from .runner import Episodes, EpisodeSettings, fitness
from .search_space import SearchSpace

CHECKPOINT_EVERY = 10  # generations
_GROWTH_STREAM = 1  # keys of the seed streams derived from config.seed
_CONFIRM_STREAM = 2
_SHAPE_STREAM = 3  # the initial tree's shape (tree.nodes > 1)
_RESTART_STREAM = 4  # each restart's start point and optimiser seed
_INIT_STREAM = 5  # the episodes a tree.init policy plays to start the normaliser ([seed, 5, restart + 1])


@dataclass
class TrainState:
    """Everything a checkpoint holds: resuming from it continues the run exactly."""

    generation: int  # the next generation to run
    tree: dict[str, Any]  # structure and current weights
    optimizer: Optimizer
    space: SearchSpace  # what the optimiser's points mean as tree weights
    best: float = -math.inf  # best fitness with the current search (reset by a thesis-style growth)
    best_weights: np.ndarray | None = None
    best_seeds: list[int] = field(default_factory=list)
    overall_best: float = -math.inf
    overall_policy: dict[str, Any] | None = None
    overall_seeds: list[int] = field(default_factory=list)
    since_improvement: int = 0  # generations since what growth.stagnation watches improved
    recent_medians: tuple[float, ...] = ()  # growth.stagnation = "median": the last window's
    median_record: float = -math.inf  # and the best of their averages since the last growth
    growths: int = 0
    restarts: int = 0
    restart_best: tuple[float, dict[str, Any], list[int]] | None = None  # the best confirmed search that restarted
    mean_average: np.ndarray | None = None  # budget.mean_average: the averaged mean, as tree weights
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


def _check_fits(tree: Tree, inputs: int, outputs: int, config: Config, problem: str) -> None:
    if (tree.inputs, tree.outputs) != (inputs, outputs):
        raise ConfigError(problem + f"has a tree of {tree.inputs} inputs and {tree.outputs} outputs, "
                                    f"env.id = {config.env.id!r} needs {inputs} and {outputs}", key="env.id")


def _initial_tree(config: Config, inputs: int, outputs: int) -> Tree:
    """The tree of `tree.init` (checked against the config and the env), or a new one of `tree.nodes`."""
    if not config.tree.init:
        tree = Tree(inputs, outputs, leaf=config.tree.leaf, split=config.tree.split, seed=config.seed)
        shape = np.random.default_rng([config.seed, _SHAPE_STREAM])
        while tree.num_nodes < config.tree.nodes:  # random leaves; the weights are drawn afterwards
            tree.add_node(int(shape.integers(2**63)), strategy="random")
        return tree
    policy = Policy.load(config.tree.init)  # ValueError names the file and the field
    problem = f"tree.init: {config.tree.init} "
    if policy.env_id is not None and policy.env_id != config.env.id:
        raise ConfigError(problem + f"is a policy for {policy.env_id}, the config trains on {config.env.id}")
    tree = policy.tree
    _check_fits(tree, inputs, outputs, config, problem)
    tree.split = config.tree.split  # what growth adds from here; the file's own splits stay as they are
    leaves = _leaf_functions(tree.to_dict())
    if leaves != {config.tree.leaf}:
        raise ConfigError(problem + f"has {'/'.join(sorted(leaves))} leaves, the config says tree.leaf = "
                                    f"{config.tree.leaf!r}")
    if tree.num_nodes > config.growth.max_nodes:
        raise ConfigError(problem + f"has {tree.num_nodes} nodes, more than growth.max_nodes = "
                                    f"{config.growth.max_nodes}")
    return tree


def _search_space(config: Config, inputs: int, action_space: Any) -> SearchSpace:
    centre = (config.tree.box_leaves == "centred" and not hasattr(action_space, "n")
              and config.tree.leaf in ("linear", "constant"))
    return SearchSpace(inputs, centre_leaves=centre, normalize=config.optimizer.normalize_observations)


def _new_search(config: Config, inputs: int, outputs: int, action_space: Any, restart: int,
                played: Episodes | None = None) -> tuple[Tree, SearchSpace, Optimizer]:
    """The initial tree, a fresh search space and an optimiser at x0, for the run's start
    (restart 0) or its `restart`-th restart: fresh weights and seed, popsize times
    restart_popsize ** restart; with tree.init, every start is at its policy, under a normaliser
    that has observed `played` (the policy's own episodes)."""
    tree = _initial_tree(config, inputs, outputs)
    space = _search_space(config, inputs, action_space)
    opt = config.optimizer
    low, high = opt.x0_range
    rng = np.random.default_rng([config.seed, 0] if restart == 0 else [config.seed, _RESTART_STREAM, restart])
    if config.tree.init:  # the search starts at the policy's weights
        if played is not None:
            space.observe(played)
        x0 = space.from_tree(tree, tree.get_weights())
        if config.tree.keep_zeros:
            space.zero_terms = (tree.weight_roles() <= 1) & (tree.get_weights() == 0.0)  # not constants
    else:
        x0 = rng.uniform(low, high, tree.num_weights)
        tree.set_weights(space.to_tree(tree, x0))
    popsize = math.ceil(opt.popsize * opt.restart_popsize**restart)
    if opt.kind == "ars" and restart:
        popsize += popsize % 2  # antithetic pairs; an odd popsize of the config's own stays an error
    optimizer = make_optimizer(
        opt.kind,
        x0,
        popsize=popsize,
        sigma0=opt.sigma0,
        x0_range=(low, high),
        seed=config.seed if restart == 0 else int(rng.integers(2**63)),
        growth_cma=config.growth.cma,
        step_size=opt.step_size,
        top_directions=opt.top_directions,
        sigma_floor=config.growth.sigma_floor,
    )
    return tree, space, optimizer


class _HeldInterrupt:
    """Holds a first Ctrl-C (SIGINT) until the generation under way is complete.

    A generation mutates the state from the optimiser's ask() on (its RNG, then
    tell, the normaliser, the best, a growth), so a state interrupted mid-way
    cannot be checkpointed; and keeping a snapshot of every generation's state
    costs more than a fast native generation. So the loop finishes the
    generation, appends its row, checkpoints, and only then raises
    KeyboardInterrupt; resuming continues exactly. A second Ctrl-C raises at
    once, without a checkpoint (the last periodic one stays). Only in the main
    thread, and only over Python's own handler, which it puts back.
    """

    def __init__(self) -> None:
        self.requested = False
        self._installed = (threading.current_thread() is threading.main_thread()
                           and signal.getsignal(signal.SIGINT) is signal.default_int_handler)
        if self._installed:
            signal.signal(signal.SIGINT, self._handle)

    def _handle(self, signum: int, frame: Any) -> None:
        if self.requested:
            raise KeyboardInterrupt
        self.requested = True

    def release(self) -> None:
        if self._installed:
            signal.signal(signal.SIGINT, signal.default_int_handler)
            self._installed = False


class Trainer:
    """Runs one experiment into a run folder: ``run_loop()`` returns a Summary.

    Each pass of the loop is one generation (``_generation``: ask, evaluate,
    tell, keep the best), then a growth if the search stagnated (``_grow``),
    then, if the best reached the target, its confirmation on fresh episodes
    (``_confirm``), then the budget check. ``self.tree`` is the current
    structure and always holds the weights of the best individual of the
    current search (``state.best_weights``; before the first generation, and
    right after a reset growth, the weights the search started from).
    """

    def __init__(self, config: Config, run_dir: Path, *, resume: bool = False, progress: Progress | None = None):
        # Everything is checked before any file is touched, so that a command
        # that fails leaves the run folder as it was.
        self.config = config
        self.run = RunDir(run_dir)
        self.progress = progress or Progress(quiet=True)
        observation_space, action_space = env_spaces(config.env.id)
        inputs = int(np.prod(observation_space.shape))
        outputs = int(action_space.n) if hasattr(action_space, "n") else int(np.prod(action_space.shape))
        self._shape = (inputs, outputs, action_space)  # what a restart builds its search for
        if resume:
            self.state: TrainState = self.run.load_checkpoint()
            self.state.stop_reason = None  # the budget may have been raised; the loop checks it again
            _check_fits(Tree.from_dict(self.state.tree), inputs, outputs, config, f"{self.run.path}: the run ")
        else:
            _initial_tree(config, inputs, outputs)  # a bad tree.init fails before any worker starts
        settings = EpisodeSettings(config.env.id, config.env.max_steps, config.env.shaping,
                                   observe=config.optimizer.normalize_observations)
        self.evaluator: Evaluator = make_evaluator(
            config.evaluation.backend, settings, config.evaluation.workers, config.evaluation.address
        )
        if not resume:
            try:
                played = self._play_init(restart=0)
            except BaseException:
                self.evaluator.close()
                raise
            tree, space, optimizer = _new_search(config, *self._shape, restart=0, played=played)
            self.state = TrainState(generation=0, tree=tree.to_dict(), optimizer=optimizer, space=space,
                                    env_steps=played.steps if played else 0)
        self.tree = Tree.from_dict(self.state.tree)
        self.tree.split = config.tree.split  # a single leaf's dict cannot say which splits it grows
        self.policy = Policy(self.tree, action_space, env_id=config.env.id)
        self.evaluator.set_tree(self.tree)
        if resume:
            self.run.truncate_metrics(self.state.generation)
        self.run.write_config(dump_config(config))

    # -- the loop ---------------------------------------------------------------------------
    def run_loop(self) -> Summary:
        s, target = self.state, self.config.budget.target
        started = time.monotonic() - s.elapsed_s
        # One BLAS thread for CMA-ES's linear algebra: its matrices (a few hundred
        # rows) gain nothing from threads, and extra threads would wait on the
        # cores the evaluation workers use (benchmarks/README.md).
        blas = threadpool_limits(limits=1, user_api="blas")
        interrupt = _HeldInterrupt()
        try:
            s.stop_reason = self._budget_spent()  # a finished run resumed as it was runs nothing
            while s.stop_reason is None:
                row = self._generation(started)
                # Growth before the stop check, so a run stopped here and resumed
                # with a larger budget continues exactly as an uninterrupted one.
                if self._stagnated():
                    if self._can_grow():
                        self._grow()
                        row.update(grew=True, nodes_after=self.tree.num_nodes)
                    elif s.restarts < self.config.optimizer.restarts:
                        ended = self._end_search()
                        if ended is not None:
                            row["confirmed"] = ended
                        if ended is not None and ended >= target:
                            s.stop_reason = "target"
                        else:
                            self._restart()
                            row.update(restarted=True, nodes_after=self.tree.num_nodes)
                # A run that stops short of its target ends with one last confirmation, so it
                # keeps the better of its best sample and the optimiser's mean; one per row.
                spent = self._budget_spent()
                final = spent is not None and self._plays_centre()
                centre = -math.inf if row.get("restarted") else row.get("centre", -math.inf)  # the ended search's
                candidate = max(s.best if self.config.budget.confirm_best else -math.inf, centre)
                if target is not None and s.stop_reason is None and (final or candidate >= target):
                    row["confirmed"] = score = self._confirm(final=final)
                    if score >= target:
                        s.stop_reason = "target"
                s.stop_reason = s.stop_reason or spent or self._budget_spent()  # a confirmation's steps count
                if s.stop_reason is not None:
                    self._profile_best()
                row.update(best=s.best, overall_best=s.overall_best, env_steps=s.env_steps)
                self.run.append_metrics(row)
                self.progress.update(row)
                if s.stop_reason is not None or s.generation % CHECKPOINT_EVERY == 0 or interrupt.requested:
                    self._checkpoint(started)
                if interrupt.requested and s.stop_reason is None:
                    raise KeyboardInterrupt
        finally:
            interrupt.release()
            blas.restore_original_limits()
            self.evaluator.close()
            self.run.close()
            self.progress.close()
        return Summary(self.run.path, s.stop_reason, s.generation, s.evaluations, s.env_steps, s.elapsed_s,
                       s.overall_best, self.tree.num_nodes)

    def _generation(self, started: float) -> dict[str, Any]:
        s = self.state
        points = s.optimizer.ask()
        population = s.space.to_tree(self.tree, points)
        seeds = generation_seeds(self.config.seed, s.generation, self.config.env.episodes)
        # With confirm_mean, the optimiser's mean plays the generation's episodes as one more
        # row: a mean that reaches the target is confirmed even if no sample did.
        centre = self._plays_centre()
        if centre:
            self._average_mean()
        rows = np.vstack([population, self._centre_weights()]) if centre else population
        episodes = self.evaluator.evaluate(rows, seeds)
        f_all = fitness(episodes)
        f = f_all[:len(population)]
        s.optimizer.tell(points, f)
        s.space.observe(episodes)
        s.evaluations += len(rows)
        s.env_steps += episodes.steps
        top, median = int(np.argmax(f)), float(np.median(f))
        new_best = f[top] > s.best
        if new_best:
            s.best, s.best_weights, s.best_seeds = float(f[top]), population[top].copy(), seeds
            self._save_best(s.best_weights, s.best, seeds)
        improved = self._median_improved(median) if self.config.growth.stagnation == "median" else new_best
        s.since_improvement = 0 if improved else s.since_improvement + 1
        s.generation += 1
        s.elapsed_s = time.monotonic() - started
        return {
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
            "median": median,
            "worst": float(f.min()),
            "sigma": float(s.optimizer.sigma),
            "grew": False,
            **({"centre": float(f_all[-1])} if centre else {}),
        }

    def _median_improved(self, median: float) -> bool:
        """Whether the average of the last `stagnation_window` medians (fewer right after a
        start or a growth) set a record for this search."""
        s = self.state
        s.recent_medians = (*s.recent_medians, median)[-self.config.growth.stagnation_window:]
        average = float(np.mean(s.recent_medians))
        if average > s.median_record:
            s.median_record = average
            return True
        return False

    def _centre_weights(self) -> np.ndarray:
        """The optimiser's mean as the tree's weights, one row; with `mean_average`, its
        moving average (as of this generation)."""
        s = self.state
        return self._latest_mean() if s.mean_average is None else s.mean_average[None, :]

    def _latest_mean(self) -> np.ndarray:
        return self.state.space.to_tree(self.tree, self.state.optimizer.mean[None, :])

    def _average_mean(self) -> None:
        """One generation's step of the mean's moving average, in tree weights (a normaliser
        update changes the optimiser's coordinates, not the policies they stand for)."""
        s, decay = self.state, self.config.budget.mean_average
        if decay == 0:
            return
        latest = self._latest_mean()[0]
        s.mean_average = latest if s.mean_average is None else decay * s.mean_average + (1 - decay) * latest

    def _plays_centre(self) -> bool:
        """Whether the optimiser's mean plays each generation and each confirmation (rwg's "mean"
        is its best guess, not an estimate of its own)."""
        budget = self.config.budget
        return (budget.target is not None and budget.confirm_mean and budget.confirm_episodes > 0
                and self.state.optimizer.kind != "rwg")

    def _budget_spent(self) -> str | None:
        """The budget that is used up, if one is."""
        s, budget = self.state, self.config.budget
        if s.generation >= budget.generations:
            return "generations"
        if budget.evaluations and s.evaluations >= budget.evaluations:
            return "evaluations"
        if budget.env_steps and s.env_steps >= budget.env_steps:
            return "env_steps"
        if budget.seconds and s.elapsed_s >= budget.seconds:
            return "seconds"
        return None

    def _confirm(self, final: bool = False) -> float:
        """The best's mean raw return (the env's own score: shaping only guides the
        search) on `confirm_episodes` fresh episodes, since its generation's few may
        have been lucky; with `confirm_mean`, the optimiser's mean plays them too and
        the better of the two is the best from here. Short of the target, that better
        estimate becomes the best to beat; on target (or when `final`, as the run stops
        short of it), that policy is saved with it as the run's best, unless `final`
        and a search that ended at a restart scored more."""
        s, budget = self.state, self.config.budget
        if budget.confirm_episodes == 0:
            return s.best
        if s.best_weights is None:  # just reset by a growth or a restart: nothing to play
            weights, score, seeds = None, s.best, []
        else:
            weights, score, seeds = self._play_confirmation()
            s.best_weights = weights
            self.tree.set_weights(weights)  # the tree holds the best's weights
        if score < budget.target and not final:
            s.best = score
        elif final and s.restart_best is not None and s.restart_best[0] > score:
            score, s.overall_policy, s.overall_seeds = s.restart_best
            s.overall_best = score
            Policy.from_dict(s.overall_policy).save(self.run.best_policy)
        elif weights is not None:
            self._keep_confirmed(weights, score, seeds)
        return score

    def _keep_confirmed(self, weights: np.ndarray, score: float, seeds: list[int]) -> None:
        """A confirmed policy is the run's best, whatever training fitness came before it."""
        self.state.overall_best = -math.inf
        self._save_best(weights, score, seeds)

    def _play_confirmation(self) -> tuple[np.ndarray, float, list[int]]:
        """The best sample (and with `confirm_mean` the optimiser's mean) on `confirm_episodes`
        fresh episodes; with `confirm_stage` in stages, a candidate below the target so far
        dropping out. The candidate that stayed in longest, the better mean among those, the
        best sample on a tie: its weights, score and the seeds it played."""
        s, budget = self.state, self.config.budget
        seeds = training_seeds([self.config.seed, _CONFIRM_STREAM, s.generation], budget.confirm_episodes)
        named = [(f"best {s.best:.1f}", s.best_weights)] if budget.confirm_best else []
        if self._plays_centre():
            named.append(("the optimiser's mean", self._centre_weights()[0]))
        names, candidates = [n for n, _ in named], [c for _, c in named]
        returns: list[list[float]] = [[] for _ in candidates]
        playing = list(range(len(candidates)))
        stage = budget.confirm_stage or len(seeds)
        for start in range(0, len(seeds), stage):
            if start:
                playing = [i for i in playing if np.mean(returns[i]) >= budget.target]
                if not playing:
                    break
            played = self.evaluator.evaluate(np.stack([candidates[i] for i in playing]), seeds[start:start + stage])
            s.env_steps += played.steps
            for i, row in zip(playing, played.raw_returns):
                returns[i].extend(row.tolist())
        scores = [float(np.mean(r)) for r in returns]
        pick = max(range(len(candidates)), key=lambda i: (len(returns[i]), scores[i], -i))
        played_by = [f"{scores[i]:.1f} on {len(returns[i])}" for i in range(len(candidates))]
        self.progress.note(", ".join(f"{n} scored {p}" for n, p in zip(names, played_by)) + " fresh episodes")
        return candidates[pick], scores[pick], seeds[:len(returns[pick])]

    def _stagnated(self) -> bool:
        return self.state.since_improvement >= math.ceil(self.config.growth.stagnation_factor
                                                         * self.tree.num_weights)

    def _count_stagnation_afresh(self) -> None:
        """A grown or restarted search is a new one: its stagnation, median record and
        averaged mean start over."""
        s = self.state
        s.since_improvement, s.recent_medians, s.median_record = 0, (), -math.inf
        s.mean_average = None

    def _can_grow(self) -> bool:
        g = self.config.growth
        return g.strategy != "none" and self.tree.num_nodes + 2 <= g.max_nodes

    def _end_search(self) -> float | None:
        """With `confirm_mean`, the search that is about to restart plays a confirmation (as a
        final one would): on target its policy is the run's best, and the run stops; short of
        it, it is kept as `restart_best` if it beat the searches that ended before. None when
        nothing was played."""
        s = self.state
        if not self._plays_centre() or s.best_weights is None:
            return None
        weights, score, seeds = self._play_confirmation()
        if score >= self.config.budget.target:
            self._keep_confirmed(weights, score, seeds)
        elif s.restart_best is None or score > s.restart_best[0]:
            self.tree.set_weights(weights)
            s.restart_best = (score, self.policy.to_dict(), seeds)
        return score

    def _restart(self) -> None:
        """A new search from the initial tree at fresh weights, popsize grown (IPOP); the run's
        best policy (best.json, overall_best) stays the one to beat."""
        s = self.state
        s.restarts += 1
        played = self._play_init(restart=s.restarts)
        s.env_steps += played.steps if played else 0
        self.tree, s.space, s.optimizer = _new_search(self.config, *self._shape, restart=s.restarts, played=played)
        self.policy = Policy(self.tree, self.policy.action_space, env_id=self.config.env.id)
        s.best, s.best_weights, s.best_seeds = -math.inf, None, []
        self._count_stagnation_afresh()
        self.evaluator.set_tree(self.tree)
        self.progress.note(f"restart {s.restarts}: a new search of popsize {s.optimizer.popsize} "
                           f"on {self.tree.num_nodes} node(s)")

    def _play_init(self, restart: int) -> Episodes | None:
        """With tree.init and a normaliser: the policy playing one generation's episodes
        (popsize x env.episodes, its own seed stream), for the normaliser to observe before the
        search starts at the policy (otherwise the first generation's moments would rescale every
        weight). Else None."""
        c = self.config
        if not (c.tree.init and c.optimizer.normalize_observations):
            return None
        tree = _initial_tree(c, *self._shape[:2])
        seeds = training_seeds([c.seed, _INIT_STREAM, restart + 1], c.optimizer.popsize * c.env.episodes)
        self.evaluator.set_tree(tree)
        return self.evaluator.evaluate(tree.get_weights()[None, :], seeds)

    def _grow(self) -> None:
        s, g = self.state, self.config.growth
        if g.strategy == "most-activated":  # where the best policy acts, on the episodes it was chosen on
            self.tree.reset_activation_counts()
            s.env_steps += self.evaluator.profile(self.tree, s.best_seeds).steps
        seed = int(np.random.default_rng([self.config.seed, _GROWTH_STREAM, s.growths]).integers(2**63))
        growth_map = self.tree.add_node(seed, strategy=g.strategy)
        s.growths += 1
        s.optimizer.grow(growth_map, self.tree.get_weights())
        if g.cma == "reset":  # the thesis: a new search and a new best
            s.best, s.best_weights = -math.inf, None
        else:  # the grown tree computes the same policy: its best is the old best
            s.best_weights = self.tree.get_weights()
            self._save_size_best()
        self._count_stagnation_afresh()
        self.evaluator.set_tree(self.tree)
        self.progress.note(f"grew to {self.tree.num_nodes} nodes ({self.tree.num_weights} weights)")

    def _profile_best(self) -> None:
        """The best policy's activation counts, on the episodes it was selected on, into its files."""
        s = self.state
        if s.overall_policy is None:
            return
        best = Policy.from_dict(s.overall_policy)
        best.tree.reset_activation_counts()
        s.env_steps += self.evaluator.profile(best.tree, s.overall_seeds).steps
        best.save(self.run.best_policy)
        self.run.write_activations({"nodes": best.tree.num_nodes,
                                                 "counts": best.tree.activation_counts().tolist()})

    # -- files ------------------------------------------------------------------------------
    def _save_size_best(self) -> None:
        self.tree.reset_activation_counts()
        self.policy.save(self.run.size_policy(self.tree.num_nodes))

    def _save_best(self, weights: np.ndarray, fitness: float, seeds: list[int]) -> None:
        s = self.state
        self.tree.set_weights(weights)
        self._save_size_best()
        if fitness > s.overall_best:
            s.overall_best, s.overall_seeds = fitness, seeds
            s.overall_policy = self.policy.to_dict()
            self.policy.save(self.run.best_policy)

    def _checkpoint(self, started: float) -> None:
        self.state.elapsed_s = time.monotonic() - started
        self.state.tree = self.tree.to_dict()
        self.run.save_checkpoint(self.state)


def train(config: Config, run_dir: Path, *, resume: bool = False, progress: Progress | None = None) -> Summary:
    return Trainer(config, run_dir, resume=resume, progress=progress).run_loop()
