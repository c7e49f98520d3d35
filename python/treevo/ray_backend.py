"""The Ray evaluation backend: persistent actors on a local Ray or on a cluster.

Each actor is a `_Rollouts` (an environment and a tree) that lives for the
whole run. The driver sends it the tree's structure only when the structure
changed since that actor last saw it (tracked by a version number), then
(weights, seeds) per individual; results come back by individual index, so
they do not depend on which actor ran what, and the fitness values equal the
serial backend's.

Import this module only when the Ray backend is asked for: it needs the
optional `ray` package (`pip install .[ray]`).
"""

from __future__ import annotations

import logging
import os
import warnings
from dataclasses import dataclass, field
from typing import Any

import numpy as np

try:
    import ray
    from ray.exceptions import ActorUnavailableError, RayActorError
except ModuleNotFoundError as e:  # pragma: no cover - exercised only without ray
    raise ModuleNotFoundError(
        "the 'ray' evaluation backend needs Ray: install with `pip install .[ray]` (or `pip install 'ray>=2.9'`)",
        name=e.name,
    ) from e

from ._core import Tree
from .evaluation import EpisodeSettings, EvaluationError, Results, _Rollouts

# Individuals queued on one actor at a time. Two hide the driver round trip
# (the next individual is already there when one finishes) while keeping the
# balance dynamic: a slow actor holds at most one individual back.
IN_FLIGHT_PER_ACTOR = 2
# An individual whose evaluation has taken down this many actors is not a
# flaky machine but a failure to report (e.g. the env cannot be built there).
MAX_ATTEMPTS = 3


def init_ray(workers: int = 0, address: str = "") -> bool:
    """Connect to Ray as RayEvaluator does; False (and nothing done) if already connected.

    ``address == ""`` starts a local Ray with ``workers`` CPUs (one per core when 0).
    """
    if ray.is_initialized():
        return False
    # Usage statistics would phone home: a training run has no business on the network.
    os.environ.setdefault("RAY_USAGE_STATS_ENABLED", "0")
    # Ray binds to the machine's routable address, or falls back to loopback
    # (with one warning from its C++ side) when there is none: a local Ray
    # needs no network.
    quiet = dict(include_dashboard=False, log_to_driver=False, ignore_reinit_error=True,
                 logging_level=logging.WARNING)
    if address:
        ray.init(address=address, **quiet)
    else:
        ray.init(num_cpus=workers or os.cpu_count() or 1, **quiet)
    return True


class _RolloutActor:
    """One Ray actor: keeps its env and tree between generations."""

    def __init__(self, settings: EpisodeSettings) -> None:
        self._rollouts = _Rollouts(settings)
        self._version = -1

    def evaluate(
        self, index: int, weights: np.ndarray, seeds: list[int], version: int, spec: dict[str, Any] | None
    ) -> tuple[int, float, int]:
        if spec is not None:
            self._rollouts.set_structure(spec)
            self._version = version
        if self._version != version:  # the driver's bookkeeping is wrong: never evaluate on a stale tree
            raise RuntimeError(f"actor holds tree version {self._version}, asked for {version} without its structure")
        return (index, *self._rollouts.evaluate(weights, seeds))

    def pid(self) -> int:
        return os.getpid()


# One CPU per actor, so Ray spreads them over cores and machines; no restarts
# by Ray itself: a dead actor is replaced by RayEvaluator, which knows which
# individuals it held.
_RemoteRolloutActor = ray.remote(num_cpus=1, max_restarts=0, max_task_retries=0)(_RolloutActor)


@dataclass
class _Actor:
    handle: Any
    version: int = -1  # structure version sent to this actor (-1: none yet)
    in_flight: dict[Any, int] = field(default_factory=dict)  # ObjectRef -> individual index


class RayEvaluator:
    """Persistent Ray actors, one per worker, individuals handed to whichever has room.

    ``address == ""`` starts a private local Ray with ``workers`` CPUs (one per
    core when 0) and shuts it down on close(); otherwise it connects to the
    cluster at ``address`` (e.g. "auto" or "ray://head:10001"), where treevo
    must be installed on every node. If Ray is already initialised in this
    process, that connection is used as it is (and left open on close()).
    ``workers == 0`` means one actor per CPU of the cluster.

    An actor that dies is replaced and its individuals evaluated again, so no
    generation is lost.
    """

    def __init__(self, settings: EpisodeSettings, workers: int = 0, address: str = "") -> None:
        self._settings = settings
        self._owns_ray = init_ray(workers, address)
        cpus = int(ray.cluster_resources().get("CPU", 0))
        count = workers or max(1, cpus)
        if count > cpus:  # each actor takes a CPU: the extra ones start only once the cluster has more
            warnings.warn(f"evaluation.workers = {count} but the Ray cluster has {cpus} CPUs: the actors beyond "
                          "them, and so the generations, wait until CPUs are added", stacklevel=2)
        self._actors = [self._new_actor() for _ in range(count)]
        self._spec_ref: Any = None
        self._version = 0
        self.restarts = 0

    def _new_actor(self) -> _Actor:
        return _Actor(_RemoteRolloutActor.remote(self._settings))

    @property
    def workers(self) -> int:
        return len(self._actors)

    def set_tree(self, tree: Tree) -> None:
        # Put the structure in the object store once; every actor that needs
        # it fetches it from there (once per machine on a cluster).
        self._spec_ref = ray.put(tree.to_dict())
        self._version += 1

    def _submit(self, actor: _Actor, index: int, weights: np.ndarray, seeds: list[int]) -> None:
        spec = self._spec_ref if actor.version != self._version else None
        ref = actor.handle.evaluate.remote(index, weights, seeds, self._version, spec)
        actor.version = self._version  # calls from one caller run in order: later ones see this structure
        actor.in_flight[ref] = index

    def evaluate(self, population: np.ndarray, seeds: list[int]) -> Results:
        if self._spec_ref is None:
            raise RuntimeError("set_tree before evaluate")
        try:
            return self._evaluate(population, seeds)
        except BaseException:
            # Calls still in flight belong to this failed generation: forget them, so
            # that the next generation never collects their results. (An actor runs
            # calls in order, so the next generation's simply queue behind them.)
            for actor in self._actors:
                actor.in_flight.clear()
            raise

    def _evaluate(self, population: np.ndarray, seeds: list[int]) -> Results:
        n = len(population)
        fitness = np.empty(n)
        steps = np.zeros(n, dtype=np.int64)
        pending = list(range(n - 1, -1, -1))  # popped from the end: individual 0 first
        attempts = [0] * n
        done = 0
        while done < n:
            for actor in self._actors:
                while pending and len(actor.in_flight) < IN_FLIGHT_PER_ACTOR:
                    i = pending.pop()
                    self._submit(actor, i, population[i], seeds)
            owner = {ref: actor for actor in self._actors for ref in actor.in_flight}
            [ref], _ = ray.wait(list(owner), num_returns=1)
            actor = owner[ref]
            index = actor.in_flight.pop(ref)
            try:
                _, f, s = ray.get(ref)
            except (RayActorError, ActorUnavailableError) as e:
                # Died (or its node did): everything it held is redone on a fresh actor.
                lost = [index, *actor.in_flight.values()]
                for i in lost:
                    attempts[i] += 1
                    if attempts[i] >= MAX_ATTEMPTS:
                        raise EvaluationError(f"{self._settings.env_id}: individual {i}: {MAX_ATTEMPTS} actors died "
                                              f"evaluating it; the last one: {e}") from e
                pending.extend(sorted(lost, reverse=True))  # redone first
                self._replace(actor)
                continue
            fitness[index], steps[index] = f, s
            done += 1
        return Results(fitness, steps)

    def _replace(self, actor: _Actor) -> None:
        ray.kill(actor.handle, no_restart=True)  # in case it is only unreachable, not dead
        self._actors[self._actors.index(actor)] = self._new_actor()
        self.restarts += 1

    def close(self) -> None:
        for actor in self._actors:
            try:
                ray.kill(actor.handle, no_restart=True)
            except Exception:  # already gone, or Ray shut down under us: nothing left to free
                pass
        self._actors = []
        if self._owns_ray and ray.is_initialized():
            ray.shutdown()
        self._owns_ray = False

    def __del__(self) -> None:
        if getattr(self, "_actors", None) or getattr(self, "_owns_ray", False):
            self.close()
