"""`treevo prune`: a tree without the branches its own episodes never reach.

The tree plays ``episodes`` training-range episodes (seeds below 2^31, never held-out), counting
where it acts; a split one of whose children no state reached is replaced by its other child,
down the whole tree, and a split whose two leaves act alike by one leaf (which changes nothing
anywhere: a local search's action moves leave such pairs). On those episodes the pruned tree acts exactly as the given one, so it
scores the same there (replayed and checked); elsewhere it may act otherwise, but only in states
of a kind the given tree was never seen to meet. It is the inverse of a growth: a growth adds a
split that changes nothing, pruning removes one that changed nothing on these episodes. A
distilled tree keeps branches that only its teacher's states reached
(``results/lunar_lander_axis/``).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ._core import ActionSpace, Tree
from .envs import training_seeds
from .evaluation import make_evaluator
from .policy import Policy
from .runner import EpisodeSettings

# default_rng([seed, 9, 1]): apart from training's ([seed, g], [seed, 2, n]) and the other
# commands' streams (3, 6, 7, 8); [seed, 9, 0] would be generation 9's ([seed, 9]).
_SEED_STREAM = (9, 1)


def prune_seeds(seed: int, episodes: int) -> list[int]:
    """The episodes whose states decide what is reached: below 2^31, never held-out."""
    return training_seeds([seed, *_SEED_STREAM], episodes)


@dataclass
class Pruned:
    policy: Policy
    score: float  # mean raw return on the episodes, the same before and after
    episodes: int
    nodes_before: int
    leaves_before: int

    def text(self) -> str:
        t = self.policy.tree
        return (f"{self.nodes_before} -> {t.num_nodes} nodes ({self.leaves_before} -> {t.num_leaves} leaves); "
                f"{np.count_nonzero(t.get_weights())} nonzero weights; {self.score:.2f} on its {self.episodes} "
                "episodes, before and after")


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


def prune(policy: Policy, env_id: str | None, episodes: int = 300, *, seed: int = 0) -> Pruned:
    env_id = env_id or policy.env_id
    if not env_id:
        raise ValueError("the policy names no environment; pass --env")
    if episodes < 1:
        raise ValueError(f"--episodes: expected at least 1, got {episodes}")
    seeds = prune_seeds(seed, episodes)
    tree = policy.tree.copy()
    tree.reset_activation_counts()
    evaluator = make_evaluator("serial", EpisodeSettings(env_id, 10**9))  # profile plays here, counting
    try:
        before = evaluator.profile(tree, seeds).raw_returns
        smaller = pruned(tree, policy.action_space)
        after = evaluator.profile(smaller, seeds).raw_returns
    finally:
        evaluator.close()
    if not np.array_equal(before, after):  # the pruned branches were reached after all: a bug, not bad input
        raise RuntimeError("the pruned tree played its episodes differently from the given one")
    smaller.reset_activation_counts()
    return Pruned(Policy(smaller, policy.action_space, env_id), float(before.mean()), episodes,
                  policy.tree.num_nodes, policy.tree.num_leaves)
