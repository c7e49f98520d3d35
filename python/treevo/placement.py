"""Where a growth splits (``growth.strategy = "failures"``): at the leaf the worst episodes act in,
on the hyperplane that best tells their states from the others'.

The thesis grows at a random leaf and copies the parent's split, so the new split starts
wherever its parent's was: the search must first find where a second leaf is needed. Here the
best policy plays a few episodes; the states of the worse half are the ones it fails in. The
leaf that holds the largest excess of them grows, and its new split starts on Fisher's
discriminant between those states and the rest of its states there. Both children still copy
the leaf, so the grown tree computes the same policy whatever the split; the split only decides
which states the search can then treat apart (on Pendulum: hanging, where it must pump, from
upright, where it balances). Where a failure ends the episode (a walker's fall), the states that
tell it apart are the last few before it: `growth.failure_window` keeps only those as failing.
"""

from __future__ import annotations

import numpy as np

from ._core import Tree
from .envs import Episode

_RIDGE = 1e-3  # of the mean variance: a feature constant in the leaf's states keeps the system solvable


def node_offset(tree: Tree, index: int) -> int:
    """The first flat weight (get_weights' order) of the node with this pre-order index."""
    offset, stack, seen = 0, [tree.to_dict()], 0
    while stack:
        node = stack.pop()
        if seen == index:
            return offset
        seen += 1
        offset += len(node["weights"]) if node.get("learnable", True) else 0
        stack += [node[k] for k in ("right", "left") if k in node]  # left first: pre-order
    raise IndexError(f"node {index} is not in a tree of {tree.num_nodes} nodes")


def failure_split(tree: Tree, played: list[tuple[np.ndarray, Episode]],
                  window: int = 0) -> tuple[int, np.ndarray] | None:
    """The leaf to grow and its new linear split's weights (inputs, then bias; the largest of
    magnitude 1), from the tree's own episodes; None where no leaf holds states of both kinds.
    With a `window`, only the last `window` states of each worse episode count as failing (the
    moments before a fall) and its earlier ones join the rest; 0 = the whole episode."""
    order = np.argsort([e.ret for _, e in played], kind="stable")
    worse = set(order[:max(1, len(played) // 2)].tolist())
    states = [np.asarray(s, dtype=np.float64).reshape(-1, tree.inputs) for s, _ in played]
    # states[i][fails_from[i]:] are failing ones, the states before them the rest
    fails_from = [max(len(s) - (window or len(s)), 0) if i in worse else len(s) for i, s in enumerate(states)]
    failing = np.concatenate([s[k:] for s, k in zip(states, fails_from)])
    rest = np.concatenate([s[:k] for s, k in zip(states, fails_from)])
    if len(rest) == 0:
        return None
    leaf_f = np.array([tree.leaf_index(x) for x in failing])
    leaf_r = np.array([tree.leaf_index(x) for x in rest])
    leaves = np.unique(leaf_f)
    excess = [np.mean(leaf_f == k) - np.mean(leaf_r == k) for k in leaves]
    for leaf in leaves[np.argsort(excess, kind="stable")[::-1]]:
        a, b = failing[leaf_f == leaf], rest[leaf_r == leaf]
        if len(a) >= 2 and len(b) >= 2:
            return int(leaf), _fisher(a, b)
    return None


def _fisher(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """w·x + bias > 0 on a's side, = 0 halfway between the class means along w."""
    scatter = np.cov(a, rowvar=False, bias=True).reshape(a.shape[1], -1) + \
        np.cov(b, rowvar=False, bias=True).reshape(b.shape[1], -1)
    ridge = _RIDGE * max(float(np.trace(scatter)) / len(scatter), 1e-12)
    mean_a, mean_b = a.mean(axis=0), b.mean(axis=0)
    w = np.linalg.solve(scatter + ridge * np.eye(len(scatter)), mean_a - mean_b)
    split = np.append(w, -w @ (mean_a + mean_b) / 2)
    top = np.max(np.abs(split))
    return split / top if top > 0 else split
