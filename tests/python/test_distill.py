"""treevo distill: an axis-split tree with constant leaves that imitates a policy."""

import json

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import treevo
from treevo.cli import main
from treevo import seeds
from treevo.distill import distill, tree_from_classifier
from treevo.envs import make_env, run_episode
from treevo.policy import Policy

sklearn_tree = pytest.importorskip("sklearn.tree")

ENV = "treevo/CartPole-v1"  # native: a round's episodes take milliseconds


def balancing_teacher() -> Policy:
    """Push right when 0.5 x_dot + 10 theta + 2 theta_dot > 0: balances CartPole for 500 steps."""
    tree = treevo.Tree.from_dict({"function": "linear", "inputs": 4, "outputs": 2,
                                  "weights": [0, 0, 0, 0, 0.0, 0.5, 10, 2, 0, 0]})
    return Policy(tree, make_env(ENV).action_space, ENV)


@settings(max_examples=40, deadline=None)
@given(features=st.integers(1, 5), classes=st.integers(2, 4), leaves=st.integers(2, 12),
       seed=st.integers(0, 2**32 - 1))
def test_the_tree_acts_as_the_classifier_predicts_also_on_its_thresholds(features, classes, leaves, seed):
    rng = np.random.default_rng(seed)
    # Rounded inputs put many states exactly on a threshold, where the two libraries' sides must agree.
    x = np.round(rng.normal(size=(200, features)), 1)
    y = rng.integers(0, classes, size=200)
    classifier = sklearn_tree.DecisionTreeClassifier(max_leaf_nodes=leaves, random_state=0).fit(x, y)
    tree = tree_from_classifier(classifier, features, classes)
    assert tree.num_leaves <= classifier.get_n_leaves() <= leaves
    assert no_split_of_two_leaves_with_one_action(tree.to_dict())
    on_thresholds = x[:20].copy()
    t = classifier.tree_
    for i in np.flatnonzero(t.children_left != -1):
        on_thresholds[i % 20, t.feature[i]] = t.threshold[i]
    # scikit-learn reads states as float32 (so do Box2D envs' observations): compare on such states,
    # including each threshold's neighbours below and above.
    near = [on_thresholds.astype(np.float32), np.nextafter(on_thresholds.astype(np.float32), np.float32(-np.inf)),
            np.nextafter(on_thresholds.astype(np.float32), np.float32(np.inf))]
    for states in [x, *near, rng.normal(size=(50, features))]:
        states = np.asarray(states, dtype=np.float32).astype(np.float64)
        acted = tree.activate_batch(states).argmax(axis=1)
        np.testing.assert_array_equal(acted, classifier.predict(states))


def no_split_of_two_leaves_with_one_action(node: dict) -> bool:
    if node["function"] == "constant":
        return True
    left, right = node["left"], node["right"]
    if left["function"] == right["function"] == "constant":
        if np.argmax(left["weights"]) == np.argmax(right["weights"]):
            return False
    return no_split_of_two_leaves_with_one_action(left) and no_split_of_two_leaves_with_one_action(right)


def test_a_small_tree_imitates_a_balancing_policy():
    result = distill(balancing_teacher(), None, 4, rounds=3, episodes=10)
    tree = result.policy.tree
    assert tree.num_leaves <= 4 and tree.split == "axis"
    assert "constant" in json.dumps(tree.to_dict()) and "linear" not in json.dumps(tree.to_dict())
    assert result.teacher == 500.0
    assert result.score >= 400.0  # CartPole is solved at 475; the teacher scores 500
    # The score is the kept tree's own: it replays on the seeds of the round it played.
    best = max(range(1, 4), key=lambda r: result.rounds[r].score)
    env = make_env(ENV)
    replay = np.mean([run_episode(env, result.policy, s, 500).raw_return for s in seeds.draw(seeds.distill(0, best), 10)])
    assert replay == result.score
    assert [r.leaves for r in result.rounds] == [0, 4, 4, 4]
    states = [r.states for r in result.rounds]
    assert states == sorted(states) and states[0] == 5000  # the teacher's 10 full episodes


def test_distill_is_reproducible_from_its_seed():
    a = distill(balancing_teacher(), None, 3, rounds=2, episodes=5, seed=7).policy.to_dict()
    b = distill(balancing_teacher(), None, 3, rounds=2, episodes=5, seed=7).policy.to_dict()
    c = distill(balancing_teacher(), None, 3, rounds=2, episodes=5, seed=8).policy.to_dict()
    assert a == b and a != c


def test_the_pools_workers_distill_the_tree_this_process_distills():
    # Gymnasium's CartPole, not the native one: its episodes play on the pool's workers.
    here = distill(balancing_teacher(), "CartPole-v1", 3, rounds=2, episodes=6, seed=3, workers=1)
    pool = distill(balancing_teacher(), "CartPole-v1", 3, rounds=2, episodes=6, seed=3, workers=2)
    assert pool.policy.to_dict() == here.policy.to_dict() and pool.rounds == here.rounds
    assert pool.policy.env_id == "CartPole-v1"


def test_an_unknown_env_is_said_before_any_worker_starts():
    with pytest.raises(ValueError, match="cannot make environment 'Nope-v0'"):
        distill(balancing_teacher(), "Nope-v0", 3, workers=2)


def test_the_trajectory_holds_every_observation_acted_on():
    env, teacher = make_env(ENV), balancing_teacher()
    states: list[np.ndarray] = []
    episode = run_episode(env, teacher, 3, 37, trajectory=states)
    assert episode.steps == len(states) == 37
    np.testing.assert_array_equal(states[0], np.asarray(env.reset(seed=3)[0], dtype=np.float64))


@pytest.mark.parametrize("kwargs, message", [
    ({"leaves": 1}, "leaves: expected at least 2, got 1"),
    ({"rounds": 0}, "rounds: expected at least 1, got 0"),
    ({"episodes": 0}, "episodes: expected at least 1, got 0"),
    ({"workers": -1}, r"workers: expected at least 0 \(0: one per core\), got -1"),
])
def test_bad_arguments_are_named(kwargs, message):
    args = {"leaves": 4} | kwargs
    with pytest.raises(ValueError, match=message):
        distill(balancing_teacher(), None, args.pop("leaves"), **args)


def test_continuous_actions_are_refused():
    tree = treevo.Tree(3, 1, leaf="linear", seed=0)
    teacher = Policy(tree, make_env("treevo/Pendulum-v1").action_space, "treevo/Pendulum-v1")
    with pytest.raises(ValueError, match="must be discrete; the teacher's is box"):
        distill(teacher, None, 4)


def test_cli_writes_the_tree_and_refuses_to_overwrite(tmp_path, capsys):
    teacher = tmp_path / "teacher.json"
    balancing_teacher().save(teacher)
    out = tmp_path / "axis.json"
    args = ["distill", str(teacher), "--leaves", "4", "--rounds", "2", "--episodes", "5", "--out", str(out), "--quiet"]
    assert main(args) == 0
    assert f"{out}: " in capsys.readouterr().out
    written = Policy.load(out)
    assert written.tree.split == "axis" and written.env_id == ENV
    assert main(args) == 2
    assert "exists; pass --overwrite" in capsys.readouterr().err
    assert main(args + ["--overwrite"]) == 0
    assert main(["distill", str(teacher), "--leaves", "1"]) == 2
    assert not (tmp_path / "teacher-axis1.json").exists()
