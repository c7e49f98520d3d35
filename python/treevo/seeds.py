"""Every seed stream, by name: the key of the numpy generator each of treevo's random draws comes from.

numpy's SeedSequence pads a key of fewer than four 32-bit words with zeros, so ``[a, b, 0]`` draws
what ``[a, b]`` (generation b) draws: each index after a stream's number counts from 1, and
tests/python/test_seeds.py checks that no two streams (the functions but `draw` and `held_out`) share
a key but `start`'s ``[seed, 0]``. Not numpy keys: the C++ tree's generator, the optimisers'
``SeedSequence(seed, spawn_key=(growths,))`` (five words), pycma's (seed + 1) and CART's in the tools.
"""

from __future__ import annotations

import numpy as np

from . import _core

TRAIN_SEED_LIMIT: int = _core.HELD_OUT_SEED_BASE  # held-out seeds start there


def draw(key: list[int], episodes: int) -> list[int]:
    """`episodes` episode seeds below 2^31 (never held-out) from the stream `key`."""
    return [int(s) for s in np.random.default_rng(key).integers(0, TRAIN_SEED_LIMIT, size=episodes)]


def generation_seeds(seed: int, g: int, episodes: int) -> list[int]:
    """Generation g's episode seeds, which every individual of it plays."""
    return draw(generation(seed, g), episodes)


def held_out(seed: int, episodes: int) -> list[int]:
    """Held-out episode seeds, 2^31 + seed + i (the C++ core's, which treevo-eval plays): never a training seed."""
    return _core.held_out_seeds(seed, episodes)


# Training (train.py): today's keys, but growth's and shape's, which were generations 1's and 3's.
def generation(seed: int, g: int) -> list[int]:
    return [seed, g]  # generation g's episodes, shared by all its individuals


def start(seed: int, restart: int) -> list[int]:
    # x0 and, at restart k >= 1, the optimiser's seed; at the start generation 0's key, kept (every run's start)
    return [seed, 0] if restart == 0 else [seed, 4, restart]


def confirmation(seed: int, generations: int) -> list[int]:
    return [seed, 2, generations]  # after `generations` >= 1 generations (the first follows generation 0's tell)


def growth(seed: int, grown: int) -> list[int]:
    return [seed, 1, grown + 1]  # the seed of the growth after `grown` earlier ones


def failures(seed: int, grown: int) -> list[int]:
    return [seed, 11, grown + 1]  # the episodes that find where the best fails, before that growth (strategy failures)


def shape(seed: int) -> list[int]:
    return [seed, 3, 1]  # the initial tree's random growths (tree.nodes > 1)


def init(seed: int, restart: int) -> list[int]:
    return [seed, 5, restart + 1]  # the episodes a tree.init policy plays to start the normaliser


# The post-training tools, each from its own --seed.
def simplify(seed: int) -> list[int]:
    return [seed, 10, 1]  # the episodes every candidate plays


def distill(seed: int, round_: int) -> list[int]:
    return [seed, 6, round_ + 1]  # a DAgger round's episodes (round 0: the teacher's)


def prune(seed: int) -> list[int]:
    return [seed, 9, 1]  # the episodes whose states decide what a tree reaches


def refine_stage(seed: int, round_: int, stage: int) -> list[int]:
    return [seed, 7, round_ + 1, stage + 1]  # a round's stage: the screen's halvings, then verify, then check


def refine_ties(seed: int, round_: int) -> list[int]:
    return [seed, 7, round_ + 1]  # the order of a round's screen's ties


def refine_labels(seed: int, round_: int) -> list[int]:
    return [seed, 8, round_ + 1]  # the episodes whose states a round labels or places (feature moves)


# The benchmarks' (benchmarks/vs_nn.py): training-range episodes, apart from every run's and tool's.
def net_check(seed: int, check: int) -> list[int]:
    return [seed, 39, check]  # a network's threshold check `check` >= 1 while it trains


def net_confirmation(seed: int, check: int) -> list[int]:
    return [seed, 40, check]  # the confirmation of a check that reached the threshold


def timing(seed: int) -> list[int]:
    return [seed, 41, 1]  # the start of each observation a policy is timed on
