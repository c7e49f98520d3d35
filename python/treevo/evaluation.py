"""Evaluation backends: a generation's episodes, played where the config says.

Every backend returns the same :class:`~treevo.runner.Episodes` for the same
weights and seeds (each episode depends on its weights and seed alone), so a
run is the same whichever backend evaluates it. Each also gives activation
profiles (``profile``), the episodes that decide where a tree grows, and
trajectories (``trajectories``), the states a tree acts in (refine's pairing
and split labels).
"""

from __future__ import annotations

import contextlib
import ctypes
import multiprocessing as mp
import os
import signal
import threading
from collections.abc import Iterator
from concurrent.futures import ProcessPoolExecutor, as_completed, wait
from concurrent.futures.process import BrokenProcessPool
from typing import Any, Protocol

import numpy as np

from ._core import Tree, native_env_ids, native_population, native_rollouts
from .envs import Episode, env_id_for, env_spaces
from .native_envs import is_native
from .policy import Policy
from .runner import (EpisodeRunner, Episodes, EpisodeSettings, EvaluationError, LocalProfiles, WorkerDeaths,
                     episode_error, episode_name)

__all__ = ["Evaluator", "NativeEvaluator", "ProcessEvaluator", "SerialEvaluator", "evaluate", "make_evaluator",
           "opened"]


class Evaluator(Protocol):
    def set_tree(self, tree: Tree) -> None:
        """The structure the next weight vectors belong to (after a growth too)."""

    def evaluate(self, population: np.ndarray, seeds: list[int]) -> Episodes:
        """Every row of `population` on every seed."""

    def profile(self, tree: Tree, seeds: list[int]) -> Episodes:
        """`tree` itself (structure and weights) on each seed, in this process, so
        that its activation counts grow: where a tree acts, for a growth."""

    def trajectories(self, tree: Tree, seeds: list[int]) -> list[tuple[list[np.ndarray], Episode]]:
        """`tree` (structure and weights) on each seed, unshaped: the states it acted in and the
        episode, in seed order; the same as ``envs.trajectories`` in this process, bit for bit."""

    def replays(self, tree: Tree, seed: int, actions: list[int], branches: list[tuple[int, int]]) -> list[Episode]:
        """The episode of `tree` on `seed` once per branch (t, b), unshaped: `actions[:t]`, action
        `b`, then the tree's own; in branch order, the same as ``envs.replayed_episode`` here."""

    def close(self) -> None: ...


class SerialEvaluator(LocalProfiles):
    """Every episode in this process, one after the other, all in LocalProfiles' runner."""

    def __init__(self, settings: EpisodeSettings) -> None:
        self._settings, self._has_tree = settings, False
        self._runner = self._local()  # made at once: an env that cannot be built is said here

    def set_tree(self, tree: Tree) -> None:
        self._runner.set_structure(tree.to_dict())
        self._has_tree = True

    def evaluate(self, population: np.ndarray, seeds: list[int]) -> Episodes:
        if not self._has_tree:
            raise RuntimeError("set_tree before evaluate")
        return self._runner.play(np.ascontiguousarray(population, dtype=np.float64), list(seeds))

    def close(self) -> None:
        self._close_profiler()


def runs_natively(settings: EpisodeSettings) -> bool:
    """Whether the episodes can run entirely in C++: a native ``treevo/`` id (every env.shaping is C++'s)."""
    return is_native(settings.env_id)


class NativeEvaluator(LocalProfiles):
    """Whole populations in C++ (``_core.native_population``) on a thread pool with
    the GIL released: the path for ``treevo/`` ids, with no Python per step.

    Its episodes are the step-by-step Python path's for the same weights and
    seeds, bit for bit, whatever the thread count. Trajectories (states are
    Python's business) play in this process.
    """

    def __init__(self, settings: EpisodeSettings, threads: int = 0) -> None:
        if not runs_natively(settings):
            raise ValueError(f"{settings.env_id!r} cannot run natively: expected treevo/ and one of "
                             f"{list(native_env_ids())}")
        self._settings = settings
        self._shaped = settings.shaping != "none"  # then the env's own returns come back beside the shaped
        self.threads = threads or os.cpu_count() or 1
        self._tree: Tree | None = None

    def set_tree(self, tree: Tree) -> None:
        self._tree = Tree.from_dict(tree.to_dict())  # a snapshot: the trainer keeps changing its own

    def evaluate(self, population: np.ndarray, seeds: list[int]) -> Episodes:
        if self._tree is None:
            raise RuntimeError("set_tree before evaluate")
        sums = (np.zeros((len(population), len(seeds), 1 + 2 * self._tree.inputs))
                if self._settings.observe else None)
        raw = np.zeros((len(population), len(seeds))) if self._shaped else None
        try:
            returns, lengths = native_population(self._tree, self._settings.env_id, population, seeds,
                                                 self._settings.max_steps, self.threads, sums, self._settings.shaping, raw)
        except ValueError as e:
            # The arguments are this class's own; what fails is an episode (a
            # non-finite observation), which the message names with env and seed.
            raise EvaluationError(str(e)) from e
        return Episodes(returns, lengths, returns if raw is None else raw, sums)

    def profile(self, tree: Tree, seeds: list[int]) -> Episodes:
        raw = np.zeros(len(seeds)) if self._shaped else None
        returns, lengths = native_rollouts(tree, self._settings.env_id, seeds, self._settings.max_steps,
                                           self._settings.shaping, raw)
        return Episodes(returns[None, :], lengths[None, :], (returns if raw is None else raw)[None, :])

    def close(self) -> None:
        self._tree = None
        self._close_profiler()


# A pool worker's own state: its settings (from the initializer), and the
# runner and structure version it made from them on first use.
_worker_settings: EpisodeSettings | None = None
_worker_runner: EpisodeRunner | None = None
_worker_version = -1


@contextlib.contextmanager
def _ctrl_c_ignored() -> Iterator[None]:
    """SIGINT ignored in this process meanwhile, so that a worker spawned now ignores it from
    birth: an ignored signal stays ignored across exec, and Python then installs no handler.
    Ctrl-C reaches the whole process group, and a worker still importing when it came (slow
    under load) printed a KeyboardInterrupt traceback before its initializer could ignore it.
    Kept to the spawn itself (milliseconds), so that the parent does not miss a Ctrl-C."""
    if threading.current_thread() is not threading.main_thread():  # only it may set handlers
        yield
        return
    previous = signal.signal(signal.SIGINT, signal.SIG_IGN)
    try:
        yield
    finally:
        signal.signal(signal.SIGINT, previous)


class _WorkerProcess(mp.context.SpawnProcess):
    """A spawned worker that ignores Ctrl-C from birth; the parent ignores it only while it spawns."""

    def start(self) -> None:
        with _ctrl_c_ignored():
            super().start()


class _WorkerContext(mp.context.SpawnContext):
    Process = _WorkerProcess


def _die_with(parent: int) -> None:
    """On Linux, this worker is killed when the process that started it dies, however it dies (kill -9
    included), so that no worker outlives its trainer; elsewhere the pool's own shutdown is all there is."""
    try:
        ctypes.CDLL(None).prctl(1, signal.SIGKILL)  # PR_SET_PDEATHSIG
    except (OSError, AttributeError):
        return
    if os.getppid() != parent:  # it died before the above took effect
        os._exit(1)


def _worker_init(settings: EpisodeSettings, parent: int) -> None:
    _die_with(parent)
    # Ctrl-C reaches the whole process group: the parent alone handles it (it
    # finishes the generation and checkpoints, train.py), so a worker neither
    # dies mid-episode nor prints a KeyboardInterrupt traceback. (_WorkerProcess
    # spawns it ignoring SIGINT already, except from a thread other than the main
    # one, which may not touch signal handlers: this covers that case.)
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    global _worker_settings
    _worker_settings = settings


def _runner() -> EpisodeRunner:
    """The worker's runner, built on first use: here, not in the initializer, so that an env
    that cannot be built says why in the parent."""
    global _worker_runner
    assert _worker_settings is not None, "the pool's initializer sets the settings"
    if _worker_runner is None:
        try:
            _worker_runner = EpisodeRunner(_worker_settings)
        except Exception as e:  # noqa: BLE001 - raised in the parent
            raise EvaluationError(f"the worker could not set up {_worker_settings.env_id!r}: "
                                  f"{type(e).__name__}: {e}") from None
    return _worker_runner


def _worker_chunk(version: int, spec: dict[str, Any], population: np.ndarray, seeds: list[int],
                  tasks: list[int]) -> list[tuple]:
    """Episodes `tasks` of a generation in a pool worker, which keeps its env and
    tree between calls and rebuilds the tree only when the structure changed."""
    global _worker_version
    runner = _runner()
    if _worker_version != version:
        runner.set_structure(spec)
        _worker_version = version
    results = []
    for t in tasks:
        try:
            results.append(runner.task(population, seeds, t))
        except Exception:  # noqa: BLE001 - the same weights and seed would fail again: report, don't retry
            raise EvaluationError(episode_error(t, seeds)) from None
    return results


def _worker_played(method: str, spec: dict[str, Any], *args: Any) -> list:
    """The runner's ``trajectories`` or ``replays`` of a tree (structure and weights) in a pool
    worker, each trajectory's states as one array (cheaper to send)."""
    played = getattr(_runner(), method)(Tree.from_dict(spec), *args)
    if method == "replays":
        return played
    return [(np.asarray(states, dtype=np.float64).reshape(-1, spec["inputs"]), e) for states, e in played]


class ProcessEvaluator(LocalProfiles):
    """Local worker processes: a ``concurrent.futures.ProcessPoolExecutor``
    whose workers keep their env and tree between generations. A generation's
    episodes (individual × seed) go out in a few chunks per worker.

    A worker that dies breaks the executor: a fresh one takes its place and the
    episodes not yet reported run again. If a worker dies again, the rest run
    one at a time, so that a death is charged to the episode that caused it;
    the ``WorkerDeaths.MAX_ATTEMPTS``-th on one episode is an EvaluationError.
    An exception in a worker (the env cannot be built, an episode raises) is
    raised here, with its traceback.
    """

    CHUNKS_PER_WORKER = 4  # enough to even out episodes of unequal length, few enough to cost little

    def __init__(self, settings: EpisodeSettings, workers: int = 0) -> None:
        self._settings = settings
        self.workers = workers or os.cpu_count() or 1
        self._executor: ProcessPoolExecutor | None = self._start()
        self._spec: dict[str, Any] | None = None
        self._version = 0
        self.restarts = 0

    def _start(self) -> ProcessPoolExecutor:
        return ProcessPoolExecutor(self.workers, _WorkerContext(), _worker_init, (self._settings, os.getpid()))

    def set_tree(self, tree: Tree) -> None:
        self._spec = tree.to_dict()
        self._observed_inputs = tree.inputs if self._settings.observe else None
        self._version += 1

    def evaluate(self, population: np.ndarray, seeds: list[int]) -> Episodes:
        if self._spec is None:
            raise RuntimeError("set_tree before evaluate")
        if self._executor is None:
            raise RuntimeError("the evaluator is closed")
        population = np.ascontiguousarray(population, dtype=np.float64)
        seeds = list(seeds)
        out = Episodes.empty(len(population), len(seeds), self._observed_inputs)
        left = self._play(population, seeds, list(range(out.returns.size)), out)  # task t: individual t // k, seed t % k
        if left:  # a worker died (rare): the rest runs on a fresh pool
            self._restart()
            left = self._play(population, seeds, left, out)
        deaths = WorkerDeaths()
        while left:  # it died again: each episode left runs alone, so that a death is charged to its own
            self._restart()  # the pool is broken here, and only here
            while left and not self._play(population, seeds, left[:1], out):
                left.pop(0)
            if left and deaths.record(left[0]):
                self.close()
                raise EvaluationError(
                    f"{self._settings.env_id}: {episode_name(left[0], seeds)} took down "
                    f"{WorkerDeaths.MAX_ATTEMPTS} workers in a row, running alone; run it with "
                    "evaluation.backend = 'serial' to see why")
        return out

    def _chunks(self, items: list) -> list[list]:
        """`items` in a few chunks per worker, in order."""
        size = max(1, -(-len(items) // (self.workers * self.CHUNKS_PER_WORKER)))
        return [items[i:i + size] for i in range(0, len(items), size)]

    def _play(self, population: np.ndarray, seeds: list[int], tasks: list[int], out: Episodes) -> list[int]:
        """`tasks` on the pool, in a few chunks per worker, recorded in `out`; the tasks
        not reported because a worker died (the pool is then broken)."""
        assert self._executor is not None
        try:
            futures = {self._executor.submit(_worker_chunk, self._version, self._spec, population, seeds, chunk):
                       chunk for chunk in self._chunks(tasks)}
        except BrokenProcessPool:  # a worker died between generations
            return tasks
        left: list[int] = []
        error: EvaluationError | None = None
        for future in as_completed(futures):  # every chunk ends before anything is raised
            try:
                for result in future.result():
                    out.record(*result)
            except BrokenProcessPool:
                left += futures[future]
            except EvaluationError as e:  # deterministic: it would fail again, so it is raised, not retried
                error = error or e
        if error is not None:
            if left:
                self._restart()  # the pool stays usable after the error
            raise EvaluationError(f"{self._settings.env_id}: {error}") from None
        return sorted(left)

    def trajectories(self, tree: Tree, seeds: list[int]) -> list[tuple[list[np.ndarray], Episode]]:
        """The episodes in a few chunks per worker. If a worker dies, the pool is replaced and
        every chunk plays again, in ``WorkerDeaths.MAX_ATTEMPTS`` attempts at most; an episode
        that raises is an EvaluationError with the worker's traceback (it would raise again)."""
        seeds, spec = list(seeds), tree.to_dict()
        chunks = self._gathered([(_worker_played, "trajectories", spec, chunk) for chunk in self._chunks(seeds)],
                                f"the trajectories of {len(seeds)} seeds")
        return [(list(states), e) for chunk in chunks for states, e in chunk]

    def replays(self, tree: Tree, seed: int, actions: list[int], branches: list[tuple[int, int]]) -> list[Episode]:
        """The branches in a few chunks per worker; a worker's death and an episode that raises
        are handled as in ``trajectories``."""
        spec, actions = tree.to_dict(), list(actions)
        chunks = self._gathered([(_worker_played, "replays", spec, seed, actions, chunk)
                                 for chunk in self._chunks(list(branches))],
                                f"the {len(branches)} replays of the episode on seed {seed}")
        return [e for chunk in chunks for e in chunk]

    def _gathered(self, calls: list[tuple], what: str) -> list:
        """Each call's (function, *arguments) result from the pool, in order. If a worker dies, the
        pool is replaced and every call runs again, in ``WorkerDeaths.MAX_ATTEMPTS`` attempts at most;
        an exception in a worker is an EvaluationError with its traceback (it would raise again)."""
        if self._executor is None:
            raise RuntimeError("the evaluator is closed")
        for _ in range(WorkerDeaths.MAX_ATTEMPTS):
            try:
                futures = [self._executor.submit(*call) for call in calls]
            except BrokenProcessPool:  # a worker died since the last call
                self._restart()
                continue
            wait(futures)  # every chunk ends before anything is raised, as in evaluate
            try:
                return [f.result() for f in futures]
            except BrokenProcessPool:
                self._restart()
            except EvaluationError as e:  # an episode raised (it would again), or the env could not be built
                raise EvaluationError(str(e)) from None
        raise EvaluationError(f"{self._settings.env_id}: {what} took down {WorkerDeaths.MAX_ATTEMPTS} workers in a row")

    def _restart(self) -> None:
        """A fresh executor in a broken one's place."""
        assert self._executor is not None
        self._executor.shutdown(wait=True, cancel_futures=True)
        self._executor = self._start()
        self.restarts += 1

    def close(self) -> None:
        if self._executor is not None:
            self._executor.shutdown(wait=True, cancel_futures=True)
            self._executor = None
        self._close_profiler()

    def __del__(self) -> None:
        if getattr(self, "_executor", None) is not None:
            self.close()


def make_evaluator(backend: str, settings: EpisodeSettings, workers: int = 0, address: str = "") -> Evaluator:
    """The evaluator for a backend. Episodes that can run natively (`runs_natively`)
    always do, on `workers` threads (one for 'serial'): the C++ path is far
    faster than any pool of Python workers, and gives the same numbers."""
    if backend not in ("serial", "process", "ray"):
        raise ValueError(f"unknown evaluation backend {backend!r}: expected 'serial', 'process' or 'ray'")
    if workers < 0:
        raise ValueError(f"workers: expected at least 0 (0: one per core), got {workers}")
    if runs_natively(settings):
        return NativeEvaluator(settings, 1 if backend == "serial" else workers)
    if backend == "serial":
        return SerialEvaluator(settings)
    if backend == "process":
        return ProcessEvaluator(settings, workers)
    if backend == "ray":
        try:  # imported only here: Ray is an optional extra
            from .ray_backend import RayEvaluator
        except ModuleNotFoundError as e:
            if e.name is None or e.name.split(".")[0] != "ray":
                raise
            raise ValueError(
                "evaluation.backend = 'ray' needs the Ray package: install with `pip install .[ray]` "
                "(or `pip install 'ray>=2.9'`), or use 'process' (local cores)"
            ) from None
        return RayEvaluator(settings, workers, address)
    raise AssertionError(backend)  # checked above


def at_least(least: int | float, **values: int | float) -> None:
    """A ValueError naming the first parameter below `least` (the command line says its flag)."""
    for name, value in values.items():
        if value < least:
            raise ValueError(f"{name}: expected at least {least}, got {value}")


@contextlib.contextmanager
def opened(env_id: str, workers: int = 1, *, observe: bool = False, max_steps: int | None = None
           ) -> Iterator[Evaluator]:
    """The tools' evaluator, closed on leaving: `workers` processes (1: this one; 0: one per core), natively for
    a ``treevo/`` id; unshaped episodes within the env's time limit (and `max_steps`); an unknown id said here."""
    env_spaces(env_id)  # an unknown id is said here, not by every worker
    settings = EpisodeSettings(env_id, max_steps or EpisodeSettings.max_steps, observe=observe)
    evaluator = make_evaluator("serial" if workers == 1 else "process", settings, workers)
    try:
        yield evaluator
    finally:
        evaluator.close()


def evaluate(policy: Policy, seeds: list[int], *, env_id: str | None = None, workers: int = 1,
             max_steps: int | None = None) -> Episodes:
    """`policy` once on each seed, unshaped: returns and lengths in seed order (1-D), the same on every backend;
    `env_id` defaults to the policy's, `workers` and `max_steps` as for `opened`."""
    with opened(env_id_for(policy, env_id), workers, max_steps=max_steps) as evaluator:
        evaluator.set_tree(policy.tree)
        played = evaluator.evaluate(policy.tree.get_weights()[None, :], list(seeds))
    return Episodes(played.returns[0], played.lengths[0], played.raw_returns[0])
