"""Staged confirmation: a generation's few episodes may have been lucky, so before a run stops on its
target the best sample (`confirm_best`) and the optimiser's mean (`confirm_mean`; with `mean_average`,
its moving average) play `confirm_episodes` fresh ones, scored by their mean raw return (shaping only
guides the search); with `confirm_stage`, in stages, a candidate below the target so far dropping out.
"""

from __future__ import annotations

import math

import numpy as np

from .config import Config
from .evaluation import Evaluator
from .search import Candidate


def plays_mean(config: Config, optimizer_kind: str) -> bool:
    """Whether the optimiser's mean plays each generation and each confirmation (rwg's "mean" is
    its best guess, not an estimate of its own)."""
    budget = config.budget
    return (budget.target is not None and budget.confirm_mean and budget.confirm_episodes > 0
            and optimizer_kind != "rwg")


def due(config: Config, best: float, mean: float, final: bool) -> bool:
    """Whether a confirmation plays: the best sample (with `confirm_best`) or the mean reached the
    target, or the run stops short of it (`final`) and keeps the better of the two."""
    budget = config.budget
    reached = max(best if budget.confirm_best else -math.inf, mean)
    return budget.target is not None and (final or reached >= budget.target)


def moving_average(average: np.ndarray | None, latest: np.ndarray, decay: float) -> np.ndarray | None:
    """One generation's step of the mean's moving average (`mean_average`, in tree weights: a
    normaliser update changes the optimiser's coordinates, not the policies they stand for)."""
    if decay == 0:
        return average
    return latest if average is None else decay * average + (1 - decay) * latest


def play(evaluator: Evaluator, candidates: dict[str, np.ndarray], seeds: list[int], target: float,
         stage: int) -> tuple[Candidate, int, str]:
    """The named candidates' weights on `seeds`, in stages of `stage` (0: all at once). The one
    that stayed in longest wins, the better mean among those, the first on a tie: its score, its
    weights and the seeds it played; with the env steps played and a note of every score."""
    weights = list(candidates.values())
    returns: list[list[float]] = [[] for _ in weights]
    playing, steps = list(range(len(weights))), 0
    stage = stage or len(seeds)
    for start in range(0, len(seeds), stage):
        if start:
            playing = [i for i in playing if np.mean(returns[i]) >= target]
            if not playing:
                break
        played = evaluator.evaluate(np.stack([weights[i] for i in playing]), seeds[start:start + stage])
        steps += played.steps
        for i, row in zip(playing, played.raw_returns):
            returns[i].extend(row.tolist())
    scores = [float(np.mean(r)) for r in returns]
    pick = max(range(len(weights)), key=lambda i: (len(returns[i]), scores[i], -i))
    note = ", ".join(f"{name} scored {score:.1f} on {len(r)}" for name, score, r in zip(candidates, scores, returns))
    return Candidate(scores[pick], weights[pick], seeds[:len(returns[pick])]), steps, note + " fresh episodes"
