"""Evaluation backends: fitness of a population of weight vectors on shared episode seeds.

Every backend computes each individual's fitness from its weights and the seeds
alone, so a run is the same whichever backend evaluates it.
"""

from __future__ import annotations

import multiprocessing as mp
import os
import time
from collections import Counter, deque
from dataclasses import dataclass
from multiprocessing.connection import Connection, wait
from typing import Any, Protocol

import numpy as np

from ._core import Tree, native_env_ids, native_population
from .envs import episode_limit, make_env, run_episode, shaping_for
from .native_envs import is_native
from .policy import Policy


@dataclass(frozen=True)
class EpisodeSettings:
    """What a worker needs to build its environment once."""

    env_id: str
    max_steps: int
    shaping: str = "none"


@dataclass
class Results:
    fitness: np.ndarray  # mean (shaped) return per individual
    steps: np.ndarray  # env steps per individual, over all its episodes


class Evaluator(Protocol):
    def set_tree(self, tree: Tree) -> None:
        """The structure the next weight vectors belong to (after a growth too)."""

    def evaluate(self, population: np.ndarray, seeds: list[int]) -> Results: ...

    def close(self) -> None: ...


def mean_return(returns: list[float] | np.ndarray) -> float:
    """An individual's fitness from its episode returns in seed order; every backend uses this."""
    return float(np.mean(returns))


class _Rollouts:
    """An environment and a tree in one process, evaluating weight vectors."""

    def __init__(self, settings: EpisodeSettings) -> None:
        self.env = make_env(settings.env_id)
        self.max_steps = episode_limit(self.env, settings.max_steps)
        self.shaping = shaping_for(settings.shaping)
        self.policy: Policy | None = None

    def set_structure(self, spec: dict[str, Any]) -> None:
        self.policy = Policy(Tree.from_dict(spec), self.env.action_space)

    def episode(self, weights: np.ndarray, seed: int) -> tuple[float, int]:
        """One episode's (shaped) return and length."""
        assert self.policy is not None, "set_structure first"
        self.policy.tree.set_weights(weights)
        e = run_episode(self.env, self.policy, seed, self.max_steps, self.shaping)
        return e.ret, e.steps

    def evaluate(self, weights: np.ndarray, seeds: list[int]) -> tuple[float, int]:
        """An individual's fitness and env steps over all `seeds`."""
        episodes = [self.episode(weights, s) for s in seeds]
        return mean_return([r for r, _ in episodes]), sum(n for _, n in episodes)


class SerialEvaluator:
    def __init__(self, settings: EpisodeSettings) -> None:
        self._rollouts = _Rollouts(settings)

    def set_tree(self, tree: Tree) -> None:
        self._rollouts.set_structure(tree.to_dict())

    def evaluate(self, population: np.ndarray, seeds: list[int]) -> Results:
        out = [self._rollouts.evaluate(w, seeds) for w in population]
        return Results(np.array([f for f, _ in out]), np.array([s for _, s in out], dtype=np.int64))

    def close(self) -> None:
        self._rollouts.env.close()


def runs_natively(settings: EpisodeSettings) -> bool:
    """Whether the episodes can run entirely in C++: a native ``treevo/`` id, and
    no shaping (a shaping hook is Python, called per step)."""
    return settings.shaping == "none" and is_native(settings.env_id)


class NativeEvaluator:
    """Whole populations in C++ (``_core.native_population``) on a thread pool with
    the GIL released: the path for ``treevo/`` ids, with no Python per step.

    Its fitness values are the step-by-step Python path's for the same weights
    and seeds, bit for bit, whatever the thread count.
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

    def evaluate(self, population: np.ndarray, seeds: list[int]) -> Results:
        if self._tree is None:
            raise RuntimeError("set_tree before evaluate")
        fitness, steps = native_population(self._tree, self._settings.env_id, population, seeds,
                                           self._settings.max_steps, self.threads)
        return Results(fitness, steps)

    def close(self) -> None:
        self._tree = None


def _worker_main(conn: Connection, settings: EpisodeSettings) -> None:
    # Keeps its env and tree between generations; receives only the structure
    # when it changes, then (task, weights, seed) per episode.
    rollouts = _Rollouts(settings)
    while True:
        message = conn.recv()
        if message is None:
            return
        kind, payload = message
        if kind == "structure":
            rollouts.set_structure(payload)
        else:
            task, weights, seed = payload
            started = time.perf_counter()
            ret, steps = rollouts.episode(weights, seed)
            conn.send((task, ret, steps, time.perf_counter() - started))


# Episodes queued on one worker at a time. A second one hides the round trip
# to the parent (the next episode is already in the pipe when one finishes:
# about a millisecond when the parent must wait for a core the workers hold),
# but commits that episode to this worker, so a long one may wait while another
# worker idles. So two only while episodes are short (the previous
# generation's mean below SHORT_EPISODE_S: LunarLander's, CartPole's) and
# fewer episodes than workers are not yet all that is left; one otherwise
# (BipedalWalker's walks of 1 600 steps).
IN_FLIGHT_PER_WORKER = 2
SHORT_EPISODE_S = 0.02
# An episode that has taken down this many workers is not bad luck but a
# failure to report (e.g. the env cannot be built in a worker).
MAX_ATTEMPTS = 3


class _Worker:
    def __init__(self, context: Any, settings: EpisodeSettings) -> None:
        self.conn, child = context.Pipe()
        self.process = context.Process(target=_worker_main, args=(child, settings), daemon=True)
        self.process.start()
        child.close()
        self.version = -1  # structure version this worker holds
        self.tasks: list[int] = []  # episodes in flight, in the order the worker runs them

    def stop(self) -> None:
        try:
            self.conn.send(None)
        except (BrokenPipeError, OSError):
            pass
        self.process.join(timeout=5)
        if self.process.is_alive():
            self.process.kill()
        self.conn.close()


class ProcessEvaluator:
    """Persistent local workers, balanced by episode: each episode (individual ×
    seed) goes to whichever worker has room, so a generation waits at most one
    episode for its slowest worker.

    A worker that dies is replaced and its episodes run again, so no generation
    is lost.
    """

    def __init__(self, settings: EpisodeSettings, workers: int = 0) -> None:
        self._settings = settings
        self._context = mp.get_context("spawn")
        count = workers or os.cpu_count() or 1
        self._workers = [_Worker(self._context, settings) for _ in range(count)]
        self._spec: dict[str, Any] | None = None
        self._version = 0
        self.restarts = 0
        self._mean_episode_s = 0.0  # compute time per episode in the last generation

    @property
    def workers(self) -> int:
        return len(self._workers)

    def set_tree(self, tree: Tree) -> None:
        self._spec = tree.to_dict()
        self._version += 1

    def _send(self, worker: _Worker, task: int, weights: np.ndarray, seed: int) -> None:
        if worker.version != self._version:
            worker.conn.send(("structure", self._spec))
            worker.version = self._version
        worker.conn.send(("episode", (task, weights, seed)))
        worker.tasks.append(task)

    def evaluate(self, population: np.ndarray, seeds: list[int]) -> Results:
        if self._spec is None:
            raise RuntimeError("set_tree before evaluate")
        n, k = len(population), len(seeds)
        returns = np.empty((n, k))
        lengths = np.zeros((n, k), dtype=np.int64)
        pending = deque(range(n * k))  # task t: individual t // k on seed t % k
        failures: Counter[int] = Counter()

        def replace(worker: _Worker) -> None:
            lost = self._replace(worker)
            failures.update(lost)
            for t in lost:
                if failures[t] >= MAX_ATTEMPTS:
                    raise RuntimeError(
                        f"the episode of individual {t // k} on seed {seeds[t % k]} took down {MAX_ATTEMPTS} "
                        f"workers (the last exited with code {worker.process.exitcode}); run it with "
                        "evaluation.backend = 'serial' to see the error")
            pending.extendleft(reversed(lost))  # first in line again

        depth = IN_FLIGHT_PER_WORKER if self._mean_episode_s < SHORT_EPISODE_S else 1
        compute_s = 0.0
        done = 0
        while done < n * k:
            for worker in list(self._workers):
                while pending and (not worker.tasks or (len(worker.tasks) < depth
                                                        and len(pending) > len(self._workers))):
                    t = pending.popleft()
                    try:
                        self._send(worker, t, population[t // k], seeds[t % k])
                    except (BrokenPipeError, OSError):
                        pending.appendleft(t)
                        replace(worker)
                        break
            busy = [w for w in self._workers if w.tasks]
            ready = set(wait([w.conn for w in busy] + [w.process.sentinel for w in busy]))
            for worker in busy:
                if worker.conn not in ready and worker.process.sentinel not in ready:
                    continue
                try:  # results first: a worker may have sent some before it died
                    while worker.tasks and worker.conn.poll():
                        t, ret, length, seconds = worker.conn.recv()
                        worker.tasks.remove(t)
                        returns.flat[t], lengths.flat[t] = ret, length
                        compute_s += seconds
                        done += 1
                except (EOFError, OSError):
                    replace(worker)
                    continue
                if worker.process.sentinel in ready:
                    replace(worker)
        self._mean_episode_s = compute_s / (n * k)
        fitness = np.array([mean_return(row) for row in returns])
        return Results(fitness, lengths.sum(axis=1))

    def _replace(self, worker: _Worker) -> list[int]:
        """A fresh worker in a dead one's place; the episodes the dead one left unfinished."""
        worker.process.join(timeout=1)
        worker.conn.close()
        self._workers[self._workers.index(worker)] = _Worker(self._context, self._settings)
        self.restarts += 1
        return worker.tasks

    def close(self) -> None:
        for worker in self._workers:
            worker.stop()
        self._workers = []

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
