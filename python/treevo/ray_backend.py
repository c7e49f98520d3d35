"""The Ray evaluation backend: persistent actors on a local Ray or on a cluster.

Each actor is an `EpisodeRunner` (an environment and a tree) that lives for
the whole run. The driver sends it the tree's structure only when the structure
changed since that actor last saw it (tracked by a version number). Per
generation every call carries the population and the seeds (past 100 KiB,
Ray's object store holds them, once), and the episodes (individual × seed,
as in the process pool) go out in chunks: large first, shrinking toward the
end so that the actors finish together, never shorter than what pays for a
call's fixed cost (from the episode time measured on the generation
before). Results come back by episode, so they do not depend on which actor
ran what.

Import this module only when the Ray backend is asked for: it needs the
optional `ray` package (`pip install .[ray]`).
"""

from __future__ import annotations

import logging
import os
import signal
import threading
import time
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
from .runner import (EpisodeRunner, Episodes, EpisodeSettings, EvaluationError, LocalProfiles, WorkerDeaths,
                     episode_error, episode_name)

# Chunks queued on one actor at a time: two hide the driver round trip (the
# next chunk is already there when one finishes).
IN_FLIGHT_PER_ACTOR = 2
# What one Ray call costs, driver and actor together, in seconds: chunks are
# sized so that calls stay a small share of a generation (measured in
# benchmarks/README.md, "Ray").
CALL_SECONDS = 0.002
# Ray's own limit for arguments sent with the call (max_direct_call_object_size).
INLINE_BYTES = 100 * 1024


def min_chunk(episode_seconds: float, episodes: int, actors: int) -> int:
    """The fewest episodes worth a call. Chunks of T seconds cost a generation of
    W seconds' work about CALL_SECONDS * W / (T * actors) in calls and T / 2 at
    its end, waiting for the last chunk: least at T = sqrt(2 * CALL_SECONDS * W / actors).
    1 before any episode was timed (``episode_seconds == 0``)."""
    if episode_seconds <= 0:
        return 1
    best = np.sqrt(2 * CALL_SECONDS * episode_seconds * episodes / actors)
    return max(1, round(best / episode_seconds))


def chunk_size(remaining: int, slots: int, fair_share: int, smallest: int) -> int:
    """Episodes in the next chunk, with `remaining` not yet handed out and
    `slots` calls in flight at once over all actors: guided self-scheduling
    (half of an even share of what remains, so chunks shrink toward the end),
    at least `smallest`, at most `fair_share` (an actor's even share of the
    generation) and never more than remain."""
    guided = -(-remaining // (2 * slots))
    return max(1, min(remaining, fair_share, max(smallest, guided)))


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
    # ray.init makes SIGTERM sys.exit in the driver, mid-call into Ray (it aborted there): the handler before
    # it goes back, so a batch scheduler's SIGTERM checkpoints the generation as with the other backends.
    sigterm = signal.getsignal(signal.SIGTERM)
    if address:
        ray.init(address=address, **quiet)
    else:
        ray.init(num_cpus=workers or os.cpu_count() or 1, **quiet)
    if threading.current_thread() is threading.main_thread() and sigterm is not None:
        signal.signal(signal.SIGTERM, sigterm)
    return True


class _RolloutActor:
    """One Ray actor: keeps its env and tree between generations."""

    def __init__(self, settings: EpisodeSettings) -> None:
        self._runner = EpisodeRunner(settings)
        self._version = -1

    def run(self, work: tuple[np.ndarray, list[int]], tasks: range, version: int,
            spec: dict[str, Any] | None) -> tuple[str, Any, float]:
        """Episodes `tasks` of the generation `work` (population, seeds):
        ("results", [(task, return, steps)], seconds) or ("error", message, 0)."""
        if spec is not None:
            self._runner.set_structure(spec)
            self._version = version
        if self._version != version:  # the driver's bookkeeping is wrong: never evaluate on a stale tree
            raise RuntimeError(f"actor holds tree version {self._version}, asked for {version} without its structure")
        population, seeds = work
        started = time.perf_counter()
        results = []
        for t in tasks:
            try:
                results.append(self._runner.task(population, seeds, t))
            except Exception:  # noqa: BLE001 - the same weights and seed would fail again: report, don't retry
                return "error", episode_error(t, seeds), 0.0
        return "results", results, time.perf_counter() - started

    def pid(self) -> int:
        return os.getpid()


# One CPU per actor, so Ray spreads them over cores and machines; no restarts
# by Ray itself: a dead actor is replaced by RayEvaluator, which knows which
# episodes it held.
_RemoteRolloutActor = ray.remote(num_cpus=1, max_restarts=0, max_task_retries=0)(_RolloutActor)


@dataclass
class _Actor:
    handle: Any
    version: int = -1  # structure version sent to this actor (-1: none yet)
    in_flight: dict[Any, range] = field(default_factory=dict)  # ObjectRef -> its episodes, in the order sent


class RayEvaluator(LocalProfiles):
    """Persistent Ray actors, one per worker, chunks of episodes handed to whichever has room.

    ``address == ""`` starts a private local Ray with ``workers`` CPUs (one per
    core when 0) and shuts it down on close(); otherwise it connects to the
    cluster at ``address`` (e.g. "auto" or "ray://head:10001"), where treevo
    must be installed on every node. If Ray is already initialised in this
    process, that connection is used as it is (and left open on close()).
    ``workers == 0`` means one actor per CPU of the cluster.

    An actor that dies is replaced and its episodes run again, so no
    generation is lost. An exception in an episode is raised here as an
    EvaluationError with the actor's traceback.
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
        self._spec: dict[str, Any] | None = None
        self._spec_ref: Any = None
        self._version = 0
        self._episode_seconds = 0.0  # mean over the last generation; 0: not measured yet
        self.restarts = 0
        self.calls = 0  # chunks sent, over the evaluator's life

    def _new_actor(self) -> _Actor:
        return _Actor(_RemoteRolloutActor.remote(self._settings))

    @property
    def workers(self) -> int:
        return len(self._actors)

    def set_tree(self, tree: Tree) -> None:
        # Put the structure in the object store once; every actor that needs
        # it fetches it from there (once per machine on a cluster).
        self._spec = tree.to_dict()
        self._observed_inputs = tree.inputs if self._settings.observe else None
        self._spec_ref = ray.put(self._spec)
        self._version += 1

    def _submit(self, actor: _Actor, work: Any, tasks: range) -> None:
        spec = self._spec_ref if actor.version != self._version else None
        ref = actor.handle.run.remote(work, tasks, self._version, spec)
        actor.version = self._version  # calls from one caller run in order: later ones see this structure
        actor.in_flight[ref] = tasks
        self.calls += 1

    def evaluate(self, population: np.ndarray, seeds: list[int]) -> Episodes:
        if self._spec_ref is None:
            raise RuntimeError("set_tree before evaluate")
        try:
            return self._evaluate(np.ascontiguousarray(population, dtype=np.float64), list(seeds))
        except BaseException:
            # Calls still in flight belong to this failed generation: forget them, so
            # that the next generation never collects their results. (An actor runs
            # calls in order, so the next generation's simply queue behind them.)
            for actor in self._actors:
                actor.in_flight.clear()
            raise

    def _evaluate(self, population: np.ndarray, seeds: list[int]) -> Episodes:
        n, k = len(population), len(seeds)
        total = n * k
        out = Episodes.empty(n, k, self._observed_inputs)
        # Small enough to travel with each call, as Ray would send it; larger, it
        # goes into the object store once, not once per call as Ray would put it.
        work: Any = (population, seeds)
        if population.nbytes > INLINE_BYTES:
            work = ray.put(work)
        actors = len(self._actors)
        fair_share = -(-total // actors)
        smallest = min_chunk(self._episode_seconds, total, actors)
        handed_out = 0
        redo: list[int] = []  # episodes of dead actors, run again one per call
        deaths = WorkerDeaths()  # of actors running the episode alone in a call
        done, busy = 0, 0.0
        while done < total:
            for _ in range(IN_FLIGHT_PER_ACTOR):  # round-robin: a first chunk for every actor, then a second
                for actor in self._actors:
                    if len(actor.in_flight) >= IN_FLIGHT_PER_ACTOR or not (redo or handed_out < total):
                        continue
                    if redo:
                        t = redo.pop()
                        self._submit(actor, work, range(t, t + 1))
                    else:
                        size = chunk_size(total - handed_out, actors * IN_FLIGHT_PER_ACTOR, fair_share, smallest)
                        self._submit(actor, work, range(handed_out, handed_out + size))
                        handed_out += size
            owner = {ref: actor for actor in self._actors for ref in actor.in_flight}
            [ref], _ = ray.wait(list(owner), num_returns=1)
            actor = owner[ref]
            try:
                kind, payload, seconds = ray.get(ref)
            except (RayActorError, ActorUnavailableError) as e:
                # Died (or its node did): everything it held is redone, one episode
                # per call, so that an episode that kills its actor is found out.
                # An actor runs its calls in order: the first one sent was running.
                running, *queued = actor.in_flight.values()
                self._replace(actor)  # first: the evaluator stays whole if this raises
                if len(running) == 1 and deaths.record(running[0]):
                    raise EvaluationError(f"{self._settings.env_id}: {episode_name(running[0], seeds)} took "
                                          f"down {WorkerDeaths.MAX_ATTEMPTS} actors; the last one: {e}") from e
                redo.extend(sorted((t for chunk in (running, *queued) for t in chunk), reverse=True))  # lowest first
                continue
            actor.in_flight.pop(ref)
            if kind == "error":  # deterministic: it would fail again, so it is raised, not retried
                raise EvaluationError(f"{self._settings.env_id}: {payload}")
            for result in payload:
                out.record(*result)
            done += len(payload)
            busy += seconds
        self._episode_seconds = busy / total
        return out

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
        self._close_profiler()
        if self._owns_ray and ray.is_initialized():
            ray.shutdown()
        self._owns_ray = False

    def __del__(self) -> None:
        if getattr(self, "_actors", None) or getattr(self, "_owns_ray", False):
            self.close()
