"""Playing a generation's episodes: what every evaluation backend shares.

A generation is a population of weight vectors (individuals) and a list of
episode seeds; every individual plays every seed. Backends return the
per-episode returns and lengths as (individuals × seeds) arrays
(:class:`Episodes`), and :func:`fitness` turns them into one number per
individual, in one place, so every backend gives the same fitness.
"""

from __future__ import annotations

import traceback
from collections import Counter
from dataclasses import dataclass
from typing import Any

import numpy as np

from ._core import Tree
from .envs import Episode, episode_limit, make_env, replayed_episode, run_episode, shaping_for, trajectories
from .policy import Policy


@dataclass(frozen=True)
class EpisodeSettings:
    """What a worker needs to build its environment once."""

    env_id: str
    max_steps: int = 10**9  # beyond any registered time limit, which then applies (envs.episode_limit)
    shaping: str = "none"
    observe: bool = False  # record each episode's observation sums (for a normaliser)


@dataclass
class Episodes:
    """A generation's episodes: row i is individual i, column k seed k (`evaluate`'s: one policy's, 1-D)."""

    returns: np.ndarray  # float64, the (shaped) return of each episode
    lengths: np.ndarray  # int64, the env steps of each episode
    raw_returns: np.ndarray  # float64, the env's own return of each episode (returns, unless shaped)
    # Each episode's observation sums, (individuals, seeds, 1 + 2 * inputs):
    # count, sum and sum of squares of every input acted on; None unless observed.
    observations: np.ndarray | None = None

    @classmethod
    def empty(cls, individuals: int, seeds: int, inputs: int | None = None) -> Episodes:
        sums = None if inputs is None else np.zeros((individuals, seeds, 1 + 2 * inputs))
        shape = (individuals, seeds)
        return cls(np.zeros(shape), np.zeros(shape, dtype=np.int64), np.zeros(shape), sums)

    def record(self, task: int, ret: float, steps: int, raw: float, sums: np.ndarray | None) -> None:
        """Episode `task` (individual ``task // seeds``, seed ``task % seeds``) as a worker reported it."""
        self.returns.flat[task], self.lengths.flat[task], self.raw_returns.flat[task] = ret, steps, raw
        if self.observations is not None:
            self.observations.reshape(-1, self.observations.shape[-1])[task] = sums

    @property
    def steps(self) -> int:
        return int(self.lengths.sum())

    def observation_sums(self) -> np.ndarray:
        """The observation sums (count, sums, squares) over every episode; needs observations."""
        assert self.observations is not None, "episodes played without observe=True"
        return self.observations.reshape(-1, self.observations.shape[-1]).sum(axis=0)


def fitness(episodes: Episodes) -> np.ndarray:
    """Each individual's fitness: its mean return over the generation's seeds."""
    return episodes.returns.mean(axis=1)


class EvaluationError(RuntimeError):
    """Episodes that could not be evaluated: a worker's exception, or workers
    that keep dying on the same episode. Names the episode (individual and seed)."""


def episode_name(task: int, seeds: list[int]) -> str:
    """Task ``t`` of a generation is individual ``t // len(seeds)`` on seed ``t % len(seeds)``."""
    return f"the episode of individual {task // len(seeds)} on seed {seeds[task % len(seeds)]}"


def episode_error(task: int, seeds: list[int]) -> str:
    """What a worker reports when an episode raised (call it in the handler): the episode and the traceback."""
    return f"{episode_name(task, seeds)} raised:\n{traceback.format_exc()}"


class WorkerDeaths:
    """Deaths of workers (pool processes, Ray actors) per episode under way.

    A death that recurs on the same episode is not bad luck but that episode
    killing its worker: the ``MAX_ATTEMPTS``-th stops the evaluation with an
    error instead of a retry. Episode -1 stands for deaths before any episode.
    """

    MAX_ATTEMPTS = 3

    def __init__(self) -> None:
        self._deaths: Counter[int] = Counter()

    def record(self, episode: int) -> bool:
        """Count a death during `episode`; True once it has reached MAX_ATTEMPTS."""
        self._deaths[episode] += 1
        return self._deaths[episode] >= self.MAX_ATTEMPTS


class EpisodeRunner:
    """An environment and a tree in one process, playing episodes of weight vectors."""

    def __init__(self, settings: EpisodeSettings) -> None:
        self.env_id = settings.env_id
        self.env = make_env(settings.env_id)
        self.max_steps = episode_limit(self.env, settings.max_steps)
        self.shaping = shaping_for(settings.shaping)
        self.observe = settings.observe
        self.policy: Policy | None = None

    @property
    def inputs(self) -> int | None:
        """The observation width when episodes are observed, else None (for Episodes.empty)."""
        assert self.policy is not None, "set_structure first"
        return self.policy.tree.inputs if self.observe else None

    def set_structure(self, spec: dict[str, Any]) -> None:
        self.policy = Policy(Tree.from_dict(spec), self.env.action_space)

    def episode(self, weights: np.ndarray, seed: int) -> tuple[float, int, float, np.ndarray | None]:
        """One episode's (shaped) return, length, raw return and observation sums (None unless observed)."""
        assert self.policy is not None, "set_structure first"
        self.policy.tree.set_weights(weights)
        sums = None if self.inputs is None else np.zeros(1 + 2 * self.inputs)
        e = run_episode(self.env, self.policy, seed, self.max_steps, self.shaping, observations=sums)
        return e.ret, e.steps, e.raw_return, sums

    def task(self, population: np.ndarray, seeds: list[int], task: int) -> tuple:
        """(task, return, length, raw return, sums) of a generation's episode `task`: individual
        ``task // len(seeds)`` on seed ``task % len(seeds)`` (as `episode_name` names it)."""
        individual, seed = divmod(task, len(seeds))
        return (task, *self.episode(population[individual], seeds[seed]))

    def play(self, population: np.ndarray, seeds: list[int]) -> Episodes:
        """Every individual on every seed, in this process; an episode that raises (a broken
        env, a NaN observation) is an EvaluationError named as the pool's workers name it."""
        out = Episodes.empty(len(population), len(seeds), self.inputs)
        for t in range(len(population) * len(seeds)):
            try:
                out.record(*self.task(population, seeds, t))
            except Exception as e:
                raise EvaluationError(f"{self.env_id}: {episode_error(t, seeds)}") from e
        return out

    def profile(self, tree: Tree, seeds: list[int]) -> Episodes:
        """`tree` itself (its structure and weights) on each seed, so that its activation counts grow."""
        policy = Policy(tree, self.env.action_space)
        out = Episodes.empty(1, len(seeds))
        for k, seed in enumerate(seeds):
            e = run_episode(self.env, policy, seed, self.max_steps, self.shaping)
            out.record(k, e.ret, e.steps, e.raw_return, None)
        return out

    def trajectories(self, tree: Tree, seeds: list[int]) -> list[tuple[list[np.ndarray], Episode]]:
        """`tree` (its structure and weights) on each seed, unshaped: the states it acted in and the
        episode; an episode that raises is an EvaluationError that names the env and seed."""
        policy, played = Policy(tree.copy(), self.env.action_space), []
        for seed in seeds:
            try:
                played += trajectories(self.env, policy, [seed], self.max_steps)
            except Exception as e:
                raise EvaluationError(f"{self.env_id}: the episode on seed {seed} raised:\n"
                                      f"{traceback.format_exc()}") from e
        return played

    def replays(self, tree: Tree, seed: int, actions: list[int], branches: list[tuple[int, int]]
                ) -> list[Episode]:
        """The episode on `seed` replayed once per branch (t, b): `actions[:t]`, then action `b`,
        then `tree`'s own actions (refine's rollout labels); an episode that raises is an
        EvaluationError that names the env, seed and branch."""
        policy, played = Policy(tree.copy(), self.env.action_space), []
        for t, b in branches:
            try:
                played.append(replayed_episode(self.env, policy, seed, [*actions[:t], b], self.max_steps))
            except Exception as e:
                raise EvaluationError(f"{self.env_id}: the episode on seed {seed} with action {b} at step {t} "
                                      f"raised:\n{traceback.format_exc()}") from e
        return played

    def close(self) -> None:
        self.env.close()


class LocalProfiles:
    """``profile``, ``trajectories`` and ``replays`` for a backend whose episodes run elsewhere:
    profiles are rare (a growth, the end of a run) and count on the tree that
    acts, so they run here, in an EpisodeRunner made on first use; so do
    trajectories and replays, unless the backend plays them itself."""

    _settings: EpisodeSettings
    _profiler: EpisodeRunner | None = None

    def _local(self) -> EpisodeRunner:
        if self._profiler is None:
            self._profiler = EpisodeRunner(self._settings)
        return self._profiler

    def profile(self, tree: Tree, seeds: list[int]) -> Episodes:
        return self._local().profile(tree, list(seeds))

    def trajectories(self, tree: Tree, seeds: list[int]) -> list[tuple[list[np.ndarray], Episode]]:
        return self._local().trajectories(tree, seeds)

    def replays(self, tree: Tree, seed: int, actions: list[int], branches: list[tuple[int, int]]) -> list[Episode]:
        return self._local().replays(tree, seed, actions, branches)

    def _close_profiler(self) -> None:
        if self._profiler is not None:
            self._profiler.close()
            self._profiler = None
