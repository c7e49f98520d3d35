"""The coordinates the optimiser searches in, and the tree weights a point stands for.

The optimiser's vector and the tree's flat weights can differ by two affine
maps, each folded exactly into the weights by the C++ tree (so a saved policy is
a plain tree that every reader runs, and what is saved is what was evaluated):

- **centred leaves** (box actions, linear and constant leaves): a leaf output
  of 0 stands for the centre of the box and [-1, 1] for [low, high], instead of
  [0, 1]; weights near zero then mean "no torque", not "every motor at -1";
- **observation normalisation**: every split and leaf reads (x - mean) / std,
  with mean and std over every observation the run's population acted on so
  far, updated between generations (ARS's "V2"); an input whose std is below
  1e-7 reads 0.

Without either, a point is the tree's weights themselves. ``zero_terms`` (``tree.keep_zeros``)
marks tree weights (input terms and biases, the terms `treevo simplify` removes) that are 0 in
every tree the space makes: zeroed in the point (so a marked input term moves no bias through
the normaliser's fold) and again after the folds (which move biases); the search keeps those
coordinates, but they have no effect.
"""

from __future__ import annotations

import numpy as np

from ._core import Tree
from .runner import Episodes

MIN_STD = 1e-7  # inputs that hardly vary are read as 0 rather than blown up


def observation_moments(sums: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Each input's mean and std from observation sums laid out as (count, sums, squares)."""
    n = (sums.size - 1) // 2
    count = max(float(sums[0]), 1.0)
    mean = sums[1:1 + n] / count
    return mean, np.sqrt(np.maximum(sums[1 + n:] / count - mean**2, 0.0))


class SearchSpace:
    zero_terms: np.ndarray | None = None  # a class default, so checkpoints from before it still load

    def __init__(self, inputs: int, centre_leaves: bool, normalize: bool,
                 zero_terms: np.ndarray | None = None) -> None:
        self.centre_leaves = centre_leaves
        self.normalize = normalize
        self.sums = np.zeros(1 + 2 * inputs)  # count, sum and sum of squares of each input
        if zero_terms is not None:
            self.zero_terms = np.asarray(zero_terms, dtype=bool)

    def shift_and_scale(self) -> tuple[np.ndarray, np.ndarray]:
        """(mean, 1 / std) of the observations so far; (0, 1) before any."""
        n = (self.sums.size - 1) // 2
        if self.sums[0] < 2:
            return np.zeros(n), np.ones(n)
        mean, std = observation_moments(self.sums)
        scale = np.divide(1.0, std, out=np.zeros(n), where=std >= MIN_STD)
        return mean, scale

    def to_tree(self, tree: Tree, points: np.ndarray) -> np.ndarray:
        """The tree weights (one row per point) for points of this space, in `tree`'s structure."""
        weights = np.asarray(points, dtype=np.float64)
        if self.zero_terms is not None:  # before the folds too: a marked input term must not move a bias
            weights = np.where(self.zero_terms, 0.0, weights)
        if self.centre_leaves:
            weights = tree.fold_leaf_outputs(weights, 0.5, 0.5)
        if self.normalize:
            weights = tree.fold_input_scaling(weights, *self.shift_and_scale())
        if self.zero_terms is not None:
            weights = np.where(self.zero_terms, 0.0, weights)
        return weights

    def from_tree(self, tree: Tree, weights: np.ndarray) -> np.ndarray:
        """The point for a tree's weights (to start from a policy): the inverse of `to_tree`, except
        that a term on an input read as 0 (std below MIN_STD) is lost, with its part of the bias."""
        points = np.array(weights, dtype=np.float64)
        if self.normalize:
            # x = (z + mean * scale) * std, z the normalised input: the same functions of z.
            mean, scale = self.shift_and_scale()
            std = np.divide(1.0, scale, out=np.zeros_like(scale), where=scale > 0)
            points = tree.fold_input_scaling(points, (-mean * scale).tolist(), std.tolist())
        return tree.fold_leaf_outputs(points, 2.0, -1.0) if self.centre_leaves else points

    def observe(self, episodes: Episodes) -> None:
        """Adds a generation's observation sums (in a fixed order, so every backend gives the same)."""
        if self.normalize and episodes.observations is not None:
            self.sums += episodes.observation_sums()
