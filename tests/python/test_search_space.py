"""Search spaces: centred leaves and observation normalisation fold exactly into plain trees."""

import gymnasium as gym
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import treevo
from treevo.config import load_config
from treevo.held_out import evaluate_policy
from treevo.rundir import read_metrics
from treevo.runner import Episodes
from treevo.search_space import SearchSpace
from treevo.train import train


def grown(leaf, nodes, seed, inputs=3, outputs=2, split="linear"):
    tree = treevo.Tree(inputs, outputs, leaf=leaf, split=split, seed=seed)
    while tree.num_nodes < nodes:
        tree.add_node(seed + tree.num_nodes)
    return tree


@settings(max_examples=40, deadline=None)
@given(leaf=st.sampled_from(["constant", "linear", "perceptron"]), nodes=st.sampled_from([1, 3, 5, 7]),
       seed=st.integers(0, 1000), split=st.sampled_from(["linear", "axis"]))
def test_input_scaling_folds_into_the_weights(leaf, nodes, seed, split):
    rng = np.random.default_rng(seed)
    tree = grown(leaf, nodes, seed, split=split)
    weights = rng.uniform(-2, 2, tree.num_weights)
    shift, scale = rng.uniform(-1, 1, 3), rng.uniform(0.1, 3, 3)
    folded = tree.copy()
    folded.set_weights(tree.fold_input_scaling(weights, shift, scale))
    tree.set_weights(weights)
    for x in rng.uniform(-3, 3, (20, 3)):
        np.testing.assert_allclose(folded.activate(x), tree.activate((x - shift) * scale), rtol=1e-9, atol=1e-9)


def test_leaf_outputs_fold_into_linear_and_constant_leaves_only():
    rng = np.random.default_rng(0)
    for leaf in ("constant", "linear"):
        tree = grown(leaf, 5, 1)
        weights = rng.uniform(-1, 1, tree.num_weights)
        folded = tree.copy()
        folded.set_weights(tree.fold_leaf_outputs(weights, 0.5, 0.5))
        tree.set_weights(weights)
        for x in rng.uniform(-2, 2, (10, 3)):
            np.testing.assert_allclose(folded.activate(x), 0.5 * tree.activate(x) + 0.5, rtol=1e-12)
    with pytest.raises(ValueError, match="not perceptrons"):
        grown("perceptron", 1, 0).fold_leaf_outputs(np.zeros(8), 0.5, 0.5)
    population = rng.uniform(-1, 1, (4, grown("linear", 3, 2).num_weights))
    rows = grown("linear", 3, 2).fold_leaf_outputs(population, 2.0, -1.0)
    assert rows.shape == population.shape and not np.array_equal(rows, population)


def test_a_centred_leaf_at_zero_acts_at_the_box_centre():
    space = SearchSpace(3, centre_leaves=True, normalize=False)
    tree = treevo.Tree(3, 2, leaf="linear", seed=0)
    tree.set_weights(space.to_tree(tree, np.zeros(tree.num_weights)))
    policy = treevo.Policy(tree, gym.spaces.Box(np.array([-2.0, 0.0]), np.array([2.0, 4.0])))
    np.testing.assert_array_equal(policy.act(np.array([0.3, -1.0, 2.0])), [0.0, 2.0])
    np.testing.assert_array_equal(space.from_tree(tree, tree.get_weights()), np.zeros(tree.num_weights))


def test_the_normaliser_is_the_mean_and_std_of_what_was_observed():
    space = SearchSpace(2, centre_leaves=False, normalize=True)
    np.testing.assert_array_equal(space.shift_and_scale()[1], [1.0, 1.0])  # nothing seen: identity
    xs = np.array([[1.0, 5.0], [3.0, 5.0], [2.0, 5.0]])
    sums = np.concatenate([[len(xs)], xs.sum(axis=0), (xs**2).sum(axis=0)])
    space.observe(Episodes(np.zeros((1, 1)), np.ones((1, 1), dtype=np.int64), np.zeros((1, 1)), sums.reshape(1, 1, -1)))
    mean, scale = space.shift_and_scale()
    np.testing.assert_allclose(mean, [2.0, 5.0])
    np.testing.assert_allclose(scale, [1 / np.std([1.0, 3.0, 2.0]), 0.0])  # a constant input reads 0


NORMALISED = ["env.id=treevo/Pendulum-v1", "tree.leaf=linear", "optimizer.kind=ars", "optimizer.popsize=8",
              "optimizer.sigma0=0.05", "optimizer.normalize_observations=true", "growth.strategy=most-activated",
              "growth.stagnation_factor=0.05", "growth.max_nodes=5", "budget.target=none", "budget.generations=10",
              "budget.confirm_episodes=0", "env.episodes=2"]


def test_a_normalised_run_is_the_same_on_every_backend_and_saves_a_plain_policy(tmp_path, monkeypatch):
    config = load_config("configs/cartpole.toml", NORMALISED + ["evaluation.backend=serial"])
    train(config, tmp_path / "native")
    import treevo.evaluation

    monkeypatch.setattr(treevo.evaluation, "runs_natively", lambda settings: False)
    train(load_config("configs/cartpole.toml", NORMALISED + ["evaluation.backend=process", "evaluation.workers=2"]),
          tmp_path / "python")
    strip = lambda rows: [{k: v for k, v in r.items() if k != "elapsed_s"} for r in rows]  # noqa: E731
    rows = strip(read_metrics(tmp_path / "native"))
    assert rows == strip(read_metrics(tmp_path / "python"))
    assert any(r["grew"] for r in rows)
    # The saved best is a plain tree: played again it scores what training measured.
    best = treevo.Policy.load(tmp_path / "native/policies/best.json")
    trainer_best = max(r["generation_best"] for r in rows)
    from treevo.seeds import generation_seeds

    scores = [treevo.evaluate(best, generation_seeds(0, g, 2), max_steps=1000).returns.mean() for g in range(10)]
    assert trainer_best in scores
    assert evaluate_policy(best, episodes=3).returns.shape == (3,)


def _observed(space, rng, inputs=3):
    xs = rng.normal(rng.uniform(-2, 2, inputs), rng.uniform(0.2, 3, inputs), (50, inputs))
    space.sums = np.concatenate([[len(xs)], xs.sum(axis=0), (xs**2).sum(axis=0)])


@settings(max_examples=30, deadline=None)
@given(leaf=st.sampled_from(["constant", "linear"]), nodes=st.sampled_from([1, 3, 5]), seed=st.integers(0, 1000),
       split=st.sampled_from(["linear", "axis"]), centre=st.booleans())
def test_from_tree_inverts_to_tree_under_a_normaliser(leaf, nodes, seed, split, centre):
    # A policy to start from must be the point the search starts at, whatever moments it starts with.
    rng = np.random.default_rng(seed)
    tree = grown(leaf, nodes, seed, split=split)
    space = SearchSpace(3, centre_leaves=centre, normalize=True)
    _observed(space, rng)
    weights = rng.uniform(-2, 2, tree.num_weights)
    np.testing.assert_allclose(space.to_tree(tree, space.from_tree(tree, weights)), weights, rtol=1e-9, atol=1e-9)


def test_zero_terms_stay_zero_in_every_tree_of_the_space():
    rng = np.random.default_rng(4)
    tree = grown("linear", 3, 4)
    zero = (tree.weight_roles() <= 1) & (rng.uniform(size=tree.num_weights) < 0.5)
    assert zero[tree.weight_roles() == 1].any()  # a bias among them: the folds move biases
    space = SearchSpace(3, centre_leaves=True, normalize=True, zero_terms=zero)
    _observed(space, rng)
    points = rng.uniform(-1, 1, (6, tree.num_weights))
    rows = space.to_tree(tree, points)
    assert np.all(rows[:, zero] == 0.0) and np.all(rows[:, ~zero] != 0.0)
    # What the marks leave is the tree of the point with its marked coordinates at 0: a marked
    # input term moves no bias (through the normaliser's fold) either.
    unmarked = SearchSpace(3, centre_leaves=True, normalize=True)
    unmarked.sums = space.sums
    np.testing.assert_array_equal(rows[:, ~zero], unmarked.to_tree(tree, np.where(zero, 0.0, points))[:, ~zero])


START = ["optimizer.kind=ars", "optimizer.popsize=4", "optimizer.sigma0=0.05", "growth.strategy=none",
         "budget.target=none", "budget.generations=3", "budget.confirm_episodes=0", "env.episodes=2",
         "evaluation.backend=serial", "tree.leaf=linear", "optimizer.normalize_observations=true",
         "env.id=treevo/Pendulum-v1"]


def _start_policy(tmp_path):
    train(load_config("configs/cartpole.toml", START), tmp_path / "first")
    path = tmp_path / "first/policies/best.json"
    policy = treevo.Policy.load(path)
    w = policy.tree.get_weights()
    w[np.flatnonzero(policy.tree.weight_roles() <= 1)[1::2]] = 0.0  # a simplified policy: every other term gone, the bias too
    policy.tree.set_weights(w)
    policy.save(path)
    return path, policy


def test_a_normalised_search_from_a_policy_starts_at_that_policy(tmp_path):
    from treevo.train import Trainer

    path, policy = _start_policy(tmp_path)
    trainer = Trainer(load_config("configs/cartpole.toml", START + [f"tree.init={path}"]), tmp_path / "second")
    s = trainer.state
    assert s.space.sums[0] == 4 * 2 * 200 and s.env_steps == 4 * 2 * 200  # popsize x episodes, 200 steps each
    np.testing.assert_allclose(s.space.to_tree(trainer.tree, s.optimizer.mean), policy.tree.get_weights(),
                               rtol=1e-9, atol=1e-12)
    trainer.evaluator.close()


def test_keep_zeros_retrains_only_the_terms_a_policy_kept(tmp_path):
    path, policy = _start_policy(tmp_path)
    zero = (policy.tree.weight_roles() <= 1) & (policy.tree.get_weights() == 0.0)
    config = load_config("configs/cartpole.toml", START + [f"tree.init={path}", "tree.keep_zeros=true",
                                                           "budget.generations=4"])
    train(config, tmp_path / "second")
    rows = read_metrics(tmp_path / "second")
    best = treevo.Policy.load(tmp_path / "second/policies/best.json").tree.get_weights()
    assert zero[policy.tree.weight_roles() == 1].all() and np.all(best[zero] == 0.0)
    assert not np.array_equal(best[~zero], policy.tree.get_weights()[~zero]) and len(rows) == 4
