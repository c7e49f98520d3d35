"""Evaluation backends: a generation's episodes, played where the config says.

Every backend returns the same :class:`~treevo.runner.Episodes` for the same
weights and seeds (each episode depends on its weights and seed alone), so a
run is the same whichever backend evaluates it. Each also gives activation
profiles (``profile``), the episodes that decide where a tree grows.
"""

from __future__ import annotations

import multiprocessing as mp
import os
import signal
from multiprocessing.connection import Connection, wait
from typing import Any, Protocol

import numpy as np

from ._core import Tree, claim_next, native_env_ids, native_population, native_rollouts
from .native_envs import is_native
from .runner import (EpisodeRunner, Episodes, EpisodeSettings, EvaluationError, LocalProfiles, WorkerDeaths,
                     episode_error, episode_name)

__all__ = ["Evaluator", "NativeEvaluator", "ProcessEvaluator", "SerialEvaluator", "make_evaluator"]


class Evaluator(Protocol):
    def set_tree(self, tree: Tree) -> None:
        """The structure the next weight vectors belong to (after a growth too)."""

    def evaluate(self, population: np.ndarray, seeds: list[int]) -> Episodes:
        """Every row of `population` on every seed."""

    def profile(self, tree: Tree, seeds: list[int]) -> Episodes:
        """`tree` itself (structure and weights) on each seed, in this process, so
        that its activation counts grow: where a tree acts, for a growth."""

    def close(self) -> None: ...


class SerialEvaluator:
    """Every episode in this process, one after the other."""

    def __init__(self, settings: EpisodeSettings) -> None:
        self._runner = EpisodeRunner(settings)
        self._has_tree = False

    def set_tree(self, tree: Tree) -> None:
        self._runner.set_structure(tree.to_dict())
        self._has_tree = True

    def evaluate(self, population: np.ndarray, seeds: list[int]) -> Episodes:
        if not self._has_tree:
            raise RuntimeError("set_tree before evaluate")
        return self._runner.play(np.ascontiguousarray(population, dtype=np.float64), list(seeds))

    def profile(self, tree: Tree, seeds: list[int]) -> Episodes:
        return self._runner.profile(tree, list(seeds))

    def close(self) -> None:
        self._runner.close()


def runs_natively(settings: EpisodeSettings) -> bool:
    """Whether the episodes can run entirely in C++: a native ``treevo/`` id, and
    no shaping (a shaping hook is Python, called per step)."""
    return settings.shaping == "none" and is_native(settings.env_id)


class NativeEvaluator:
    """Whole populations in C++ (``_core.native_population``) on a thread pool with
    the GIL released: the path for ``treevo/`` ids, with no Python per step.

    Its episodes are the step-by-step Python path's for the same weights and
    seeds, bit for bit, whatever the thread count.
    """

    def __init__(self, settings: EpisodeSettings, threads: int = 0) -> None:
        if not runs_natively(settings):
            raise ValueError(f"{settings.env_id!r} with shaping {settings.shaping!r} cannot run natively: "
                             f"expected treevo/ and one of {list(native_env_ids())}, and shaping 'none'")
        self._settings = settings
        self.threads = threads or os.cpu_count() or 1
        self._tree: Tree | None = None

    def set_tree(self, tree: Tree) -> None:
        self._tree = Tree.from_dict(tree.to_dict())  # a snapshot: the trainer keeps changing its own

    def evaluate(self, population: np.ndarray, seeds: list[int]) -> Episodes:
        if self._tree is None:
            raise RuntimeError("set_tree before evaluate")
        sums = (np.zeros((len(population), len(seeds), 1 + 2 * self._tree.inputs))
                if self._settings.observe else None)
        try:
            returns, lengths = native_population(self._tree, self._settings.env_id, population, seeds,
                                                 self._settings.max_steps, self.threads, sums)
        except ValueError as e:
            # The arguments are this class's own; what fails is an episode (a
            # non-finite observation), which the message names with env and seed.
            raise EvaluationError(str(e)) from e
        return Episodes(returns, lengths, returns, sums)  # never shaped: raw returns are the returns

    def profile(self, tree: Tree, seeds: list[int]) -> Episodes:
        returns, lengths = native_rollouts(tree, self._settings.env_id, seeds, self._settings.max_steps)
        return Episodes(returns[None, :], lengths[None, :], returns[None, :])

    def close(self) -> None:
        self._tree = None


def _worker_main(conn: Connection, settings: EpisodeSettings, slot: int, counter: Any, running: Any) -> None:
    # Keeps its env and tree between generations; receives the structure only
    # when it changes, then per generation the weights and seeds of all the
    # episodes, and takes episodes one at a time from the shared counter until
    # none are left. `running[slot]` names the episode it is in, so that the
    # parent knows which one was under way if this process dies.
    # Ctrl-C reaches the whole process group: the parent alone handles it
    # (it finishes the generation and checkpoints, train.py), so a worker
    # neither dies mid-episode nor prints a KeyboardInterrupt traceback.
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    claimed, current = np.frombuffer(counter, dtype=np.int64), np.frombuffer(running, dtype=np.int64)
    try:
        runner = EpisodeRunner(settings)
    except Exception as e:  # noqa: BLE001 - reported to the parent, which raises it
        conn.send(("error", f"the worker could not set up {settings.env_id!r}: {type(e).__name__}: {e}"))
        return
    while True:
        message = conn.recv()
        if message is None:
            return
        kind, payload = message
        if kind == "structure":
            runner.set_structure(payload)
            continue
        conn.send(_take_episodes(runner, claimed, current, slot, *payload))


def _take_episodes(runner: EpisodeRunner, claimed: np.ndarray, current: np.ndarray, slot: int, population: np.ndarray,
                   seeds: list[int], tasks: range | list[int]) -> tuple[str, Any]:
    """Episodes from the shared counter until none are left; the message for the parent."""
    results = []
    try:
        while (i := claim_next(claimed)) < len(tasks):
            t = current[slot] = tasks[i]
            results.append(runner.task(population, seeds, t))
    except Exception:  # noqa: BLE001 - the same weights and seed would fail again: report, don't retry
        return "error", episode_error(t, seeds)
    finally:
        current[slot] = -1
    return "results", results


class _Worker:
    def __init__(self, context: Any, settings: EpisodeSettings, slot: int, counter: Any, running: Any) -> None:
        self.conn, child = context.Pipe()
        self.process = context.Process(target=_worker_main, args=(child, settings, slot, counter, running),
                                       daemon=True)
        self.process.start()
        child.close()
        self.slot = slot
        self.version = -1  # structure version this worker holds

    def stop(self) -> None:
        try:
            self.conn.send(None)
        except (BrokenPipeError, OSError):
            pass
        self.process.join(timeout=5)
        if self.process.is_alive():
            self.process.kill()
        self.conn.close()


class ProcessEvaluator(LocalProfiles):
    """Persistent local workers that share out the episodes (individual × seed)
    themselves: each takes the next one from a counter in shared memory
    (``_core.claim_next``) whenever it finishes one. The parent sends one
    message per worker per generation and receives one back, so it neither
    balances episode by episode nor competes with the workers for the cores;
    a generation waits at most one episode for its slowest worker.

    A worker that dies is replaced and the episodes it had not reported are
    run again, so no generation is lost. An exception in a worker (the env
    cannot be built, an episode raises) is raised here, with its traceback.
    """

    def __init__(self, settings: EpisodeSettings, workers: int = 0) -> None:
        self._settings = settings
        self._context = mp.get_context("spawn")
        count = workers or os.cpu_count() or 1
        # Inherited by every worker at its start, replacements included.
        self._counter = self._context.RawArray("q", 1)
        self._running = self._context.RawArray("q", count)
        self._claimed = np.frombuffer(self._counter, dtype=np.int64)
        self._current = np.frombuffer(self._running, dtype=np.int64)
        self._current[:] = -1
        self._workers = [self._start(slot) for slot in range(count)]
        self._spec: dict[str, Any] | None = None
        self._version = 0
        self.restarts = 0

    def _start(self, slot: int) -> _Worker:
        return _Worker(self._context, self._settings, slot, self._counter, self._running)

    @property
    def workers(self) -> int:
        return len(self._workers)

    def set_tree(self, tree: Tree) -> None:
        self._spec = tree.to_dict()
        self._observed_inputs = tree.inputs if self._settings.observe else None
        self._version += 1

    def evaluate(self, population: np.ndarray, seeds: list[int]) -> Episodes:
        if self._spec is None:
            raise RuntimeError("set_tree before evaluate")
        if not self._workers:
            raise RuntimeError("the evaluator is closed")
        population = np.ascontiguousarray(population, dtype=np.float64)
        out = Episodes.empty(len(population), len(seeds), self._observed_inputs)
        tasks: range | list[int] = range(out.returns.size)  # task t: individual t // k on seed t % k
        deaths = WorkerDeaths()
        while tasks:
            reported = self._round(population, list(seeds), tasks, out, deaths)
            tasks = [t for t in tasks if t not in reported]
        return out

    def _round(self, population: np.ndarray, seeds: list[int], tasks: range | list[int], out: Episodes,
               deaths: WorkerDeaths) -> set[int]:
        """Every worker takes `tasks` from the counter until none are left; the tasks reported."""
        self._claimed[0] = 0  # no worker is claiming: each has reported or died
        waiting: list[_Worker] = []
        dead: list[_Worker] = []
        for worker in self._workers:
            try:
                if worker.version != self._version:
                    worker.conn.send(("structure", self._spec))
                    worker.version = self._version
                worker.conn.send(("episodes", (population, seeds, tasks)))
                waiting.append(worker)
            except (BrokenPipeError, OSError):
                dead.append(worker)
        reported: set[int] = set()
        error: str | None = None
        while waiting:
            ready = set(wait([w.conn for w in waiting] + [w.process.sentinel for w in waiting]))
            for worker in [w for w in waiting if w.conn in ready or w.process.sentinel in ready]:
                try:  # a message first: a worker may have sent its results just before it died
                    message = worker.conn.recv() if worker.conn.poll() else None
                except (EOFError, OSError):  # it died: the pipe's end is closed
                    message = None
                if message is None:
                    if worker.process.sentinel in ready or not worker.process.is_alive():
                        waiting.remove(worker)
                        dead.append(worker)
                    continue
                kind, payload = message
                waiting.remove(worker)
                if kind == "error":  # deterministic: it would fail again, so it is raised, not retried
                    error = error or payload
                    continue
                for result in payload:
                    out.record(*result)
                    reported.add(result[0])
        for worker in dead:
            self._replace(worker, seeds, deaths)
        if error is not None:  # raised once every worker is idle again, so the pool stays usable
            raise EvaluationError(f"{self._settings.env_id}: {error}")
        return reported

    def _replace(self, worker: _Worker, seeds: list[int], deaths: WorkerDeaths) -> None:
        """A fresh worker in a dead one's place; counts the death against the episode it was running."""
        worker.process.join(timeout=1)
        worker.conn.close()
        episode = int(self._current[worker.slot])
        if deaths.record(episode):
            n = WorkerDeaths.MAX_ATTEMPTS
            what = (f"{episode_name(episode, seeds)} took down {n} workers" if episode >= 0 else
                    f"{n} workers died before they took an episode")
            self.close()
            raise EvaluationError(f"{self._settings.env_id}: {what} (the last exited with code "
                               f"{worker.process.exitcode}); run it with evaluation.backend = 'serial' to see why")
        self._current[worker.slot] = -1
        self._workers[self._workers.index(worker)] = self._start(worker.slot)
        self.restarts += 1

    def close(self) -> None:
        for worker in self._workers:
            worker.stop()
        self._workers = []
        self._close_profiler()

    def __del__(self) -> None:
        if getattr(self, "_workers", None):
            self.close()


def make_evaluator(backend: str, settings: EpisodeSettings, workers: int = 0, address: str = "") -> Evaluator:
    """The evaluator for a backend. Episodes that can run natively (`runs_natively`)
    always do, on `workers` threads (one for 'serial'): the C++ path is far
    faster than any pool of Python workers, and gives the same numbers."""
    if backend not in ("serial", "process", "ray"):
        raise ValueError(f"unknown evaluation backend {backend!r}: expected 'serial', 'process' or 'ray'")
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
