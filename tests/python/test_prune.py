"""treevo prune: a tree without the branches its own episodes never reach."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import treevo
from treevo.cli import main
from treevo.envs import make_env, run_episode
from treevo.policy import Policy
from treevo import seeds
from treevo.prune import prune

ENV = "treevo/CartPole-v1"  # native: episodes take microseconds


def leaf(weights):
    return {"function": "constant", "inputs": 4, "outputs": 2, "weights": list(map(float, weights))}


def axis(feature, threshold, left, right):
    return {"function": "axis", "inputs": 4, "outputs": 1, "feature": feature, "weights": [float(threshold)],
            "left": left, "right": right}


def random_tree(rng, depth):
    """Axis splits on the cart-pole's features at thresholds within and beyond its states' range."""
    if depth == 0 or rng.random() < 0.25:
        return leaf(rng.normal(size=2))
    return axis(int(rng.integers(4)), rng.choice([-1, 1]) * rng.choice([0.01, 0.05, 0.3, 5.0]),
                random_tree(rng, depth - 1), random_tree(rng, depth - 1))


def policy_of(spec):
    return Policy(treevo.Tree.from_dict(spec), make_env(ENV).action_space, ENV)


def returns_and_counts(policy, seeds):
    env, tree = make_env(ENV), policy.tree.copy()
    tree.reset_activation_counts()
    played = Policy(tree, policy.action_space, ENV)
    returns = [run_episode(env, played, s, 500).raw_return for s in seeds]
    return returns, tree.to_dict()


def splits(d):
    return [] if "left" not in d else [d, *splits(d["left"]), *splits(d["right"])]


@settings(max_examples=40, deadline=None)
@given(seed=st.integers(0, 2**31 - 1), depth=st.integers(1, 5), episodes=st.integers(1, 6))
def test_the_pruned_tree_plays_its_episodes_alike_and_keeps_only_reached_splits_of_unlike_leaves(seed, depth,
                                                                                                    episodes):
    policy = policy_of(random_tree(np.random.default_rng(seed), depth))
    result = prune(policy, None, episodes, seed=seed)
    on = seeds.draw(seeds.prune(seed), episodes)
    before, _ = returns_and_counts(policy, on)
    after, counted = returns_and_counts(result.policy, on)
    assert after == before and result.score == pytest.approx(np.mean(before))
    assert result.policy.tree.num_nodes <= policy.tree.num_nodes
    space = policy.action_space
    for split in splits(counted):
        assert split["left"]["activations"] > 0 and split["right"]["activations"] > 0
        children = split["left"], split["right"]
        if all("left" not in c for c in children):
            assert space.decode(np.asarray(children[0]["weights"])) != space.decode(np.asarray(children[1]["weights"]))
    assert result.policy.tree.activation_counts().sum() == 0


def test_a_branch_no_state_reaches_goes_and_alike_leaves_become_one():
    never = axis(2, 100.0, leaf([0.0, 1.0]), leaf([1.0, 0.0]))  # the pole's angle is never >= 100: always right child
    alike = axis(3, 0.0, leaf([0.2, 0.9]), leaf([0.0, 1.0]))  # both push right, with other constants
    spec = axis(2, 0.0, never, alike)
    result = prune(policy_of(spec), None, 20)
    assert result.policy.tree.to_dict()["weights"] == [0.0]  # the root split stays: both sides are reached
    assert (result.nodes_before, result.leaves_before) == (7, 4)
    assert result.policy.tree.num_nodes == 3
    pruned = result.policy.tree.to_dict()
    assert pruned["left"]["weights"] == [1.0, 0.0] and pruned["right"]["weights"] == [0.2, 0.9]
    observations = np.random.default_rng(0).normal(0.0, 0.3, size=(200, 4))
    original = policy_of(spec)
    assert [result.policy.act(x) for x in observations] == [original.act(x) for x in observations]


def test_cli_writes_the_pruned_tree_refuses_to_overwrite_and_names_bad_arguments(tmp_path, capsys):
    source = tmp_path / "tree.json"
    policy_of(axis(2, 0.0, axis(2, 100.0, leaf([1, 0]), leaf([0, 1])), leaf([1, 0]))).save(source)
    args = ["prune", str(source), "--episodes", "5"]
    assert main(args) == 0
    out = tmp_path / "tree-pruned.json"
    assert f"{out}: 5 -> 3 nodes (3 -> 2 leaves)" in capsys.readouterr().out
    assert Policy.load(out).tree.num_leaves == 2
    assert main(args) == 2
    assert "exists; pass --overwrite" in capsys.readouterr().err
    assert main(["prune", str(source), "--episodes", "0", "--out", str(tmp_path / "x.json")]) == 2
    assert "--episodes: expected at least 1, got 0" in capsys.readouterr().err
    assert main(["prune", str(source), "--tolerance", "-1", "--out", str(tmp_path / "x.json")]) == 2
    assert "--tolerance: expected a finite number >= 0, got -1.0" in capsys.readouterr().err
    assert main(["prune", str(source), "--episodes", "5", "--tolerance", "1000", "--workers", "1",
                 "--out", str(tmp_path / "one.json")]) == 0
    assert Policy.load(tmp_path / "one.json").tree.num_leaves == 1  # anything goes: one leaf
    assert not (tmp_path / "x.json").exists()


def test_a_tolerance_collapses_the_splits_that_cost_least_and_the_result_scores_what_it_reports():
    useless = axis(0, 0.01, leaf([0, 1]), axis(3, 0.5, leaf([0, 1]), leaf([1, 0])))  # mostly "push right"
    policy = policy_of(axis(2, 0.0, useless, leaf([1, 0])))
    exact = prune(policy, None, 50)
    loose = prune(policy, None, 50, tolerance=1.0, workers=1)
    assert exact.policy.tree.num_leaves == 4 and loose.policy.tree.num_leaves == 2
    assert loose.policy.tree.rules() == policy_of(axis(2, 0.0, leaf([0, 1]), leaf([1, 0]))).tree.rules()
    assert loose.original == exact.score and loose.score >= loose.original - 1.0
    replayed, _ = returns_and_counts(loose.policy, seeds.draw(seeds.prune(0), 50))
    assert np.mean(replayed) == pytest.approx(loose.score)
    assert "score " in loose.text() and "before and after" in exact.text()


@settings(max_examples=15, deadline=None)
@given(seed=st.integers(0, 2**31 - 1), depth=st.integers(1, 4), tolerance=st.sampled_from([0.5, 5.0, 50.0]))
def test_a_tolerance_never_costs_more_than_it_allows_nor_keeps_more_leaves_than_the_exact_prune(seed, depth,
                                                                                                    tolerance):
    policy = policy_of(random_tree(np.random.default_rng(seed), depth))
    exact = prune(policy, None, 4, seed=seed)
    loose = prune(policy, None, 4, seed=seed, tolerance=tolerance, workers=1)
    assert loose.score >= loose.original - tolerance and loose.original == exact.score
    assert loose.policy.tree.num_leaves <= exact.policy.tree.num_leaves
    replayed, _ = returns_and_counts(loose.policy, seeds.draw(seeds.prune(seed), 4))
    assert np.mean(replayed) == pytest.approx(loose.score)


@pytest.mark.parametrize("tolerance", [-1.0, float("nan"), float("inf")])
def test_a_bad_tolerance_is_named(tolerance):
    with pytest.raises(ValueError, match="tolerance: expected a finite number >= 0"):
        prune(policy_of(leaf([1, 0])), None, 5, tolerance=tolerance)
