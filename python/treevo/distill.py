"""`treevo distill`: an axis-split tree with constant leaves that imitates a policy.

Evolving such a tree directly stalls (``docs/experiments.md``: the argmax of a
constant leaf's outputs hardly ever changes under the search's steps, so two
copies of a leaf never learn to act differently). Imitation does not have that
problem: a classification tree (CART, scikit-learn's ``DecisionTreeClassifier``,
best-first to at most ``leaves`` leaves) is fitted to the actions a teacher
policy takes, by DAgger (Ross et al., 2011), as VIPER (Bastani et al., 2018)
extracts trees from neural policies: the teacher plays first; then each round
fits a tree to every state seen so far, labelled with the teacher's action, and
lets that tree play, so its own mistakes' states get labelled too. The tree
whose episodes score best is kept. Each leaf's constants are the shares of
the teacher's actions among the states that reach it, so its argmax is the
majority action and a later re-training (``tree.init``) starts from margins
that mean something.

Discrete actions only (a constant leaf chooses an action); every episode seed
is drawn below 2^31 (the training range, never a held-out seed).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from . import seeds
from ._core import ActionSpace, Tree
from .evaluation import Evaluator, at_least, opened
from .envs import env_id_for
from .policy import Policy


@dataclass
class Round:
    leaves: int  # of the tree that played (0: the teacher)
    score: float  # its mean raw return on the round's seeds
    states: int  # labelled states gathered so far


@dataclass
class Distilled:
    policy: Policy
    teacher: float  # the teacher's mean return on round 0's seeds
    score: float  # the kept tree's mean return on the seeds of the round it played
    rounds: list[Round] = field(default_factory=list)

    def text(self) -> str:
        t = self.policy.tree
        return (f"{t.num_nodes} nodes ({t.num_leaves} leaves), {np.count_nonzero(t.get_weights())} nonzero weights; "
                f"score {self.score:.2f} (teacher {self.teacher:.2f})")


def tree_from_classifier(classifier, inputs: int, outputs: int) -> Tree:
    """A treevo tree that acts as a fitted DecisionTreeClassifier predicts.

    scikit-learn sends ``x[f] <= t`` left; a treevo axis split sends
    ``x[f] - t >= 0`` left. So the children swap, and the threshold becomes
    the next double above ``t``: ``x[f] >= nextafter(t)`` exactly when ``x[f] > t``
    (scikit-learn compares float32 states, as Box2D envs observe them). A split
    whose two leaves choose the same action is one leaf: CART keeps such splits
    when they purify the shares, but they change no action.
    """
    t = classifier.tree_
    classes = np.asarray(classifier.classes_, dtype=np.int64)
    action = ActionSpace.discrete(outputs).decode  # which action a leaf's constants choose, as a policy decodes

    def leaf(counts: np.ndarray) -> dict:
        return {"function": "constant", "inputs": inputs, "outputs": outputs,
                "weights": (counts / counts.sum()).tolist()}

    def node(i: int) -> tuple[dict, np.ndarray | None]:
        """The subtree at i, and its action counts if it is a leaf."""
        if t.children_left[i] == -1:
            counts = np.zeros(outputs)
            counts[classes] = t.value[i][0] * t.weighted_n_node_samples[i] / t.value[i][0].sum()
            return leaf(counts), counts
        left, left_counts = node(int(t.children_right[i]))
        right, right_counts = node(int(t.children_left[i]))
        if left_counts is not None and right_counts is not None and action(left_counts) == action(right_counts):
            counts = left_counts + right_counts  # the same first maximum as both
            return leaf(counts), counts
        return {"function": "axis", "inputs": inputs, "outputs": 1, "feature": int(t.feature[i]),
                "weights": [float(np.nextafter(t.threshold[i], np.inf))], "left": left, "right": right}, None

    return Tree.from_dict(node(0)[0])


def _classifier_class():
    try:
        from sklearn.tree import DecisionTreeClassifier
    except ImportError:
        raise ValueError("distill needs scikit-learn: pip install scikit-learn "
                         "(or pip install '.[distill]' in treevo's checkout)") from None
    return DecisionTreeClassifier


def fit_tree(states: np.ndarray, actions: np.ndarray, leaves: int, outputs: int, seed: int) -> Tree:
    """CART on (state, action) pairs, at most ``leaves`` leaves, as a treevo tree."""
    classifier = _classifier_class()(max_leaf_nodes=leaves, random_state=seed).fit(states, actions)
    return tree_from_classifier(classifier, states.shape[1], outputs)


def _play(evaluator: Evaluator, policy: Policy, seeds: list[int],
          label: Callable[[np.ndarray], int]) -> tuple[np.ndarray, np.ndarray, float]:
    """The states `policy` acts in over the seeds' episodes, each one's `label`, and its mean raw return."""
    played = evaluator.trajectories(policy.tree, seeds)
    states = [x for trajectory, _ in played for x in trajectory]
    return (np.asarray(states, dtype=np.float64), np.array([label(x) for x in states], dtype=np.int64),
            float(np.mean([episode.raw_return for _, episode in played])))


def distill(teacher: Policy, env_id: str | None, leaves: int, *, rounds: int = 10, episodes: int = 50,
            seed: int = 0, workers: int = 0, note: Callable[[str], None] = lambda _: None) -> Distilled:
    """`workers` processes play the episodes (0: one per core; 1: this process); the result is the same."""
    env_id = env_id_for(teacher, env_id, "teacher")
    if teacher.action_space.type != "discrete":
        raise ValueError(f"distill: a constant leaf chooses one action, so the action space must be discrete; "
                         f"the teacher's is {teacher.action_space.type}")
    at_least(2, leaves=leaves)
    at_least(1, rounds=rounds, episodes=episodes)
    _classifier_class()  # before any episode: a missing scikit-learn is said at once
    with opened(env_id, workers) as evaluator:
        space, outputs = teacher.action_space, teacher.tree.outputs
        label = teacher.actor()
        states, actions, teacher_score = _play(evaluator, teacher, seeds.draw(seeds.distill(seed, 0), episodes), label)
        history = [Round(0, teacher_score, len(states))]
        note(f"round 0: the teacher scores {teacher_score:.2f}, {len(states)} states")
        best: tuple[float, Tree] | None = None
        for r in range(1, rounds + 1):
            tree = fit_tree(states, actions - space.start, leaves, outputs, seed)
            student = Policy(tree, space, env_id)
            seen, labels, score = _play(evaluator, student, seeds.draw(seeds.distill(seed, r), episodes), label)
            states, actions = np.concatenate([states, seen]), np.concatenate([actions, labels])
            history.append(Round(tree.num_leaves, score, len(states)))
            note(f"round {r}: a {tree.num_leaves}-leaf tree scores {score:.2f}; {len(states)} states")
            if best is None or score > best[0]:
                best = (score, tree.copy())
    score, tree = best
    tree.reset_activation_counts()
    return Distilled(Policy(tree, space, env_id), teacher_score, score, history)
