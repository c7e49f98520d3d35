"""`treevo prune`: a tree without the branches its own episodes never reach.

The tree plays ``episodes`` training-range episodes (seeds below 2^31, never held-out), counting
where it acts; a split one of whose children no state reached is replaced by its other child,
down the whole tree, and a split whose two leaves act alike by one leaf (which changes nothing
anywhere: a local search's action moves leave such pairs). On those episodes the pruned tree
acts exactly as the given one, so it scores the same there (replayed and checked); elsewhere it
may act otherwise, but only in states of a kind the given tree was never seen to meet. It is
the inverse of a growth: a growth adds a split that changes nothing, pruning removes one that
changed nothing on these episodes. A distilled tree keeps branches that only its teacher's
states reached (``results/lunar_lander/axis_distilled/``).

With a ``tolerance`` it goes on, as ``treevo simplify`` does with terms: each round plays the
tree with each axis split collapsed in turn (every state sent to the child more of them
reached), then collapses the cheapest 1, 2, 4, ... at once, as many as keep the score on the
episodes at or above the given tree's less the tolerance, and prunes again; it stops when even
the cheapest single collapse would fall below.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from . import seeds
from ._core import ActionSpace, Tree
from .evaluation import Evaluator, at_least, opened
from .envs import env_id_for
from .policy import Policy
from .simplify import check_tolerance

_BEYOND = 1e300  # a threshold no observation reaches (finite: a policy's weights must be)


@dataclass
class Pruned:
    policy: Policy
    original: float  # the given policy's mean raw return on the episodes
    score: float  # the pruned one's: the same unless a tolerance let splits collapse
    episodes: int
    nodes_before: int
    leaves_before: int

    def text(self) -> str:
        t = self.policy.tree
        scores = (f"{self.score:.2f} on its {self.episodes} episodes, before and after" if self.score == self.original
                  else f"score {self.original:.2f} -> {self.score:.2f} on its {self.episodes} episodes")
        return (f"{self.nodes_before} -> {t.num_nodes} nodes ({self.leaves_before} -> {t.num_leaves} leaves); "
                f"{np.count_nonzero(t.get_weights())} nonzero weights; {scores}")


def pruned(tree: Tree, space: ActionSpace) -> Tree:
    """`tree` with every split that sent no activation to one child (by its activation counts)
    replaced by the other child, and every split whose two children are constant leaves that act
    alike (the same action, so the same everywhere) replaced by one of them."""
    def walk(d: dict) -> dict:
        if "left" not in d:
            return d
        if d["left"]["activations"] == 0:
            return walk(d["right"])
        if d["right"]["activations"] == 0:
            return walk(d["left"])
        left, right = walk(d["left"]), walk(d["right"])
        if left["function"] == right["function"] == "constant" and np.array_equal(
                space.decode(np.asarray(left["weights"])), space.decode(np.asarray(right["weights"]))):
            return left
        return {**d, "left": left, "right": right}

    out = Tree.from_dict(walk(tree.to_dict()))
    out.reset_activation_counts()
    return out


def _exactly(tree: Tree, space: ActionSpace, profiler: Evaluator, seeds: list[int]) -> tuple[Tree, np.ndarray]:
    """`tree` pruned by its activation counts on the seeds' episodes, and its returns there; the
    pruned tree keeps the counts of replaying them (the same returns, or a RuntimeError: a bug)."""
    tree = tree.copy()
    tree.reset_activation_counts()
    before = profiler.profile(tree, seeds).raw_returns[0]
    smaller = pruned(tree, space)
    if not np.array_equal(profiler.profile(smaller, seeds).raw_returns[0], before):
        raise RuntimeError("the pruned tree played its episodes differently from the given one")
    return smaller, before


def collapsed(tree: Tree) -> np.ndarray:
    """One row of weights per axis split (in pre-order): the tree's weights with that split's
    threshold moved beyond any value, so that every state goes to the child that more of them
    reached (by the activation counts); a later prune removes the other child."""
    more_left: list[bool] = []

    def walk(d: dict) -> None:
        if "left" in d:
            if d["function"] == "axis":
                more_left.append(d["left"]["activations"] >= d["right"]["activations"])
            walk(d["left"])
            walk(d["right"])

    walk(tree.to_dict())
    weights = tree.get_weights()
    rows = np.repeat(weights[None, :], len(more_left), axis=0)
    for row, i, left in zip(rows, np.flatnonzero(tree.axis_features() >= 0), more_left):
        row[i] = -_BEYOND if left else _BEYOND  # x[f] >= -1e300 always holds: left; >= 1e300 never: right
    return rows


def prune(policy: Policy, env_id: str | None, episodes: int = 300, *, seed: int = 0, tolerance: float = 0.0,
          workers: int = 0, note: Callable[[str], None] = lambda _: None) -> Pruned:
    env_id = env_id_for(policy, env_id)
    at_least(1, episodes=episodes)
    check_tolerance(tolerance)
    on, space = seeds.draw(seeds.prune(seed), episodes), policy.action_space
    with opened(env_id, workers) as evaluator:  # profiles play in this process, counting; --tolerance's rows on workers
        tree, returns = _exactly(policy.tree, space, evaluator, on)
        original = score = float(returns.mean())
        while tolerance > 0 and (tree.axis_features() >= 0).any():
            # Greedy, the cheapest collapse first, then as many of the cheapest at once (1, 2, 4, ...)
            # as keep the score within the tolerance: simplify's rounds, with splits for terms.
            rows = collapsed(tree)
            evaluator.set_tree(tree)
            single = evaluator.evaluate(rows, on).raw_returns.mean(axis=1)
            order = np.argsort(-single, kind="stable")
            sizes = [k for k in (2 ** j for j in range(32)) if k <= order.size]
            thresholds = np.flatnonzero(tree.axis_features() >= 0)  # row r moves thresholds[r]
            combined = np.repeat(tree.get_weights()[None, :], len(sizes), axis=0)
            for row, k in zip(combined, sizes):
                chosen = order[:k]
                row[thresholds[chosen]] = rows[chosen, thresholds[chosen]]
            scores = evaluator.evaluate(combined, on).raw_returns.mean(axis=1)
            passing = [j for j, s_ in enumerate(scores) if s_ >= original - tolerance]
            if not passing:
                break
            j = max(passing, key=lambda j: sizes[j])
            tree = tree.copy()
            tree.set_weights(combined[j])
            tree, returns = _exactly(tree, space, evaluator, on)
            score = float(returns.mean())
            note(f"collapsed {sizes[j]} split{'s' * (sizes[j] > 1)}: {tree.num_leaves} "
                 f"lea{'ves' if tree.num_leaves > 1 else 'f'} left, score {score:.2f} "
                 f"(floor {original - tolerance:.2f})")
    tree.reset_activation_counts()
    return Pruned(Policy(tree, space, env_id), original, score, episodes, policy.tree.num_nodes,
                  policy.tree.num_leaves)
