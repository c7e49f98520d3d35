"""`treevo simplify`: a policy with fewer terms, scoring within a tolerance of the original.

A term is a weight that multiplies an input or, unless ``keep_biases``, the bias
of a split or of a linear or perceptron leaf (``Tree.weight_roles``; a constant
leaf's outputs are never removed); a term set to 0 is gone from the rules
`treevo show` prints. With ``substitute = "mean"`` (the default) a removed input term
is replaced by its input's mean over the original policy's episodes, folded into
its function's bias (the function keeps its average output and loses only the
input's variation: a lidar reading that hardly changes goes for free); with
``"zero"`` the term is simply dropped. Removal is greedy, the cheapest
first: each round plays the policy with each remaining term removed (one
population, all in parallel), then removes the cheapest 1, 2, 4, ... at once,
as many as keep the score at or above ``original - tolerance``. It stops when
even the cheapest single removal would fall below that floor. The score is the
mean raw return on ``episodes`` seeds drawn below 2^31 (the training range, so
never a held-out seed). An optional CMA-ES re-fit then tunes the weights that
are left (zeros stay zero) and is kept only if it scores higher.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from . import seeds
from ._core import Tree
from .evaluation import at_least, opened
from .envs import env_id_for
from .policy import Policy
from .search_space import observation_moments


@dataclass
class Simplified:
    policy: Policy
    original: float  # score of the given policy on the seeds
    score: float  # score of the simplified one, >= original - tolerance
    terms_before: int  # nonzero weights that multiply an input
    terms_after: int
    nonzero_before: int  # nonzero weights of every kind
    nonzero_after: int

    def text(self) -> str:
        return (f"input terms {self.terms_before} -> {self.terms_after}, nonzero weights {self.nonzero_before} -> "
                f"{self.nonzero_after}; score {self.original:.2f} -> {self.score:.2f}")


Remover = Callable[[np.ndarray, list[np.ndarray]], np.ndarray]


def _without(weights: np.ndarray, drops: list[np.ndarray]) -> np.ndarray:
    """One row per index set: `weights` with those entries zeroed."""
    rows = np.repeat(weights[None, :], len(drops), axis=0)
    for row, drop in zip(rows, drops):
        row[drop] = 0.0
    return rows


def substituting(tree: Tree, means: np.ndarray) -> Remover:
    """A remover that replaces each dropped input term w * x_i by w * means[i], in its function's
    bias. The tree folds it (one implementation of the weight layout): reading x - means moves
    w * means[i] out of a term's bias, so the change a set of terms makes is the fold of those
    terms alone minus the fold of nothing (which cancels what the fold does to an axis threshold)."""
    shift, ones = means.tolist(), [1.0] * means.size

    def without(weights: np.ndarray, drops: list[np.ndarray]) -> np.ndarray:
        dropped = np.zeros((len(drops), weights.size))
        for row, drop in zip(dropped, drops):
            row[drop] = weights[drop]
        rows = weights[None, :] - (tree.fold_input_scaling(dropped, shift, ones)
                                   - tree.fold_input_scaling(np.zeros_like(dropped), shift, ones))
        for row, drop in zip(rows, drops):
            row[drop] = 0.0  # exactly, whatever rounding left
        return rows

    return without


Ranking = Callable[[np.ndarray, np.ndarray], tuple[np.ndarray, dict[int, float]]]


def _remove_in_batches(weights: np.ndarray, removable: np.ndarray, rank: Ranking, floor: float,
                       score: Callable[[np.ndarray], np.ndarray], note: Callable[[str], None],
                       without: Remover) -> tuple[np.ndarray, float]:
    """Rounds of removal: `rank` orders the live terms (and may report sizes it already scored),
    then the first 1, 2, 4, ... of that order are played at once, in one population, and as many
    go as keep the score at or above `floor`. Stops when no size does."""
    w = weights.copy()
    current = float(score(w)[0])
    while True:
        live = np.flatnonzero(removable & (w != 0.0))
        if live.size == 0:
            return w, current
        order, scored = rank(w, live)
        if scored and max(scored.values()) < floor:
            return w, current
        sizes = [k for k in (2 ** j for j in range(32)) if k <= order.size and k not in scored]
        batch = score(without(w, [order[:k] for k in sizes])) if sizes else np.empty(0)
        scored.update(zip(sizes, batch.tolist()))
        passing = [k for k, s in scored.items() if s >= floor]
        if not passing:
            return w, current
        k = max(passing)
        w, current = without(w, [order[:k]])[0], float(scored[k])
        note(f"removed {k} term{'s' * (k > 1)}: {live.size - k} left, score {current:.2f} (floor {floor:.2f})")


def remove_by_effect(weights: np.ndarray, effects: np.ndarray, floor: float,
                     score: Callable[[np.ndarray], np.ndarray], note: Callable[[str], None] = lambda _: None,
                     without: Remover = _without) -> tuple[np.ndarray, float]:
    """Removal in a fixed order, the smallest effect first (``order = "effect"``; weights whose
    effect is inf are never removed). Where episodes are noisy (a walker's rare fall),
    single-removal scores are mostly noise and the cheapest-first order picks lucky ones; an
    effect size is not noisy, and a round costs a handful of candidates instead of one per term."""
    def rank(_w: np.ndarray, live: np.ndarray) -> tuple[np.ndarray, dict[int, float]]:
        return live[np.argsort(effects[live], kind="stable")], {}

    return _remove_in_batches(weights, np.isfinite(effects), rank, floor, score, note, without)


def remove_terms(weights: np.ndarray, terms: np.ndarray, floor: float, score: Callable[[np.ndarray], np.ndarray],
                 note: Callable[[str], None] = lambda _: None, without: Remover = _without
                 ) -> tuple[np.ndarray, float]:
    """Greedy removal (see the module docstring); the weights left and their score."""
    def rank(w: np.ndarray, live: np.ndarray) -> tuple[np.ndarray, dict[int, float]]:
        single = score(without(w, [np.array([i]) for i in live]))
        return live[np.argsort(-single, kind="stable")], {1: float(single.max())}  # cheapest removal first

    return _remove_in_batches(weights, terms, rank, floor, score, note, without)


def refit(weights: np.ndarray, current: float, generations: int, seed: int,
          score: Callable[[np.ndarray], np.ndarray], note: Callable[[str], None] = lambda _: None
          ) -> tuple[np.ndarray, float]:
    """CMA-ES on the nonzero weights from `weights`; the better of the re-fit and `weights`."""
    import cma

    free = np.flatnonzero(weights != 0.0)
    if generations == 0 or free.size < 2:  # pycma needs two dimensions
        return weights, current
    sigma0 = 0.1 * float(np.abs(weights[free]).mean())
    es = cma.CMAEvolutionStrategy(weights[free], sigma0, {"seed": seed + 1, "verbose": -9})
    best_w, best = weights, current
    for g in range(generations):
        points = np.asarray(es.ask())
        rows = np.zeros((len(points), weights.size))
        rows[:, free] = points
        scores = score(rows)
        es.tell(list(points), list(-scores))
        top = int(np.argmax(scores))
        if scores[top] > best:
            best_w, best = rows[top].copy(), float(scores[top])
        note(f"re-fit generation {g + 1}/{generations}: best {best:.2f}")
    return best_w, best


SUBSTITUTES = ("mean", "zero")
ORDERS = ("score", "effect")


def _effects(tree: Tree, weights: np.ndarray, stds: np.ndarray) -> np.ndarray:
    """|w| x std of its input for each input term (what it moves its function's value by,
    typically); inf for every other weight, which this order never removes. The tree's fold
    scales each term by its own input's std (the weight layout stays in C++)."""
    scaled = tree.fold_input_scaling(weights, [0.0] * stds.size, stds.tolist())
    return np.where(tree.input_terms(), np.abs(scaled), np.inf)


def check_tolerance(tolerance: float) -> None:
    """The score a simplification may lose: a finite number >= 0 (simplify's, prune's)."""
    if not (np.isfinite(tolerance) and tolerance >= 0):
        raise ValueError(f"tolerance: expected a finite number >= 0, got {tolerance}")


def simplify(policy: Policy, env_id: str | None, episodes: int, tolerance: float, *, seed: int = 0,
             refit_generations: int = 0, keep_biases: bool = False, substitute: str = "mean",
             order: str = "score", workers: int = 0, note: Callable[[str], None] = lambda _: None) -> Simplified:
    env_id = env_id_for(policy, env_id)
    at_least(1, episodes=episodes)
    check_tolerance(tolerance)
    at_least(0, refit_generations=refit_generations)
    if substitute not in SUBSTITUTES:
        raise ValueError(f"substitute: expected one of {', '.join(SUBSTITUTES)}, got {substitute!r}")
    if order not in ORDERS:
        raise ValueError(f"order: expected one of {', '.join(ORDERS)}, got {order!r}")
    tree, on = policy.tree, seeds.draw(seeds.simplify(seed), episodes)
    # Observation sums ride along (observe=True) for the means a removed term is replaced by.
    with opened(env_id, workers, observe=True) as evaluator:
        evaluator.set_tree(tree)
        weights, roles = tree.get_weights(), tree.weight_roles()
        played = evaluator.evaluate(weights[None, :], on)
        original = float(played.raw_returns.mean())
        floor = original - tolerance
        means, stds = observation_moments(played.observation_sums())
        without = substituting(tree, means) if substitute == "mean" else _without
        def score(rows: np.ndarray) -> np.ndarray:  # the mean raw return of each row of weights
            return evaluator.evaluate(np.atleast_2d(rows), on).raw_returns.mean(axis=1)

        if order == "effect":
            w, current = remove_by_effect(weights, _effects(tree, weights, stds), floor, score, note, without)
        else:
            w, current = remove_terms(weights, roles == 0 if keep_biases else roles <= 1, floor, score, note,
                                      without)
        w, current = refit(w, current, refit_generations, seed, score, note)
    simplified = Policy.from_dict(policy.to_dict())
    simplified.tree.set_weights(w)
    simplified.tree.reset_activation_counts()
    inputs = roles == 0
    return Simplified(simplified, original, current, int(np.count_nonzero(inputs & (weights != 0))),
                      int(np.count_nonzero(inputs & (w != 0))), int(np.count_nonzero(weights)),
                      int(np.count_nonzero(w)))
