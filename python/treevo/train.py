"""The training loop: optimise a tree's weights, grow it on stagnation, log everything.

Every random choice derives from `config.seed`, through the seed streams named in seeds.py.
"""

from __future__ import annotations

import copy
import math
import signal
import threading
import time
from contextlib import closing
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

import numpy as np
from threadpoolctl import threadpool_limits

from . import confirmation
from ._core import Tree
from .config import Config, dump_config
from .envs import env_shape
from . import seeds as streams
from .evaluation import Evaluator, make_evaluator
from .optimizers import Optimizer
from .placement import failure_split, node_offset
from .policy import Policy
from .progress import Progress
from .rundir import CHECKPOINT, RunDir, read_metrics
from .runner import EpisodeSettings, fitness
from .search import Candidate, check_fits, initial_tree, keeps, may_restart, new_search
from .search_space import SearchSpace

CHECKPOINT_EVERY = 10  # generations


@dataclass
class Stagnation:
    """What `growth.stagnation` watches in the search: generations since it improved; the window's medians."""

    since_improvement: int = 0
    recent_medians: tuple[float, ...] = ()
    median_record: float = -math.inf

    def count(self, new_best: bool, median: float, config: Config) -> None:
        improved, growth = new_best, config.growth
        if growth.stagnation == "median":  # the average of the last window's medians set a record
            self.recent_medians = (*self.recent_medians, median)[-growth.stagnation_window:]
            average = float(np.mean(self.recent_medians))
            improved, self.median_record = average > self.median_record, max(self.median_record, average)
        self.since_improvement = 0 if improved else self.since_improvement + 1


@dataclass
class TrainState:
    """Everything a checkpoint holds: resuming from it continues the run exactly."""

    generation: int  # the next generation to run
    tree: dict[str, Any]  # structure and current weights
    optimizer: Optimizer
    space: SearchSpace  # what the optimiser's points mean as tree weights
    best: Candidate = field(default_factory=Candidate)  # the current search's (a reset growth forgets it)
    overall: Candidate = field(default_factory=Candidate)  # the run's: policies/best.json
    restart_best: Candidate | None = None  # the best confirmed search that restarted
    stagnation: Stagnation = field(default_factory=Stagnation)  # of the current search
    growths: int = 0
    restarts: int = 0
    mean_average: np.ndarray | None = None  # budget.mean_average: the averaged mean, as tree weights
    evaluations: int = 0
    env_steps: int = 0
    elapsed_s: float = 0.0
    stop_reason: str | None = None
    searched: TrainState | None = None  # before a stop's last confirmation: what a larger budget continues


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
    profile_steps: int = 0  # after the stop, to count the best tree's node activations: not in env_steps


def budget_spent(state: TrainState, config: Config) -> str | None:
    """The first budget that is used up, if one is (0 evaluations, env steps or seconds: no limit)."""
    b = config.budget
    spent = {"generations": state.generation >= b.generations, "evaluations": 0 < b.evaluations <= state.evaluations,
             "env_steps": 0 < b.env_steps <= state.env_steps, "seconds": 0 < b.seconds <= state.elapsed_s}
    return next((name for name, used in spent.items() if used), None)


def stagnated(state: TrainState, tree: Tree, config: Config) -> bool:
    """No improvement for `stagnation_factor` generations per weight."""
    return state.stagnation.since_improvement >= math.ceil(config.growth.stagnation_factor * tree.num_weights)


def can_grow(tree: Tree, config: Config) -> bool:
    return config.growth.strategy != "none" and tree.num_nodes + 2 <= config.growth.max_nodes


def _row(s: TrainState, tree: Tree, f: np.ndarray, centre: float | None) -> dict[str, Any]:
    """A generation's metrics row; best, overall_best and env_steps are updated as it ends."""
    return {"generation": s.generation - 1, "evaluations": s.evaluations, "env_steps": s.env_steps,
            "elapsed_s": round(s.elapsed_s, 3), "nodes": tree.num_nodes, "weights": tree.num_weights,
            "best": s.best.score, "overall_best": s.overall.score, "generation_best": float(f.max()),
            "mean": float(f.mean()), "median": float(np.median(f)), "worst": float(f.min()),
            "sigma": float(s.optimizer.sigma), "grew": False, **({} if centre is None else {"centre": centre})}


def _resumed(run: RunDir, config: Config, inputs: int, outputs: int) -> tuple[TrainState, str | None]:
    """The checkpoint's state, checked against the config's env, and the stop the run had reached (None: a
    signal or a crash ended it mid-search)."""
    state = run.load_checkpoint()
    if not isinstance(getattr(state, "best", None), Candidate):  # a pickle of older field names
        raise ValueError(f"{run.path / CHECKPOINT}: not a readable checkpoint (from another treevo version)")
    stopped = state.stop_reason
    searched = getattr(state, "searched", None)  # None in a checkpoint of an older treevo
    if searched is not None and budget_spent(searched, config) is None:
        state = searched  # the budget was raised: the search goes on as if it had never stopped
    state.stop_reason, state.searched = None, None  # the budget may have been raised; the loop checks it again
    check_fits(Tree.from_dict(state.tree), inputs, outputs, config, f"{run.path}: the run ")
    return state, stopped


def _profile(evaluator: Evaluator, run: RunDir, best: Candidate) -> int:
    """The run's best's activation counts, on the episodes it was chosen on, into its files: the steps played."""
    if best.policy is None:
        return 0
    policy = Policy.from_dict(best.policy)
    policy.tree.reset_activation_counts()
    steps = evaluator.profile(policy.tree, best.seeds).steps
    policy.save(run.best_policy)
    run.write_activations({"nodes": policy.tree.num_nodes, "counts": policy.tree.activation_counts().tolist()})
    return steps


class Stopped(KeyboardInterrupt):
    """A run stopped by a signal (Ctrl-C's SIGINT, SIGTERM from a scheduler or `timeout`, SIGHUP from a
    closed terminal), after checkpointing the generation under way unless the signal came twice."""

    def __init__(self, signum: int) -> None:
        super().__init__(signal.Signals(signum).name)
        self.signum = signum


class HeldInterrupt:
    """Holds a first stopping signal until the generation under way is complete.

    A state cannot be checkpointed mid-generation, and a snapshot each generation costs more than a fast
    native generation; so the loop finishes the generation, appends its row, checkpoints, then raises
    Stopped. A second signal raises at once. Only in the main thread, and only over Python's own
    handlers or another HeldInterrupt's (a race holds signals between its runs, each run within its own;
    a signal the outer one holds is the inner one's too); a handler someone else installed is left alone.
    """

    SIGNALS = (signal.SIGINT, signal.SIGTERM, signal.SIGHUP)
    signum: int | None = None

    @property
    def requested(self) -> bool:
        return self.signum is not None

    def __enter__(self) -> HeldInterrupt:
        self._previous: dict[int, Any] = {}
        if threading.current_thread() is threading.main_thread():
            for sig in self.SIGNALS:
                handler = signal.getsignal(sig)
                outer = getattr(handler, "__self__", None)
                if handler in (signal.default_int_handler, signal.SIG_DFL) or isinstance(outer, HeldInterrupt):
                    self._previous[sig] = handler
                    signal.signal(sig, self._handle)
                    if isinstance(outer, HeldInterrupt) and outer.requested:
                        self.signum = outer.signum
        return self

    def _handle(self, signum: int, frame: Any) -> None:
        if self.requested:
            raise Stopped(signum)
        self.signum = signum

    def __exit__(self, *exc: object) -> None:
        for sig, handler in self._previous.items():
            signal.signal(sig, handler)


class Trainer:
    """One experiment into a run folder (``run_loop``); ``self.tree`` holds ``state.best``'s weights, or the start's."""

    def __init__(self, config: Config, run_dir: Path, *, resume: bool = False, progress: Progress | None = None):
        self.config = config  # all is checked before a file is touched: a failed start leaves the folder as it was
        self.run = RunDir(run_dir)
        self.progress = progress or Progress(quiet=True)
        self._shape = inputs, outputs, action_space = env_shape(config.env.id)  # what a restart builds for
        self.resumed_stop: str | None = None  # the stop a resumed run had reached; None: a new run, or mid-search
        self.resumed_mid_search = False  # a signal or a crash ended it: its stop may be due at once
        if resume:
            self.state, self.resumed_stop = _resumed(self.run, config, inputs, outputs)
            self.resumed_mid_search = self.resumed_stop is None
        else:
            initial_tree(config, inputs, outputs)  # a bad tree.init fails before any worker starts
        settings = EpisodeSettings(config.env.id, config.env.max_steps, config.env.shaping,
                                   observe=config.optimizer.normalize_observations)
        self.evaluator: Evaluator = make_evaluator(config.evaluation.backend, settings, config.evaluation.workers,
                                                   config.evaluation.address)
        if not resume:
            try:
                tree, space, optimizer, steps = new_search(config, self.evaluator, self._shape, restart=0)
            except BaseException:
                self.evaluator.close()
                raise
            self.state = TrainState(0, tree.to_dict(), optimizer, space, env_steps=steps)
        self.plays_mean = confirmation.plays_mean(config, self.state.optimizer.kind)
        self.tree = Tree.from_dict(self.state.tree)
        self.tree.split = config.tree.split  # a single leaf's dict cannot say which splits it grows
        self.policy = Policy(self.tree, action_space, env_id=config.env.id)
        self.evaluator.set_tree(self.tree)
        if resume:
            self.run.truncate_metrics(self.state.generation)
        self.run.write_config(dump_config(config))

    def run_loop(self) -> Summary:
        s, config, target = self.state, self.config, self.config.budget.target
        started = time.monotonic() - s.elapsed_s
        # One BLAS thread for CMA-ES (small matrices; more would wait on the workers' cores). Closed in reverse.
        with (closing(self.progress), closing(self.run), closing(self.evaluator),
              threadpool_limits(limits=1, user_api="blas"), HeldInterrupt() as interrupt):
            s.stop_reason = budget_spent(s, config)  # a finished run resumed as it was runs nothing
            if self.resumed_stop == "target" and target is not None and s.overall.score >= target:
                s.stop_reason = "target"  # nor one that reached its target, unless the target was raised
            # The stop's profile: its steps reported beside env_steps, not in them, so a run's env steps are its
            # search's alone (a race's totals too) and a resume continues exactly.
            profiled = 0
            if s.stop_reason is not None and self.resumed_mid_search:  # stopped mid-search as its budget ran out
                profiled = self._stop_resumed(started)
            while s.stop_reason is None:
                row = self._generation(started)  # ask, evaluate, tell, keep the best
                # Growth before the stop check: a run resumed with a larger budget continues exactly.
                if stagnated(s, self.tree, config) and can_grow(self.tree, config):
                    self._grow()
                    row.update(grew=True, nodes_after=self.tree.num_nodes)
                elif stagnated(s, self.tree, config) and may_restart(s.restarts, config):
                    ended = self._end_search()  # with confirm_mean, its best plays a confirmation
                    row.update({} if ended is None else {"confirmed": ended})
                    if ended is not None and ended >= target:
                        s.stop_reason = "target"
                    else:
                        self._restart()
                        row.update(restarted=True, nodes_after=self.tree.num_nodes)
                spent = budget_spent(s, config)
                mean = -math.inf if row.get("restarted") else row.get("centre", -math.inf)  # the ended search's
                if s.stop_reason is None and (confirmed := self._confirm_if_due(mean, spent)) is not None:
                    row["confirmed"] = confirmed
                s.stop_reason = s.stop_reason or spent or budget_spent(s, config)  # a confirmation's steps count
                if s.stop_reason is not None:
                    profiled = _profile(self.evaluator, self.run, s.overall)
                row.update(best=s.best.score, overall_best=s.overall.score, env_steps=s.env_steps)
                if s.stop_reason is not None:
                    row["profile_steps"] = profiled
                self.run.append_metrics(row)
                self.progress.update(row)
                if s.stop_reason is not None or s.generation % CHECKPOINT_EVERY == 0 or interrupt.requested:
                    self._checkpoint(started)
                if interrupt.requested and s.stop_reason is None:
                    raise Stopped(interrupt.signum)
        return Summary(self.run.path, s.stop_reason, s.generation, s.evaluations, s.env_steps, s.elapsed_s,
                       s.overall.score, self.tree.num_nodes, profiled)

    def _confirm_if_due(self, mean: float, spent: str | None) -> float | None:
        """The confirmation's score if one is due (None if not): the best or the mean reached the target, or
        the run stops short of it (`spent`, a budget's name) and confirms a last time, to keep the better of
        best and mean. On target, the stop reason is "target"."""
        s = self.state
        final = spent is not None and self.plays_mean
        if not confirmation.due(self.config, s.best.score, mean, final):
            return None
        if final:  # the stop's, not the search's: a resume with a larger budget continues without it
            s.searched = self._snapshot()
        score = self._confirm(final=final)
        s.stop_reason = "target" if score >= self.config.budget.target else None
        return score

    def _stop_resumed(self, started: float) -> int:
        """The stop of a run a signal or a crash ended mid-search and that is resumed with its budget spent: what
        its last generation would have done as the run's last (the final confirmation, the profile, the stop
        in its row and checkpoint), so its files are those of a run that stopped there. The profile's steps."""
        s = self.state
        spent, s.stop_reason = s.stop_reason, None
        confirmed = self._confirm_if_due(-math.inf, spent)  # its last generation's mean was not the target's
        s.stop_reason = s.stop_reason or spent
        profiled = _profile(self.evaluator, self.run, s.overall)
        rows = read_metrics(self.run.path)
        if rows and rows[-1]["generation"] == s.generation - 1:
            last = rows[-1] | ({} if confirmed is None else {"confirmed": confirmed})
            last.update(best=s.best.score, overall_best=s.overall.score, env_steps=s.env_steps, profile_steps=profiled)
            self.run.truncate_metrics(s.generation - 1)
            self.run.append_metrics(last)
        self._checkpoint(started)
        return profiled

    def _generation(self, started: float) -> dict[str, Any]:
        """Ask, evaluate (with confirm_mean, the optimiser's mean as one more row), tell, keep the best."""
        s = self.state
        points = s.optimizer.ask()
        population = s.space.to_tree(self.tree, points)
        seeds = streams.generation_seeds(self.config.seed, s.generation, self.config.env.episodes)
        centre = self.plays_mean
        if centre:
            s.mean_average = confirmation.moving_average(s.mean_average, self._mean_weights(averaged=False),
                                                         self.config.budget.mean_average)
        rows = np.vstack([population, self._mean_weights()]) if centre else population
        episodes = self.evaluator.evaluate(rows, seeds)
        f_all = fitness(episodes)
        f = f_all[:len(population)]
        shift = self.config.env.reward_shift  # the optimiser's signal only: f stays the returns
        s.optimizer.tell(points, f + shift * episodes.lengths[:len(population)].mean(axis=1) if shift else f)
        s.space.observe(episodes)
        s.evaluations += len(rows)
        s.env_steps += episodes.steps
        top = int(np.argmax(f))
        new_best = f[top] > s.best.score
        if new_best:
            s.best = Candidate(float(f[top]), population[top].copy(), seeds)
            self._save_best(s.best)
        s.stagnation.count(new_best, float(np.median(f)), self.config)
        s.generation += 1
        s.elapsed_s = time.monotonic() - started
        return _row(s, self.tree, f, float(f_all[-1]) if centre else None)

    def _mean_weights(self, averaged: bool = True) -> np.ndarray:
        """The optimiser's mean as the tree's weights; with `mean_average`, its moving average."""
        s = self.state
        averaged = averaged and s.mean_average is not None
        return s.mean_average if averaged else s.space.to_tree(self.tree, s.optimizer.mean[None, :])[0]

    def _confirm(self, final: bool = False) -> float:
        """The winner of a confirmation is the best from here: short of the target, its score is the one
        to beat; on target or `final`, it is the run's best (unless an ended search scored more)."""
        s, target = self.state, self.config.budget.target
        if self.config.budget.confirm_episodes == 0:
            return s.best.score
        confirmed = Candidate(s.best.score)  # just reset by a growth or a restart: nothing to play
        if s.best.policy is not None:
            confirmed = self._play_confirmation()
            s.best = replace(s.best, policy=confirmed.policy)
            self.tree.set_weights(confirmed.policy)  # the tree holds the best's weights
        if confirmed.score < target and not final:
            s.best = replace(s.best, score=confirmed.score)
        elif final and s.restart_best is not None and s.restart_best.score > confirmed.score:
            s.overall = s.restart_best
            Policy.from_dict(s.overall.policy).save(self.run.best_policy)
            return s.overall.score
        elif confirmed.policy is not None:
            self._save_best(confirmed, confirmed=True)
        return confirmed.score

    def _play_confirmation(self) -> Candidate:
        """The winner of the best sample and the optimiser's mean on the generation's confirmation seeds."""
        s, budget = self.state, self.config.budget
        seeds = streams.draw(streams.confirmation(self.config.seed, s.generation), budget.confirm_episodes)
        candidates = {f"best {s.best.score:.1f}": s.best.policy} if budget.confirm_best else {}
        if self.plays_mean:
            candidates["the optimiser's mean"] = self._mean_weights()
        winner, steps, note = confirmation.play(self.evaluator, candidates, seeds, budget.target, budget.confirm_stage)
        s.env_steps += steps
        self.progress.note(note)
        return winner

    def _end_search(self) -> float | None:
        """With `confirm_mean`, the search about to restart plays a confirmation (None if not): on target it
        is the run's best (and the run stops); short of it, `restart_best` if it beat those before."""
        s = self.state
        if not self.plays_mean or s.best.policy is None:
            return None
        ended = self._play_confirmation()
        if ended.score >= self.config.budget.target:
            self._save_best(ended, confirmed=True)
        elif keeps(s.restart_best, ended):
            self.tree.set_weights(ended.policy)
            s.restart_best = replace(ended, policy=self.policy.to_dict())
        return ended.score

    def _restart(self) -> None:
        """A new search (search.new_search); the run's best (best.json, state.overall) stays the one to beat."""
        s = self.state
        s.restarts += 1
        self.tree, s.space, s.optimizer, steps = new_search(self.config, self.evaluator, self._shape, s.restarts)
        s.env_steps += steps
        self.policy = Policy(self.tree, self.policy.action_space, env_id=self.config.env.id)
        s.best, s.stagnation, s.mean_average = Candidate(), Stagnation(), None
        self.evaluator.set_tree(self.tree)
        self.progress.note(f"restart {s.restarts}: a new search of popsize {s.optimizer.popsize} "
                           f"on {self.tree.num_nodes} node(s)")

    def _grow(self) -> None:
        s, g = self.state, self.config.growth
        if g.strategy == "most-activated":  # where the best policy acts, on the episodes it was chosen on
            self.tree.reset_activation_counts()
            s.env_steps += self.evaluator.profile(self.tree, s.best.seeds).steps
        seed = int(np.random.default_rng(streams.growth(self.config.seed, s.growths)).integers(2**63))
        placed = self._failure_split() if g.strategy == "failures" else None
        if placed is None:
            growth_map = self.tree.add_node(seed, strategy="random" if g.strategy == "failures" else g.strategy)
            new_weights = self.tree.get_weights()
        else:  # the new split starts where the failures are: fresh coordinates for the optimiser
            leaf, split = placed
            growth_map = self.tree.add_node_at(leaf, seed)
            weights, at = self.tree.get_weights(), node_offset(self.tree, leaf)
            weights[at:at + split.size] = split
            growth_map[at:at + split.size] = -1
            self.tree.set_weights(weights)
            new_weights = s.space.from_tree(self.tree, weights)
        s.growths += 1
        s.optimizer.grow(growth_map, new_weights)
        if g.cma == "reset":  # the thesis: a new search and a new best
            s.best = Candidate(seeds=s.best.seeds)
        else:  # the grown tree computes the same policy: its best is the old best
            s.best = replace(s.best, policy=self.tree.get_weights())
            self._save_size_best()
        s.stagnation, s.mean_average = Stagnation(), None  # a grown search is a new one
        self.evaluator.set_tree(self.tree)
        self.progress.note(f"grew to {self.tree.num_nodes} nodes ({self.tree.num_weights} weights)")

    def _failure_split(self) -> tuple[int, np.ndarray] | None:
        """Where the best policy (the tree's weights) fails: placement.failure_split on its own episodes."""
        s, g = self.state, self.config.growth
        played = self.evaluator.trajectories(self.tree, streams.draw(streams.failures(self.config.seed, s.growths),
                                                                      g.failure_episodes))
        s.env_steps += sum(e.steps for _, e in played)
        return failure_split(self.tree, played, g.failure_window)

    def _save_size_best(self) -> None:
        self.tree.reset_activation_counts()
        self.policy.save(self.run.size_policy(self.tree.num_nodes))

    def _save_best(self, best: Candidate, confirmed: bool = False) -> None:
        """`best` as its size's best, and as the run's if it beats it (or if `confirmed`, whatever came before)."""
        self.tree.set_weights(best.policy)
        self._save_size_best()
        if best.score > (-math.inf if confirmed else self.state.overall.score):
            self.state.overall = replace(best, policy=self.policy.to_dict())
            self.policy.save(self.run.best_policy)

    def _snapshot(self) -> TrainState:
        """The state as a checkpoint would hold it now."""
        self.state.tree = self.tree.to_dict()
        return copy.deepcopy(self.state)

    def _checkpoint(self, started: float) -> None:
        self.state.elapsed_s = time.monotonic() - started
        self.state.tree = self.tree.to_dict()
        self.run.save_checkpoint(self.state)


def train(config: Config, run_dir: Path, *, resume: bool = False, progress: Progress | None = None) -> Summary:
    return Trainer(config, run_dir, resume=resume, progress=progress).run_loop()
