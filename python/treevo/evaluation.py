"""Evaluation backends: fitness of a population of weight vectors on shared episode seeds.

Every backend computes each individual's fitness from its weights and the seeds
alone, so a run is the same whichever backend evaluates it.
"""

from __future__ import annotations

import multiprocessing as mp
import os
from dataclasses import dataclass
from multiprocessing.connection import Connection, wait
from typing import Any, Protocol

import numpy as np

from ._core import Tree
from .envs import episode_limit, make_env, run_episode, shaping_for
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


class _Rollouts:
    """An environment and a tree in one process, evaluating weight vectors."""

    def __init__(self, settings: EpisodeSettings) -> None:
        self.env = make_env(settings.env_id)
        self.max_steps = episode_limit(self.env, settings.max_steps)
        self.shaping = shaping_for(settings.shaping)
        self.policy: Policy | None = None

    def set_structure(self, spec: dict[str, Any]) -> None:
        self.policy = Policy(Tree.from_dict(spec), self.env.action_space)

    def evaluate(self, weights: np.ndarray, seeds: list[int]) -> tuple[float, int]:
        assert self.policy is not None, "set_structure first"
        self.policy.tree.set_weights(weights)
        episodes = [run_episode(self.env, self.policy, s, self.max_steps, self.shaping) for s in seeds]
        return float(np.mean([e.ret for e in episodes])), sum(e.steps for e in episodes)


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


def _worker_main(conn: Connection, settings: EpisodeSettings) -> None:
    # Keeps its env and tree between generations; receives only the structure
    # when it changes, then weight vectors and seeds.
    rollouts = _Rollouts(settings)
    while True:
        message = conn.recv()
        if message is None:
            return
        kind, payload = message
        if kind == "structure":
            rollouts.set_structure(payload)
        else:
            index, weights, seeds = payload
            conn.send((index, *rollouts.evaluate(weights, seeds)))


class _Worker:
    def __init__(self, context: Any, settings: EpisodeSettings) -> None:
        self.conn, child = context.Pipe()
        self.process = context.Process(target=_worker_main, args=(child, settings), daemon=True)
        self.process.start()
        child.close()
        self.version = -1  # structure version this worker holds
        self.task: int | None = None  # individual in flight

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
    """Persistent local workers, one individual at a time to whichever is free.

    A worker that dies is replaced and its individual evaluated again, so no
    generation is lost.
    """

    def __init__(self, settings: EpisodeSettings, workers: int = 0) -> None:
        self._settings = settings
        self._context = mp.get_context("spawn")
        count = workers or os.cpu_count() or 1
        self._workers = [_Worker(self._context, settings) for _ in range(count)]
        self._spec: dict[str, Any] | None = None
        self._version = 0
        self.restarts = 0

    @property
    def workers(self) -> int:
        return len(self._workers)

    def set_tree(self, tree: Tree) -> None:
        self._spec = tree.to_dict()
        self._version += 1

    def _send(self, worker: _Worker, index: int, weights: np.ndarray, seeds: list[int]) -> None:
        if worker.version != self._version:
            worker.conn.send(("structure", self._spec))
            worker.version = self._version
        worker.conn.send(("evaluate", (index, weights, seeds)))
        worker.task = index

    def evaluate(self, population: np.ndarray, seeds: list[int]) -> Results:
        if self._spec is None:
            raise RuntimeError("set_tree before evaluate")
        n = len(population)
        fitness = np.empty(n)
        steps = np.zeros(n, dtype=np.int64)
        pending = list(range(n - 1, -1, -1))  # popped from the end: individual 0 first
        done = 0
        while done < n:
            for worker in self._workers:
                if worker.task is None and pending:
                    i = pending.pop()
                    try:
                        self._send(worker, i, population[i], seeds)
                    except (BrokenPipeError, OSError):
                        pending.append(i)
                        self._replace(worker)
            busy = {w.conn: w for w in self._workers if w.task is not None}
            sentinels = {w.process.sentinel: w for w in busy.values()}
            for ready in wait(list(busy) + list(sentinels)):
                worker = busy.get(ready) or sentinels[ready]
                if worker.task is None:
                    continue
                try:
                    if ready is worker.conn or worker.conn.poll():
                        index, f, s = worker.conn.recv()
                        fitness[index], steps[index] = f, s
                        worker.task = None
                        done += 1
                        continue
                except (EOFError, OSError):
                    pass
                pending.append(worker.task)  # died mid-task: do it again elsewhere
                self._replace(worker)
        return Results(fitness, steps)

    def _replace(self, worker: _Worker) -> None:
        worker.task = None
        worker.process.join(timeout=1)
        worker.conn.close()
        fresh = _Worker(self._context, self._settings)
        worker.__dict__.update(fresh.__dict__)
        self.restarts += 1

    def close(self) -> None:
        for worker in self._workers:
            worker.stop()
        self._workers = []

    def __del__(self) -> None:
        if getattr(self, "_workers", None):
            self.close()


def make_evaluator(backend: str, settings: EpisodeSettings, workers: int = 0, address: str = "") -> Evaluator:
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
    raise ValueError(f"unknown evaluation backend {backend!r}: expected 'serial', 'process' or 'ray'")
