"""`treevo refine`: a paired local search over an axis tree's thresholds, leaf actions and splits.

CMA-ES re-training of a distilled axis tree is noise-bound (``results/lunar_lander/axis_distilled/``):
a step changes the action in a few states, and five episodes per individual cannot tell a
gain of 5 from luck. A move here changes one node: a constant leaf chooses another action
(discrete actions), or an axis split's threshold moves by each of ``threshold_steps`` (0.1 and
0.3 by default) times its feature's standard deviation over the policy's own episodes, either
way; with ``feature_moves``, an axis split may also test another feature (at the threshold that
routes the most of its states as now). Every move is played on the same seeds as the current tree (common random numbers): most
episodes never reach the node, so the paired difference is mostly zero and its noise is small;
and such an episode is not even played: the current tree plays each seed first, and a move
whose tree acts as it does in every state of that episode plays the same episode. Each round

1. screens the moves by successive halving: all of them on ``screen`` fresh seeds, the better
   half on twice as many fresh ones, and so on down to ``candidates`` (ties in a drawn order),
2. plays those on ``verify`` fresh seeds and keeps the ones that gain
   more than 1.5 standard errors there (the best per node),
3. plays their combination against the current tree on another ``verify`` fresh seeds and
   takes it if it gains there, else the best single move (which passed step 2).

Without a teacher the shape and the weight count never change. With one
(``teacher``, the policy a tree was distilled from), a move may also split a constant leaf: the
tree plays ``teacher_episodes`` fresh episodes, the teacher labels every state of the worst
``split_focus`` share of them (where the tree goes wrong its actions matter; elsewhere many
disagreements cost nothing, as a landed lander's idle engines), or only the last
``split_window`` states of each (where an episode fails, its end), and for each leaf
and feature the threshold that makes the most of the leaf's states agree with the teacher
(one side keeps the leaf's action, the other takes one the teacher prefers there) is a candidate.
The ``split_features`` best features per leaf become split moves. They are played like the other
moves: leaf by leaf, all of one rank's candidates in one tree in which both children of every
candidate split copy the leaf (the same policy, so the same returns as the current tree), and a
move gives one child the new action. Where episodes go wrong the teacher disagrees, so this adds
structure exactly where the search of thresholds and actions cannot help.

Without a teacher, ``rollout`` labels the same states by rollouts of the tree itself: a state's
label is the action after which its episode, replayed up to that state (the env is
deterministic given its seed and actions) and played on by the tree, returns most; one step of
policy improvement, which knows what the tree does next, as a teacher's labels do not.

Every seed is drawn below 2^31 (the training range, never a held-out seed).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from . import seeds
from ._core import Tree
from .evaluation import Evaluator, at_least, opened
from .envs import env_id_for
from .policy import Policy
from .search_space import observation_moments

_MIN_SPLIT_GAIN = 2  # states a split must bring into agreement with the teacher
THRESHOLD_STEPS = (0.1, 0.3)  # each way, in units of the tested feature's std
_SIGNIFICANCE = 1.5  # standard errors a verified gain must exceed


@dataclass(frozen=True)
class Split:
    leaf: int  # the constant leaf's pre-order node index in the current tree
    feature: int
    threshold: float
    above: bool  # True: the new action where x[feature] >= threshold; False: where it is below
    action: int  # the new action, 0-based
    gain: int  # states it brings into agreement with the teacher


@dataclass
class Move:
    node: int  # the first flat weight of the node it changes (in the current tree)
    weights: np.ndarray  # the whole tree's weights after the move, in the tree of `shape`
    text: str
    shape: int = 0  # 0: the current tree; k > 0: the tree with every rank-k candidate split grown, or a feature move's
    split: Split | None = None
    feature: int | None = None  # a feature move: the axis split at `node` tests this feature instead


@dataclass
class Round:
    moves: list[str]  # taken this round (empty: none passed)
    gain: float  # mean paired gain on the round's check seeds (0 when nothing was taken)
    score: float  # the tree's mean return on the check seeds after the round (nan when none were played)
    check: list[int]  # the seeds its moves were checked on (empty when none passed)


@dataclass
class Refined:
    policy: Policy
    start: float  # the given policy's mean return on round 0's first screen seeds
    rounds: list[Round] = field(default_factory=list)
    env_steps: int = 0
    paired: int = 0  # a move's episodes compared with the current tree's
    played: int = 0  # those of them played (in the others the move's tree acted as the current one)

    def text(self) -> str:
        taken = sum(len(r.moves) for r in self.rounds)
        return (f"{taken} moves in {sum(bool(r.moves) for r in self.rounds)} of {len(self.rounds)} rounds, "
                f"gaining {sum(r.gain for r in self.rounds):+.2f} on their check seeds; {self.env_steps:,} env steps; "
                f"{self.played:,} of {self.paired:,} paired episodes played, the rest could not differ")


def moves(policy: Policy, weights: np.ndarray, stds: np.ndarray, steps: tuple[float, ...] = THRESHOLD_STEPS
          ) -> list[Move]:
    """Every single-node move from `weights`: each constant leaf to each other action (discrete
    action spaces), each axis threshold down and up by each of `steps` x its feature's std."""
    signed = sorted([-s for s in steps] + list(steps))
    tree, space = policy.tree, policy.action_space
    found: list[Move] = []
    features = tree.axis_features()
    for k, i in enumerate(np.flatnonzero(features >= 0)):  # one threshold per axis split, in pre-order
        f = int(features[i])
        for step in signed:
            w = weights.copy()
            w[i] += step * stds[f]
            found.append(Move(int(i), w, f"axis split {k + 1} (x{f}): threshold {weights[i]:.4g} -> {w[i]:.4g}"))
    if space.type == "discrete":
        n = tree.outputs
        for k, (_, first, _) in enumerate(_constant_leaves(policy)):
            current = int(space.decode(weights[first:first + n])) - space.start
            for action in range(n):
                if action != current:
                    w = weights.copy()
                    w[first:first + n] = np.eye(n)[action]
                    found.append(Move(int(first), w, f"constant leaf {k + 1}: action {current} -> {action}"))
    return found


def _preorder(spec: dict) -> list[tuple[dict, int]]:
    """Every node of a tree's dict in pre-order (get_weights' order), with its first flat weight."""
    found: list[tuple[dict, int]] = []
    offset = 0

    def walk(d: dict) -> None:
        nonlocal offset
        found.append((d, offset))
        offset += len(d["weights"])
        if "left" in d:
            walk(d["left"])
            walk(d["right"])

    walk(spec)
    return found


def grown(tree: Tree, splits: dict[int, Split]) -> tuple[Tree, dict[int, int]]:
    """`tree` with each leaf in `splits` replaced by its axis split, both children copies of the
    leaf (so it acts as `tree` does), and the first flat weight of the child that would take the
    split's action, per leaf."""
    node = 0

    def walk(d: dict) -> dict:
        nonlocal node
        i, node = node, node + 1
        if "left" in d:
            return {**d, "left": walk(d["left"]), "right": walk(d["right"])}
        s = splits.get(i)
        if s is None:
            return d
        return {"function": "axis", "inputs": d["inputs"], "outputs": 1, "feature": s.feature,
                "weights": [s.threshold], "left": dict(d), "right": dict(d), "tag": i}

    spec = walk(tree.to_dict())
    moved: dict[int, int] = {}
    for d, first in _preorder(spec):
        if "tag" in d:  # the left child (x[f] >= t) follows the threshold, the right one the left
            leaf = d.pop("tag")
            moved[leaf] = first + 1 + (0 if splits[leaf].above else len(d["left"]["weights"]))
    return Tree.from_dict(spec), moved


def best_split(x: np.ndarray, labels: np.ndarray, action: int, outputs: int) -> tuple[int, float, bool, int]:
    """For one leaf's states' values `x` of one feature and the teacher's `labels` there: the split
    ``x >= t`` (or ``x < t``) whose side takes another action that brings the most states into
    agreement with the teacher, as (gain, t, above, new action); t halfway between two values."""
    order = np.argsort(x, kind="stable")
    x, labels = x[order], labels[order]
    cut = np.flatnonzero(x[1:] > x[:-1]) + 1  # states [0, i) below, [i, n) above
    best = (0, 0.0, True, action)
    if cut.size == 0:
        return best
    for b in range(outputs):
        if b == action:
            continue
        running = np.cumsum((labels == b).astype(np.int64) - (labels == action))
        below = running[cut - 1]  # what b below the cut gains
        for gains, is_above in ((running[-1] - below, True), (below, False)):
            k = int(np.argmax(gains))
            if gains[k] > best[0]:
                i = cut[k]
                best = (int(gains[k]), _between(float(x[i - 1]), float(x[i])), is_above, b)
    return best


def candidate_splits(tree: Tree, states: np.ndarray, labels: np.ndarray, leaf_actions: dict[int, int],
                     per_leaf: int) -> list[dict[int, Split]]:
    """Per rank k < per_leaf, each constant leaf's k-th best split (by gain, one per feature) on
    the states that reach it, those that bring at least _MIN_SPLIT_GAIN states into agreement."""
    reached = np.array([tree.leaf_index(x) for x in states], dtype=np.int64)
    ranks: list[dict[int, Split]] = [{} for _ in range(per_leaf)]
    for leaf, action in leaf_actions.items():
        here = reached == leaf
        if here.sum() < 2:
            continue
        found = []
        for f in range(tree.inputs):
            gain, t, above, b = best_split(states[here, f], labels[here], action, tree.outputs)
            if gain >= _MIN_SPLIT_GAIN:
                found.append(Split(leaf, f, t, above, b, gain))
        found.sort(key=lambda s: -s.gain)
        for k, split in enumerate(found[:per_leaf]):
            ranks[k][leaf] = split
    return [r for r in ranks if r]


def _constant_leaves(policy: Policy) -> list[tuple[int, int, int]]:
    """(pre-order node index, first flat weight, 0-based action) of each constant leaf, in pre-order."""
    space = policy.action_space
    return [(i, first, int(space.decode(np.asarray(d["weights"]))) - space.start)
            for i, (d, first) in enumerate(_preorder(policy.tree.to_dict())) if d["function"] == "constant"]


def split_moves(policy: Policy, ranks: list[dict[int, Split]]) -> tuple[list[Tree], list[Move]]:
    """The trees with each rank's candidate splits grown (shapes 1, 2, ...) and a move per split."""
    leaves = {i: (k + 1, first, action) for k, (i, first, action) in enumerate(_constant_leaves(policy))}
    n = policy.tree.outputs
    shapes: list[Tree] = []
    found: list[Move] = []
    for rank, splits in enumerate(ranks, start=1):
        shape, moved = grown(policy.tree, splits)
        shapes.append(shape)
        base = shape.get_weights()
        for leaf, s in splits.items():
            number, first, action = leaves[leaf]
            w = base.copy()
            w[moved[leaf]:moved[leaf] + n] = np.eye(n)[s.action]
            side = ">=" if s.above else "<"
            found.append(Move(first, w, f"constant leaf {number}: where x{s.feature} {side} {s.threshold:.4g}, "
                                        f"action {action} -> {s.action}", rank, s))
    return shapes, found


def _size(d: dict) -> int:
    """The node count of a subtree."""
    return 1 if "left" not in d else 1 + _size(d["left"]) + _size(d["right"])


def matching_threshold(x: np.ndarray, left: np.ndarray) -> tuple[int, float]:
    """For the values `x` of one feature at a split's states and whether each goes `left` there:
    the threshold t for which ``x >= t`` sends the most of them the way they go now, as
    (states routed as now, t); t halfway between two values, (0, 0.0) if all values are equal."""
    order = np.argsort(x, kind="stable")
    x, left = x[order], left[order]
    cut = np.flatnonzero(x[1:] > x[:-1]) + 1  # states [0, i) below t, [i, n) above
    if cut.size == 0:
        return 0, 0.0
    right_below = np.cumsum(~left)[cut - 1]
    left_above = int(left.sum()) - np.cumsum(left)[cut - 1]
    agree = right_below + left_above
    k = int(np.argmax(agree))
    return int(agree[k]), _between(float(x[cut[k] - 1]), float(x[cut[k]]))


def _between(low: float, high: float) -> float:
    """A threshold t with low < t <= high: halfway, unless rounding puts halfway on `low`
    (adjacent doubles), and then `high`, so that ``x >= t`` still separates the two."""
    t = (low + high) / 2
    return t if low < t else high


def feature_change_moves(tree: Tree, states: np.ndarray, first_shape: int) -> tuple[list[Tree], list[Move]]:
    """For each axis split and each feature it does not test, a move whose split tests that
    feature instead, at the threshold that routes the most of the split's `states` as now
    (`matching_threshold`; only if that is more than either child alone gets): a new tree per
    move (shapes `first_shape`, ...), whose weights keep the current layout."""
    spec = tree.to_dict()
    nodes = _preorder(spec)
    sizes = [_size(d) for d, _ in nodes]
    reached = np.array([tree.leaf_index(x) for x in states], dtype=np.int64)
    shapes: list[Tree] = []
    found: list[Move] = []
    for k, i in enumerate([i for i, (d, _) in enumerate(nodes) if d["function"] == "axis"]):
        d, first = nodes[i]
        here = (reached >= i) & (reached < i + sizes[i])
        goes_left = reached[here] < i + 1 + sizes[i + 1]
        if here.sum() < 2:
            continue
        majority = max(int(goes_left.sum()), int((~goes_left).sum()))
        tested, threshold = d["feature"], d["weights"]
        for g in range(tree.inputs):
            if g == tested:
                continue
            agree, t = matching_threshold(states[here, g], goes_left)
            if agree <= majority:
                continue
            d["feature"], d["weights"] = g, [t]
            shapes.append(Tree.from_dict(spec))
            shapes[-1].reset_activation_counts()
            d["feature"], d["weights"] = tested, threshold
            found.append(Move(first, shapes[-1].get_weights(),
                              f"axis split {k + 1}: x{tested} >= {threshold[0]:.4g} -> x{g} >= {t:.4g} "
                              f"({agree} of {int(here.sum())} states routed as before)",
                              first_shape + len(shapes) - 1, feature=g))
    return shapes, found


def applied(tree: Tree, chosen: list[Move]) -> Tree:
    """A new tree: `tree` with every chosen move made (at most one per node)."""
    current = tree.get_weights()
    w = current.copy()
    for move in chosen:
        if move.split is None:
            changed = move.weights != current
            w[changed] = move.weights[changed]
    out = tree.copy()
    out.set_weights(w)
    features = {m.node: m.feature for m in chosen if m.feature is not None}
    if features:  # a feature move keeps the weights' layout: its threshold is set above
        spec = out.to_dict()
        for d, first in _preorder(spec):
            if first in features:
                d["feature"] = features[first]
        out = Tree.from_dict(spec)
    splits = {m.split.leaf: m.split for m in chosen if m.split is not None}
    if splits:
        out, moved = grown(out, splits)
        w = out.get_weights()
        for leaf, first in moved.items():
            w[first:first + tree.outputs] = np.eye(tree.outputs)[splits[leaf].action]
        out.set_weights(w)
    out.reset_activation_counts()
    return out


class _Pairing:
    """Rows of weights played against the current tree on common seeds.

    The current tree plays each seed first (the evaluator's trajectories), recording the states it acts in. A row whose tree
    gives the same outputs in every one of those states plays the same episode (the env is
    deterministic given its seed and the actions), so its difference there is exactly 0 and the
    episode is not played: most moves change a node that most episodes never reach.
    """

    def __init__(self, evaluator: Evaluator) -> None:
        self.evaluator = evaluator
        self.paired = self.played = 0  # row-episodes compared, and those of them actually played

    def _current(self, tree: Tree, seeds: list[int]) -> tuple[np.ndarray, int, np.ndarray, np.ndarray]:
        """The current tree's raw returns and env steps on `seeds`, every state it acted in, and
        the index of the seed each state belongs to."""
        played = self.evaluator.trajectories(tree, seeds)
        states = np.asarray([x for trajectory, _ in played for x in trajectory], dtype=np.float64)
        owner = np.repeat(np.arange(len(seeds)), [len(trajectory) for trajectory, _ in played])
        return (np.array([e.raw_return for _, e in played]), sum(e.steps for _, e in played),
                states.reshape(-1, tree.inputs), owner)

    def changed(self, shapes: list[Tree], rows: list[tuple[int, np.ndarray]], states: np.ndarray,
                owner: np.ndarray, seeds: int) -> np.ndarray:
        """(row, seed): whether the row's tree gives other outputs than the current one in a
        state of the current tree's episode on that seed (only there can the episodes differ)."""
        out = np.zeros((len(rows), seeds), dtype=bool)
        if not len(states):
            return out
        current = shapes[0].copy().activate_batch(states)
        probes: dict[int, Tree] = {}
        for j, (k, weights) in enumerate(rows):
            probe = probes.setdefault(k, shapes[k].copy())
            probe.set_weights(weights)
            out[j, owner[np.any(probe.activate_batch(states) != current, axis=1)]] = True
        return out

    def gains(self, shapes: list[Tree], rows: list[tuple[int, np.ndarray]], seeds: list[int]
              ) -> tuple[np.ndarray, np.ndarray, np.ndarray, int]:
        """Mean and standard error of each row's return (its weights in the tree ``shapes[k]``)
        minus the current tree's (``shapes[0]`` as it is), seed by seed; the current tree's
        returns; the env steps played."""
        base, steps, states, owner = self._current(shapes[0], seeds)
        changed = self.changed(shapes, rows, states, owner, len(seeds))
        returns = np.tile(base, (len(rows), 1))
        for k, shape in enumerate(shapes):
            mine = [j for j, (s, _) in enumerate(rows) if s == k and changed[j].any()]
            if not mine:
                continue
            self.evaluator.set_tree(shape)
            columns = np.flatnonzero(changed[mine].any(axis=0))
            # One evaluation per row on its seeds, or per seed on its rows, whichever are fewer.
            groups = ([([j], np.flatnonzero(changed[j])) for j in mine] if len(mine) <= len(columns) else
                      [([j for j in mine if changed[j, i]], np.array([i])) for i in columns])
            for js, cs in groups:
                played = self.evaluator.evaluate(np.vstack([rows[j][1] for j in js]), [seeds[i] for i in cs])
                returns[np.ix_(js, cs)] = played.raw_returns
                steps += played.steps
                self.played += played.raw_returns.size
        self.paired += changed.size
        diffs = returns - base
        se = diffs.std(axis=1, ddof=1) / np.sqrt(len(seeds))  # every stage plays at least 2 seeds
        return diffs.mean(axis=1), se, base, steps


def _screen(pairing: _Pairing, shapes: list[Tree], options: list[Move], episodes: int, keep: int,
            seeds: Callable[[int, int], list[int]], rng: np.random.Generator,
            note: Callable[[str], None] = lambda _: None) -> tuple[np.ndarray, np.ndarray, int, int]:
    """Successive halving: every move on `episodes` fresh seeds, then the better half on twice as
    many fresh ones, and so on until at most `keep` are left; a move's rank is its mean paired gain
    over all the seeds it played, ties in an order drawn from `rng`. The `keep` best (best first),
    the current tree's returns on the first stage, the env steps played and the last stage's number."""
    alive, total, stage, steps, first = np.arange(len(options)), np.zeros(len(options)), 0, 0, None
    while True:
        note(f"screening {alive.size} moves on {episodes} fresh episodes")
        gains, _, base, played = pairing.gains(shapes, [(options[j].shape, options[j].weights) for j in alive],
                                               seeds(stage, episodes))
        total[alive] += gains * episodes
        steps += played
        first = base if first is None else first
        # Ties are common (a move that none of a stage's episodes reach gains exactly 0), and in
        # the list's order they would always cut the moves listed last: the split moves.
        alive = rng.permutation(alive)
        alive = alive[np.argsort(-total[alive], kind="stable")]
        if alive.size <= keep:
            return alive, first, steps, stage
        alive = alive[:max(keep, (alive.size + 1) // 2)]
        stage, episodes = stage + 1, 2 * episodes


def _worst(evaluator: Evaluator, policy: Policy, seeds: list[int], focus: float, window: int,
           played: list | None = None):
    """`policy`'s episodes on the seeds (`played`, if they were played already), and (index, first
    labelled step) of each of the worst `focus` share of them by return (where it goes wrong, its
    actions matter), in seed order: its last `window` states are labelled (0: all)."""
    played = evaluator.trajectories(policy.tree, seeds) if played is None else played
    worst = np.argsort([e.raw_return for _, e in played], kind="stable")[:max(1, round(focus * len(played)))]
    return played, [(k, max(0, len(played[k][0]) - window) if window else 0) for k in sorted(worst)]


def _teacher_labels(evaluator: Evaluator, policy: Policy, teacher: Policy, seeds: list[int], focus: float, window: int,
                    played: list | None = None) -> tuple[np.ndarray, np.ndarray, int]:
    """The states of `policy`'s worst episodes (`_worst`), the teacher's 0-based action in each,
    and the env steps of the episodes."""
    played, worst = _worst(evaluator, policy, seeds, focus, window, played)
    states = [x for k, first in worst for x in played[k][0][first:]]
    act, start = teacher.actor(), teacher.action_space.start
    return (np.asarray(states, dtype=np.float64).reshape(-1, policy.tree.inputs),
            np.array([act(x) - start for x in states], dtype=np.int64), sum(e.steps for _, e in played))


def other_actions(policy: Policy, taken: list, first: int) -> list[tuple[int, int]]:
    """The branches (t, b) of an episode whose actions were `taken`: from step `first` on, each
    action `b` the policy did not take at step t (refine's rollout labels replay each one)."""
    start = policy.action_space.start
    return [(t, b) for t in range(first, len(taken)) for b in range(start, start + policy.tree.outputs)
            if b != taken[t]]


def _rollout_labels(evaluator: Evaluator, policy: Policy, seeds: list[int], focus: float, window: int,
                    played: list | None = None) -> tuple[np.ndarray, np.ndarray, int]:
    """The states of `policy`'s worst episodes (`_worst`), and in each the 0-based action after
    which the episode returns most when `policy` plays the rest (the env is deterministic given
    its seed and actions: each other action is tried by replaying the episode up to that state,
    on the evaluator's workers): one step of policy improvement by rollouts; the env steps of the
    episodes and the replays."""
    played, worst = _worst(evaluator, policy, seeds, focus, window, played)
    act, start = policy.actor(), policy.action_space.start
    states, labels, steps = [], [], sum(e.steps for _, e in played)
    for k, first in worst:
        trajectory, episode = played[k]
        taken = [act(x) for x in trajectory]
        best = {t: (taken[t], episode.raw_return) for t in range(first, len(trajectory))}
        branches = other_actions(policy, taken, first)
        for (t, b), replay in zip(branches, evaluator.replays(policy.tree, seeds[k], taken, branches)):
            steps += replay.steps
            if replay.raw_return > best[t][1]:  # strictly: of equal returns the first is kept
                best[t] = (b, replay.raw_return)
        states += trajectory[first:]
        labels += [best[t][0] - start for t in range(first, len(trajectory))]
    return (np.asarray(states, dtype=np.float64).reshape(-1, policy.tree.inputs), np.array(labels, dtype=np.int64),
            steps)


def refine(policy: Policy, env_id: str | None, *, rounds: int = 20, screen: int = 10, verify: int = 100,
           candidates: int = 16, seed: int = 0, workers: int = 0, teacher: Policy | None = None,
           teacher_episodes: int = 100, split_focus: float = 0.25, split_features: int = 2, split_window: int = 0,
           rollout: bool = False, feature_moves: bool = False, threshold_steps: tuple[float, ...] = THRESHOLD_STEPS,
           note: Callable[[str], None] = lambda _: None, on_round: Callable[[Policy], None] = lambda _: None) -> Refined:
    """`on_round` gets the tree after every round that changed it (to save it as it goes)."""
    env_id = env_id_for(policy, env_id)
    at_least(1, rounds=rounds)
    at_least(2, screen=screen, verify=verify)
    at_least(1, candidates=candidates, teacher_episodes=teacher_episodes, split_features=split_features)
    at_least(0, split_window=split_window)
    step_sizes = tuple(float(x) for x in threshold_steps)
    if not step_sizes or len(set(step_sizes)) < len(step_sizes) or not all(math.isfinite(x) and x > 0
                                                                            for x in step_sizes):
        raise ValueError(f"threshold_steps: expected distinct positive numbers (in feature stds), got "
                         f"{list(threshold_steps)}")
    if not 0.0 < split_focus <= 1.0:
        raise ValueError(f"split_focus: expected a share in (0, 1], got {split_focus}")
    tree, space = policy.tree.copy(), policy.action_space
    tree.reset_activation_counts()  # the teacher's episodes count where the tree acts; nothing saved should
    frozen = [i for i, (d, _) in enumerate(_preorder(tree.to_dict())) if d.get("learnable", True) is False]
    if frozen:  # a move names its node by its first flat weight, which a frozen node does not have
        raise ValueError(f"refine moves every node's weights; node {frozen[0]} (pre-order) is frozen "
                         f"(\"learnable\": false): make it learnable in the policy file first")
    constant = policy.action_space.type == "discrete" and (tree.weight_roles() == 2).any()
    if not (tree.axis_features() >= 0).any() and not constant:
        raise ValueError("refine moves axis thresholds and discrete constant leaves; the tree has neither "
                         "(train with tree.split = \"axis\" and tree.leaf = \"constant\", or treevo distill)")
    if teacher is not None and rollout:
        raise ValueError("teacher and rollout: split moves take their labels from one of them, not both")
    if teacher is not None and (teacher.action_space != space or teacher.observation_dim != policy.observation_dim):
        raise ValueError(f"teacher: expected a policy of the same observations ({policy.observation_dim}) and "
                         f"actions ({space!r}), got {teacher.observation_dim} and {teacher.action_space!r}")
    labeller = "teacher" if teacher is not None else "rollout" if rollout else None
    if labeller is not None and not constant:
        raise ValueError(f"{labeller}: split moves split discrete constant leaves; the tree has none")
    result = Refined(Policy(tree.copy(), space, env_id), 0.0)
    # Observation sums ride along (observe=True) for the features' spread.
    with opened(env_id, workers, observe=True) as evaluator:
        pairing = _Pairing(evaluator)
        evaluator.set_tree(tree)
        start = evaluator.evaluate(tree.get_weights()[None, :], seeds.draw(seeds.refine_stage(seed, 0, 0), screen))
        _, stds = observation_moments(start.observation_sums())
        result.start, result.env_steps = float(start.raw_returns.mean()), start.steps
        for r in range(rounds):
            current = Policy(tree, space, env_id)
            options, shapes = moves(current, tree.get_weights(), stds, step_sizes), [tree]
            if labeller is not None or feature_moves:  # the round's label episodes, played once for both
                label_seeds = seeds.draw(seeds.refine_labels(seed, r), teacher_episodes)
                played = evaluator.trajectories(tree, label_seeds)
                result.env_steps += sum(e.steps for _, e in played)
            if labeller is not None:
                states, labels, steps = (
                    _rollout_labels(evaluator, current, label_seeds, split_focus, split_window, played) if rollout
                    else _teacher_labels(evaluator, current, teacher, label_seeds, split_focus, split_window, played))
                result.env_steps += steps - sum(e.steps for _, e in played)  # the replays (the episodes counted above)
                leaf_actions = {i: a for i, _, a in _constant_leaves(current)}
                grown_shapes, splitting = split_moves(current, candidate_splits(tree, states, labels, leaf_actions,
                                                                                split_features))
                shapes += grown_shapes
                options += splitting
            if feature_moves:  # the label episodes' states
                changing, changed = feature_change_moves(
                    tree, np.asarray([x for states, _ in played for x in states]).reshape(-1, tree.inputs), len(shapes))
                shapes += changing
                options += changed
            top, base, steps, stage = _screen(pairing, shapes, options, screen, candidates,
                                              lambda stage, n: seeds.draw(seeds.refine_stage(seed, r, stage), n),
                                              np.random.default_rng(seeds.refine_ties(seed, r)),
                                              lambda line: note(f"round {r + 1}/{rounds}: {line}"))
            result.env_steps += steps
            if labeller is not None:
                note(f"round {r + 1}/{rounds}: {sum(options[j].split is not None for j in top)} of the {len(top)} "
                     f"best screened moves split a leaf ({sum(m.split is not None for m in options)} of "
                     f"{len(options)} moves)")
            if feature_moves:
                note(f"round {r + 1}/{rounds}: {sum(options[j].feature is not None for j in top)} of the {len(top)} "
                     f"best screened moves change a split's feature ({sum(m.feature is not None for m in options)} "
                     f"of {len(options)} moves)")
            verified, se, _, steps = pairing.gains(shapes, [(options[j].shape, options[j].weights) for j in top],
                                                   seeds.draw(seeds.refine_stage(seed, r, stage + 1), verify))
            result.env_steps += steps
            passed: list[Move] = []
            for k in np.argsort(-verified, kind="stable"):
                move = options[top[k]]
                if verified[k] > _SIGNIFICANCE * se[k] and all(p.node != move.node for p in passed):
                    passed.append(move)
            if not passed:
                result.rounds.append(Round([], 0.0, float("nan"), []))
                note(f"round {r + 1}/{rounds}: {base.mean():.2f} on its screen; no move passed "
                     f"(best verified {verified.max():+.2f})")
                continue
            tries = [applied(tree, passed)] + ([applied(tree, passed[:1])] if len(passed) > 1 else [])
            check = seeds.draw(seeds.refine_stage(seed, r, stage + 2), verify)
            gain, _, check_base, steps = pairing.gains([tree, *tries],
                                                       [(k + 1, t.get_weights()) for k, t in enumerate(tries)], check)
            result.env_steps += steps
            if gain[0] > 0:
                taken, g, new = [m.text for m in passed], float(gain[0]), tries[0]
            elif len(passed) > 1 and gain[1] > 0:  # the combination lost: its moves interfere
                taken, g, new = [passed[0].text], float(gain[1]), tries[1]
            else:
                taken, g, new = [], 0.0, None
            result.rounds.append(Round(taken, g, float(check_base.mean() + g) if taken else float("nan"), check))
            note(f"round {r + 1}/{rounds}: {len(taken)} of {len(passed)} verified moves taken, {g:+.2f} on the "
                 f"check seeds" + (f": {'; '.join(taken)}" if taken else ""))
            if new is not None:
                tree = new
                result.policy = Policy(tree.copy(), space, env_id)
                result.policy.tree.reset_activation_counts()
                on_round(result.policy)
    result.paired, result.played = pairing.paired, pairing.played
    return result
