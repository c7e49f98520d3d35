"""treevo refine: a paired local search over axis thresholds and constant leaves' actions."""

import numpy as np
import pytest

import treevo
from treevo.cli import main
from treevo.envs import make_env, run_episode, trajectories
from treevo.policy import Policy
from hypothesis import given, settings
from hypothesis import strategies as st

from treevo.refine import (THRESHOLD_STEPS, Split, applied, best_split, feature_change_moves, grown, matching_threshold,
                           moves, refine)

ENV = "treevo/CartPole-v1"  # native: a round's episodes take milliseconds


def axis_policy(left_action: int, right_action: int, threshold: float = 0.0) -> Policy:
    """x[2] (the pole's angle) >= threshold: left leaf, else right leaf; each leaf one action."""
    def leaf(action):
        return {"function": "constant", "inputs": 4, "outputs": 2, "weights": np.eye(2)[action].tolist()}
    tree = treevo.Tree.from_dict({"function": "axis", "inputs": 4, "outputs": 1, "feature": 2,
                                  "weights": [threshold], "left": leaf(left_action), "right": leaf(right_action)})
    return Policy(tree, make_env(ENV).action_space, ENV)


def mean_return(policy: Policy, seeds: list[int]) -> float:
    env = make_env(ENV)
    return float(np.mean([run_episode(env, policy, s, 500).raw_return for s in seeds]))


def test_moves_are_every_threshold_step_and_every_other_action_of_each_leaf():
    policy = axis_policy(0, 0)
    found = moves(policy, policy.tree.get_weights(), np.array([1.0, 1.0, 0.5, 1.0]))
    thresholds = [m.weights[0] for m in found if m.node == 0]
    np.testing.assert_allclose(thresholds, [-0.15, -0.05, 0.05, 0.15])  # THRESHOLD_STEPS each way, x std 0.5
    assert THRESHOLD_STEPS == (0.1, 0.3)
    finer = moves(policy, policy.tree.get_weights(), np.array([1.0, 1.0, 0.5, 1.0]), (0.02,))
    np.testing.assert_allclose([m.weights[0] for m in finer if m.node == 0], [-0.01, 0.01])
    leaves = [m.weights[1:].tolist() for m in found if m.node != 0]
    assert leaves == [[0.0, 1.0, 1.0, 0.0], [1.0, 0.0, 0.0, 1.0]]  # each leaf in turn to action 1


def test_a_wrong_leaf_is_fixed_and_a_taken_round_gains_exactly_what_it_reports_on_its_check_seeds():
    policy = axis_policy(0, 0)  # pushes left whatever the pole does
    result = refine(policy, None, rounds=1, screen=8, verify=12, candidates=4, workers=1)
    (round_,) = result.rounds
    assert round_.moves and round_.gain > 0
    refined = result.policy
    assert refined.tree.to_dict().keys() == policy.tree.to_dict().keys()
    assert refined.tree.num_weights == policy.tree.num_weights and refined.tree.axis_features().tolist() == [2, -1, -1, -1, -1]
    check = round_.check
    assert mean_return(refined, check) - mean_return(policy, check) == pytest.approx(round_.gain)
    assert mean_return(refined, check) == pytest.approx(round_.score)
    # Balancing needs the leaves to push towards the side the pole falls to.
    assert [int(np.argmax(refined.tree.get_weights()[i:i + 2])) for i in (1, 3)] == [1, 0]


def test_no_round_takes_a_move_that_lost_on_its_check_seeds_and_the_search_is_reproducible():
    policy = axis_policy(1, 0, threshold=0.15)  # balances, with its threshold off
    runs = [refine(policy, None, rounds=3, screen=6, verify=8, candidates=3, seed=5, workers=1) for _ in range(2)]
    for r in runs[0].rounds:
        assert (r.gain > 0) == bool(r.moves)
    np.testing.assert_array_equal(runs[0].policy.tree.get_weights(), runs[1].policy.tree.get_weights())
    assert runs[0].env_steps == runs[1].env_steps > 0


def test_a_tree_with_nothing_to_move_is_refused_by_name():
    tree = treevo.Tree(4, 2, leaf="perceptron", seed=0)
    with pytest.raises(ValueError, match="axis thresholds and discrete constant leaves; the tree has neither"):
        refine(Policy(tree, make_env(ENV).action_space, ENV), None)


@pytest.mark.parametrize("kwargs, message", [
    ({"rounds": 0}, "rounds: expected at least 1, got 0"),
    ({"screen": 1}, "screen: expected at least 2, got 1"),
    ({"verify": 1}, "verify: expected at least 2, got 1"),
    ({"candidates": 0}, "candidates: expected at least 1, got 0"),
    ({"split_focus": 0.0}, r"split_focus: expected a share in \(0, 1\], got 0.0"),
    ({"teacher_episodes": 0}, "teacher_episodes: expected at least 1, got 0"),
    ({"split_window": -1}, "split_window: expected at least 0, got -1"),
    ({"threshold_steps": (0.1, -0.1)},
     r"threshold_steps: expected distinct positive numbers \(in feature stds\), got \[0.1, -0.1\]"),
    ({"threshold_steps": ()}, r"threshold_steps: expected distinct positive numbers"),
    ({"threshold_steps": (0.1, 0.1)}, r"threshold_steps: expected distinct positive numbers"),
])
def test_bad_arguments_are_named(kwargs, message):
    with pytest.raises(ValueError, match=message):
        refine(axis_policy(0, 0), None, **kwargs)


def test_cli_writes_the_refined_tree_and_refuses_to_overwrite(tmp_path, capsys):
    source = tmp_path / "axis.json"
    axis_policy(0, 0).save(source)
    args = ["refine", str(source), "--rounds", "1", "--screen", "4", "--verify", "4", "--workers", "1", "--quiet"]
    assert main(args) == 0
    out = tmp_path / "axis-refined.json"
    assert f"{out}: " in capsys.readouterr().out
    assert Policy.load(out).tree.split == "axis"
    assert main(args) == 2
    assert "exists; pass --overwrite" in capsys.readouterr().err
    assert main(args + ["--overwrite"]) == 0
    assert main(args + ["--overwrite", "--feature-moves", "--teacher-episodes", "3"]) == 0
    capsys.readouterr()
    # The library names its parameters; the command line words them as the flags that set them.
    assert main(["refine", str(source), "--rounds", "0", "--out", str(tmp_path / "x.json")]) == 2
    assert "treevo refine: error: --rounds: expected at least 1, got 0\n" == capsys.readouterr().err
    assert not (tmp_path / "x.json").exists()
    assert main(["refine", str(source), "--threshold-steps", "0.1", "0", "--out", str(tmp_path / "x.json")]) == 2
    assert "--threshold-steps: expected distinct positive numbers" in capsys.readouterr().err
    assert main(["refine", str(source), "--teacher", str(source), "--rollout-splits", "--out", str(tmp_path / "y")]) == 2
    assert "error: --teacher and --rollout-splits: split moves take their labels" in capsys.readouterr().err
    assert not (tmp_path / "x.json").exists()


class _FakePairing:
    """Gains row[0] on every seed; the current tree returns the seed's number."""

    def __init__(self):
        self.calls = []

    def gains(self, shapes, rows, seeds):
        self.calls.append((len(rows), len(seeds)))
        means = np.array([w[0] for _, w in rows])
        return means, np.zeros(len(rows)), np.asarray(seeds, dtype=float), len(rows) * len(seeds)


def test_successive_halving_keeps_the_best_moves_and_doubles_the_seeds_each_stage():
    from treevo.refine import Move, _screen
    gains = np.random.default_rng(0).permutation(40).astype(float)
    options = [Move(i, np.array([g]), str(i)) for i, g in enumerate(gains)]
    pairing, stages = _FakePairing(), []
    top, base, steps, last = _screen(pairing, [None], options, 3, 5,
                                     lambda stage, n: stages.append((stage, n)) or list(range(100 * stage, 100 * stage + n)),
                                     np.random.default_rng(0))
    assert [gains[j] for j in top] == [39, 38, 37, 36, 35]
    assert stages == [(0, 3), (1, 6), (2, 12), (3, 24)] and last == 3
    assert pairing.calls == [(40, 3), (20, 6), (10, 12), (5, 24)]  # the moves left, on the stage's seeds
    assert steps == 40 * 3 + 20 * 6 + 10 * 12 + 5 * 24 and base.tolist() == [0.0, 1.0, 2.0]


def test_ties_in_the_screen_are_cut_in_a_drawn_order_not_the_lists():
    """Moves no episode reaches gain exactly 0; in the list's order the last listed (the split
    moves) would always be cut."""
    from treevo.refine import Move, _screen
    gains = np.zeros(40)
    gains[39] = 1.0  # the one move that gains, listed last
    options = [Move(i, np.array([g]), str(i)) for i, g in enumerate(gains)]
    kept = []
    for seed in range(10):
        top, *_ = _screen(_FakePairing(), [None], options, 3, 5, lambda stage, n: list(range(n)),
                          np.random.default_rng(seed))
        assert top[0] == 39 and len(top) == 5
        kept.append(tuple(top[1:]))
    tied = {j for k in kept for j in k}
    assert len(set(kept)) > 1 and any(j >= 20 for j in tied) and tied != {0, 1, 2, 3}
    again, *_ = _screen(_FakePairing(), [None], options, 3, 5, lambda stage, n: list(range(n)), np.random.default_rng(0))
    assert tuple(again[1:]) == kept[0]  # drawn from the seed: reproducible


class _EveryEpisode:
    """An evaluator that records what it is asked to play, around a serial one."""

    def __init__(self):
        from treevo.evaluation import SerialEvaluator
        from treevo.runner import EpisodeSettings
        self.inner, self.asked = SerialEvaluator(EpisodeSettings(ENV)), 0

    def set_tree(self, tree):
        self.inner.set_tree(tree)

    def evaluate(self, rows, seeds):
        self.asked += len(rows) * len(seeds)
        return self.inner.evaluate(rows, seeds)

    def trajectories(self, tree, seeds):  # the current tree's: not a move's, not counted
        return self.inner.trajectories(tree, seeds)


def _serial():
    from treevo.evaluation import SerialEvaluator
    from treevo.runner import EpisodeSettings
    return SerialEvaluator(EpisodeSettings(ENV))


def _deep_axis_policy(features, thresholds, actions) -> Policy:
    """A complete axis tree of depth 2: the root tests features[0], its children features[1:]."""
    def leaf(a):
        return {"function": "constant", "inputs": 4, "outputs": 2, "weights": np.eye(2)[a].tolist()}

    def split(f, t, left, right):
        return {"function": "axis", "inputs": 4, "outputs": 1, "feature": f, "weights": [t], "left": left, "right": right}
    tree = split(features[0], thresholds[0], split(features[1], thresholds[1], leaf(actions[0]), leaf(actions[1])),
                 split(features[2], thresholds[2], leaf(actions[2]), leaf(actions[3])))
    return Policy(treevo.Tree.from_dict(tree), make_env(ENV).action_space, ENV)


@settings(max_examples=15, deadline=None)
@given(features=st.lists(st.integers(0, 3), min_size=3, max_size=3),
       thresholds=st.lists(st.floats(-0.3, 0.3), min_size=3, max_size=3),
       actions=st.lists(st.integers(0, 1), min_size=4, max_size=4), seed=st.integers(0, 2**31 - 1))
def test_the_gains_are_those_of_every_episode_played_though_unchanged_episodes_are_not(features, thresholds,
                                                                                      actions, seed):
    from treevo.refine import _Pairing
    policy = _deep_axis_policy(features, thresholds, actions)
    tree = policy.tree
    rows = [(0, m.weights) for m in moves(policy, tree.get_weights(), np.array([1.0, 1.0, 0.2, 1.0]))]
    seeds = [int(s) for s in np.random.default_rng(seed).integers(0, 2**31, size=6)]
    evaluator = _EveryEpisode()
    pairing = _Pairing(evaluator)
    mean, se, base, steps = pairing.gains([tree], rows, seeds)
    every = np.array([[run_episode(make_env(ENV), Policy(_with(tree, w), policy.action_space), s, 500).raw_return
                       for s in seeds] for _, w in rows])
    current = np.array([run_episode(make_env(ENV), policy, s, 500).raw_return for s in seeds])
    np.testing.assert_array_equal(base, current)
    np.testing.assert_array_equal(mean, (every - current).mean(axis=1))
    np.testing.assert_array_equal(se, (every - current).std(axis=1, ddof=1) / np.sqrt(len(seeds)))
    assert evaluator.asked == pairing.played <= pairing.paired == len(rows) * len(seeds)


def _with(tree, weights):
    out = tree.copy()
    out.set_weights(weights)
    return out


def test_a_move_no_state_of_the_current_trees_episodes_reaches_plays_no_episode():
    from treevo.refine import _Pairing
    # The pole's angle never reaches 10 radians: the root's left leaf is never reached.
    policy = _deep_axis_policy([2, 3, 3], [10.0, 0.0, 0.0], [0, 0, 0, 1])
    tree, evaluator = policy.tree, _EveryEpisode()
    pairing = _Pairing(evaluator)
    unreached = tree.get_weights()
    unreached[2:4] = [0.0, 1.0]  # the leaf under the root's x2 >= 10 side, first of its pair
    reached = tree.get_weights()
    reached[7:] = [0.0, 1.0, 1.0, 0.0]  # both leaves of the other side: every state acts otherwise
    mean, _, _, _ = pairing.gains([tree], [(0, unreached), (0, reached)], [1, 2, 3, 4])
    assert mean[0] == 0.0 and pairing.played == evaluator.asked == 4  # the other move, on each seed


def test_each_move_names_its_node():
    policy = axis_policy(0, 0)
    texts = [m.text for m in moves(policy, policy.tree.get_weights(), np.ones(4))]
    assert texts[0] == "axis split 1 (x2): threshold 0 -> -0.3"
    assert texts[-2:] == ["constant leaf 1: action 0 -> 1", "constant leaf 2: action 0 -> 1"]


def test_best_split_finds_where_the_teacher_switches_action():
    x = np.linspace(-1.0, 1.0, 41)
    labels = np.where(x >= 0.3, 2, 0)  # the leaf says 0 everywhere; the teacher says 2 from 0.3 on
    gain, threshold, above, action = best_split(x, labels, 0, 3)
    assert (gain, above, action) == (int((x >= 0.3).sum()), True, 2)
    assert x[x < 0.3].max() < threshold < 0.3
    gain, threshold, above, action = best_split(-x, labels, 0, 3)  # the same, mirrored: below the cut
    assert (gain, above, action) == (int((x >= 0.3).sum()), False, 2) and -0.3 < threshold
    assert best_split(x, np.zeros(41, dtype=np.int64), 0, 3)[0] == 0  # the teacher agrees: nothing to gain


@settings(max_examples=30, deadline=None)
@given(leaf=st.sampled_from([1, 2]), feature=st.integers(0, 3), threshold=st.floats(-0.2, 0.2),
       above=st.booleans(), action=st.integers(0, 1), seed=st.integers(0, 2**31 - 1))
def test_a_grown_split_acts_as_the_leaf_until_its_child_takes_the_action_on_its_side_only(
        leaf, feature, threshold, above, action, seed):
    tree = axis_policy(1, 0).tree
    states = np.random.default_rng(seed).normal(0.0, 0.2, size=(64, 4))
    split = Split(leaf, feature, threshold, above, action, 1)
    shape, moved = grown(tree, {leaf: split})
    assert shape.num_leaves == 3
    same = [tree.activate(x).tolist() for x in states]
    assert [shape.activate(x).tolist() for x in states] == same  # both children copy the leaf: bit for bit
    w = shape.get_weights()
    w[moved[leaf]:moved[leaf] + 2] = np.eye(2)[action]
    shape.set_weights(w)
    assert applied(tree, [_split_move(tree, split)]).get_weights().tolist() == w.tolist()
    for x, before in zip(states, same):
        inside = tree.leaf_index(x) == leaf and (x[feature] >= threshold) == above
        assert shape.activate(x).tolist() == (np.eye(2)[action].tolist() if inside else before)


def _split_move(tree, split):
    from treevo.refine import split_moves
    (move,) = split_moves(Policy(tree, make_env(ENV).action_space, ENV), [{split.leaf: split}])[1]
    return move


def test_a_teacher_splits_a_leaf_where_it_acts_otherwise_and_the_gain_replays():
    teacher = axis_policy(1, 0)  # balances: pushes towards the side the pole falls to
    leaf = {"function": "constant", "inputs": 4, "outputs": 2, "weights": [1.0, 0.0]}
    student = Policy(treevo.Tree.from_dict(leaf), make_env(ENV).action_space, ENV)  # one leaf: always left
    runs = [refine(student, None, rounds=1, screen=8, verify=12, candidates=4, workers=1, teacher=teacher,
                   teacher_episodes=5, split_focus=1.0) for _ in range(2)]
    (round_,) = runs[0].rounds
    assert round_.moves and round_.moves[0].startswith("constant leaf 1: where x2 >= ")
    refined = runs[0].policy
    assert refined.tree.num_leaves == 2 and refined.tree.axis_features().tolist() == [2, -1, -1, -1, -1]
    assert abs(refined.tree.get_weights()[0]) < 0.01  # the teacher's threshold, 0, up to its states' spacing
    assert refined.tree.activation_counts().sum() == 0  # the teacher's episodes leave no counts behind
    assert runs[0].env_steps == runs[1].env_steps
    assert refined.tree.to_dict() == runs[1].policy.tree.to_dict()
    assert mean_return(refined, round_.check) - mean_return(student, round_.check) == pytest.approx(round_.gain)
    assert student.tree.num_leaves == 1  # the given policy is not changed


def _box_policy_without_constant_leaves() -> Policy:
    tree = treevo.Tree.from_dict({"function": "axis", "inputs": 3, "outputs": 1, "feature": 2, "weights": [0.0],
                                  "left": {"function": "linear", "inputs": 3, "outputs": 1, "weights": [0.0] * 4},
                                  "right": {"function": "linear", "inputs": 3, "outputs": 1, "weights": [0.0] * 4}})
    return Policy(tree, treevo.ActionSpace.box([-1.0], [1.0]), "treevo/Pendulum-v1")


def test_a_teacher_of_other_actions_or_without_leaves_to_split_is_refused_by_name():
    other = Policy(treevo.Tree(5, 2, leaf="constant", seed=0), make_env(ENV).action_space, ENV)  # 5 inputs
    with pytest.raises(ValueError, match="teacher: expected a policy of the same observations"):
        refine(axis_policy(0, 0), None, teacher=other)
    box = _box_policy_without_constant_leaves()
    with pytest.raises(ValueError, match="split moves split discrete constant leaves; the tree has none"):
        refine(box, None, teacher=box)


def test_cli_refines_with_a_teacher(tmp_path, capsys):
    source, teacher = tmp_path / "leaf.json", tmp_path / "teacher.json"
    Policy(treevo.Tree.from_dict({"function": "constant", "inputs": 4, "outputs": 2, "weights": [1.0, 0.0]}),
           make_env(ENV).action_space, ENV).save(source)
    axis_policy(1, 0).save(teacher)
    assert main(["refine", str(source), "--teacher", str(teacher), "--teacher-episodes", "5", "--split-focus", "1", "--rounds", "1",
                 "--screen", "8", "--verify", "12", "--candidates", "4", "--workers", "1", "--quiet"]) == 0
    assert Policy.load(tmp_path / "leaf-refined.json").tree.num_leaves == 2
    assert main(["refine", str(source), "--teacher", str(tmp_path / "missing.json"), "--overwrite"]) == 2


@pytest.mark.parametrize("focus, window", [(1.0, 0), (0.5, 0), (0.2, 0), (0.5, 3), (1.0, 10**6)])
def test_the_teacher_labels_the_states_of_the_worst_episodes_only(focus, window):
    from treevo.refine import _teacher_labels
    student, teacher = axis_policy(0, 1), axis_policy(1, 0)  # the student pushes the wrong way: short episodes
    seeds = list(range(10))
    env = make_env(ENV)
    played = []
    for s in seeds:
        states = []
        played.append((run_episode(env, student, s, 500, trajectory=states).raw_return, states))
    worst = sorted(played, key=lambda p: p[0])[:round(focus * len(seeds))]
    states, labels, steps = _teacher_labels(_serial(), student, teacher, seeds, focus, window)
    assert steps == sum(len(s) for _, s in played)
    assert sorted(map(tuple, states)) == sorted(tuple(x) for _, s in worst for x in (s[-window:] if window else s))
    assert len(states) == sum(min(len(s), window or len(s)) for _, s in worst)
    assert labels.tolist() == [teacher.act(x) for x in states]


def test_a_replayed_episode_is_the_episode_and_rollout_labels_are_the_best_replays():
    from treevo.envs import replayed_episode
    from treevo.evaluation import ProcessEvaluator
    from treevo.refine import _rollout_labels
    from treevo.runner import EpisodeSettings
    student = axis_policy(1, 1, threshold=0.0)  # always right: the pole falls within a few dozen steps
    env = make_env(ENV)
    seeds = [3, 4, 5]
    states, labels, steps = _rollout_labels(_serial(), student, seeds, 1.0, 5)
    pool = ProcessEvaluator(EpisodeSettings(ENV), workers=2)
    try:  # the replays on the workers give the same labels
        on_pool = _rollout_labels(pool, student, seeds, 1.0, 5)
    finally:
        pool.close()
    np.testing.assert_array_equal(on_pool[0], states)
    assert on_pool[1].tolist() == labels.tolist() and on_pool[2] == steps
    assert len(states) == 15 and steps > sum(run_episode(env, student, s, 500).steps for s in seeds)
    assert set(labels.tolist()) <= {0, 1} and 0 in labels  # pushing left somewhere at the end lasts longer
    act, k = student.actor(), 0
    for s in seeds:
        trajectory = []
        episode = run_episode(env, student, s, 500, trajectory=trajectory)
        taken = [act(x) for x in trajectory]
        assert replayed_episode(env, student, s, taken, 500) == episode
        assert replayed_episode(env, student, s, taken[:4], 500) == episode
        for t in range(len(trajectory) - 5, len(trajectory)):  # each label's replay: better where it differs
            ret = replayed_episode(env, student, s, taken[:t] + [labels[k]], 500).raw_return
            assert ret > episode.raw_return if labels[k] != taken[t] else ret == episode.raw_return
            k += 1


def test_rollout_splits_propose_split_moves_without_a_teacher():
    leaf = {"function": "constant", "inputs": 4, "outputs": 2, "weights": [1.0, 0.0]}
    student = Policy(treevo.Tree.from_dict(leaf), make_env(ENV).action_space, ENV)  # one leaf: always left
    notes: list[str] = []
    kwargs = dict(rounds=1, screen=8, verify=12, candidates=4, workers=1, teacher_episodes=5, split_focus=1.0,
                  split_features=4)
    with_rollouts = refine(student, None, rollout=True, note=notes.append, **kwargs)
    (line,) = [n for n in notes if "split a leaf" in n]
    assert "(4 of 5 moves)" in line  # one split per feature of the leaf, beside the leaf's own action move
    assert with_rollouts.env_steps > refine(student, None, **kwargs).env_steps  # the replays are counted
    assert with_rollouts.policy.tree.to_dict() == refine(student, None, rollout=True, **kwargs).policy.tree.to_dict()
    with pytest.raises(ValueError, match="teacher and rollout: split moves take their labels from one"):
        refine(student, None, rollout=True, teacher=axis_policy(1, 0))
    box = _box_policy_without_constant_leaves()
    with pytest.raises(ValueError, match="rollout: split moves split discrete constant leaves"):
        refine(box, None, rollout=True)


@settings(max_examples=60, deadline=None)
@given(values=st.lists(st.integers(-3, 3), min_size=1, max_size=30), data=st.data())
def test_the_matching_threshold_routes_the_most_states_as_before(values, data):
    x = np.array(values, dtype=np.float64) / 2
    left = np.array(data.draw(st.lists(st.booleans(), min_size=len(x), max_size=len(x))))
    agree, t = matching_threshold(x, left)
    cuts = np.unique(x)
    if cuts.size == 1:
        assert (agree, t) == (0, 0.0)
        return
    brute = max(int(np.sum((x >= c) == left)) for c in (cuts[1:] + cuts[:-1]) / 2)
    assert agree == brute == int(np.sum((x >= t) == left))
    assert np.any(np.isclose(t, (cuts[1:] + cuts[:-1]) / 2))  # halfway between two values


def test_a_feature_move_tests_another_feature_and_routes_its_states_as_it_says():
    from treevo.refine import _preorder
    policy = _deep_axis_policy([2, 3, 3], [0.0, 0.0, 0.0], [0, 1, 1, 0])
    tree = policy.tree
    env = make_env(ENV)
    states = np.asarray([x for played, _ in trajectories(env, policy, range(5), 500) for x in played])
    shapes, found = feature_change_moves(tree, states, 3)
    assert found and [m.shape for m in found] == list(range(3, 3 + len(found)))
    reached = np.array([tree.leaf_index(x) for x in states])
    splits = {first: i for i, (d, first) in enumerate(_preorder(tree.to_dict())) if d["function"] == "axis"}
    left_child = {0: range(1, 4), 1: range(2, 3), 4: range(5, 6)}  # the pre-order nodes under each left child
    subtree = {0: range(0, 7), 1: range(1, 4), 4: range(4, 7)}
    for shape, move in zip(shapes, found):
        node = splits[move.node]
        assert _preorder(shape.to_dict())[node][0]["feature"] == move.feature
        assert _preorder(tree.to_dict())[node][0]["feature"] != move.feature
        np.testing.assert_array_equal(shape.get_weights(), move.weights)
        assert applied(tree, [move]).to_dict() == shape.to_dict()  # a taken move is the tree screened
        agree, total = map(int, move.text.split("(")[1].split(" states")[0].split(" of "))
        here = np.isin(reached, subtree[node])
        assert total == here.sum()
        before = np.isin(reached[here], left_child[node])
        after = np.isin([shape.leaf_index(x) for x in states[here]], left_child[node])
        assert np.sum(after == before) == agree > max(before.sum(), (~before).sum())


def test_refine_with_feature_moves_is_reproducible_and_takes_moves_that_keep_the_layout():
    policy = _deep_axis_policy([0, 3, 1], [0.0, 0.0, 0.0], [0, 1, 1, 0])
    a = refine(policy, None, rounds=2, screen=4, verify=8, candidates=4, seed=3, feature_moves=True,
               teacher_episodes=6)
    b = refine(policy, None, rounds=2, screen=4, verify=8, candidates=4, seed=3, feature_moves=True,
               teacher_episodes=6)
    assert a.policy.to_dict() == b.policy.to_dict() and [r.moves for r in a.rounds] == [r.moves for r in b.rounds]
    assert a.policy.tree.num_weights == policy.tree.num_weights
    notes: list[str] = []
    refine(policy, None, rounds=1, screen=4, verify=8, candidates=4, seed=3, feature_moves=True, teacher_episodes=6,
           note=notes.append)
    (line,) = [n for n in notes if "change a split's feature" in n]
    assert int(line.split("(")[1].split(" of")[0]) > 0  # among the moves screened


def test_the_matching_threshold_separates_adjacent_doubles():
    low = 1.0
    high = float(np.nextafter(low, 2.0))
    agree, t = matching_threshold(np.array([low, high]), np.array([False, True]))
    assert agree == 2 and low < t <= high  # halfway rounds to `low`: the threshold is `high`


def test_a_feature_move_and_a_threshold_move_on_one_split_name_the_same_node():
    policy = _deep_axis_policy([2, 3, 3], [0.0, 0.0, 0.0], [0, 1, 1, 0])
    env = make_env(ENV)
    states = np.asarray([x for played, _ in trajectories(env, policy, range(5), 500) for x in played])
    _, changing = feature_change_moves(policy.tree, states, 1)
    stepping = [m for m in moves(policy, policy.tree.get_weights(), np.ones(4)) if m.text.startswith("axis split")]
    assert {m.node for m in changing} <= {m.node for m in stepping}  # so refine never takes both on one split


def test_a_tree_with_a_frozen_node_is_refused_by_name():
    spec = axis_policy(0, 1).tree.to_dict()
    spec["right"]["learnable"] = False
    policy = Policy(treevo.Tree.from_dict(spec), make_env(ENV).action_space, ENV)
    with pytest.raises(ValueError, match=r"node 2 \(pre-order\) is frozen"):
        refine(policy, None, rounds=1)
