"""treevo simplify and the input terms it removes."""

import gymnasium as gym
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import treevo
from treevo.cli import main
from treevo.search_space import observation_moments
from treevo import seeds
from treevo.evaluation import opened
from treevo.simplify import _effects, simplify, substituting

ENV = "treevo/CartPole-v1"  # native: a simplification's many episodes take milliseconds


@settings(max_examples=40, deadline=None)
@given(inputs=st.integers(1, 5), outputs=st.integers(1, 3), leaf=st.sampled_from(["constant", "linear", "perceptron"]),
       growths=st.integers(0, 3), seed=st.integers(0, 2**32 - 1))
def test_input_terms_are_exactly_the_weights_that_multiply_an_input(inputs, outputs, leaf, growths, seed):
    tree = treevo.Tree(inputs, outputs, leaf=leaf, seed=seed)
    for g in range(growths):
        tree.add_node(seed + g)
    rng = np.random.default_rng(seed)
    tree.set_weights(rng.normal(size=tree.num_weights))
    terms, roles = tree.input_terms(), tree.weight_roles()
    assert terms.dtype == bool and terms.shape == roles.shape == (tree.num_weights,)
    np.testing.assert_array_equal(terms, roles == 0)
    # Every function but a constant leaf has one bias per output: splits 1, leaves `outputs`.
    leaves = tree.num_leaves
    assert np.count_nonzero(roles == 1) == (tree.num_nodes - leaves) + (0 if leaf == "constant" else leaves * outputs)
    assert np.count_nonzero(roles == 2) == (leaves * outputs if leaf == "constant" else 0)
    xs = rng.normal(size=(6, inputs))
    # Without its terms a tree ignores its input ...
    no_terms = tree.copy()
    no_terms.set_weights(np.where(terms, 0.0, tree.get_weights()))
    outputs_ = [no_terms.activate(x) for x in xs]
    assert all(np.array_equal(o, outputs_[0]) for o in outputs_)
    # ... and at x = 0 its terms change nothing, while every other weight reaches the output somewhere.
    changed = tree.copy()
    changed.set_weights(np.where(terms, rng.normal(size=tree.num_weights), tree.get_weights()))
    zero = np.zeros(inputs)
    assert np.array_equal(changed.activate(zero), tree.activate(zero))


@settings(max_examples=40, deadline=None)
@given(inputs=st.integers(1, 5), outputs=st.integers(1, 3), leaf=st.sampled_from(["linear", "perceptron"]),
       split=st.sampled_from(["linear", "axis"]), growths=st.integers(0, 3), seed=st.integers(0, 2**32 - 1))
def test_a_substituted_term_reads_its_inputs_mean(inputs, outputs, leaf, split, growths, seed):
    tree = treevo.Tree(inputs, outputs, leaf=leaf, split=split, seed=seed)
    for g in range(growths):
        tree.add_node(seed + g)
    rng = np.random.default_rng(seed)
    weights = rng.normal(size=tree.num_weights)
    tree.set_weights(weights)
    means = rng.normal(size=inputs)
    terms = np.flatnonzero(tree.input_terms())
    drop = rng.choice(terms, size=rng.integers(0, terms.size + 1), replace=False)
    row = substituting(tree, means)(weights, [drop])[0]
    assert np.all(row[drop] == 0.0)
    kept = np.setdiff1d(np.arange(tree.num_weights), drop)
    biases = tree.weight_roles() == 1
    np.testing.assert_array_equal(row[kept][~biases[kept]], weights[kept][~biases[kept]])  # terms, thresholds
    substituted = tree.copy()
    substituted.set_weights(row)
    # At x = means every removed term contributed what its bias now holds: the same outputs there.
    np.testing.assert_allclose(substituted.activate(means), tree.activate(means), rtol=1e-9, atol=1e-9)
    if leaf == "linear" and growths == 0:  # one leaf, W (outputs x inputs) row-major then b
        x = rng.normal(size=inputs)
        expected = tree.activate(x).copy()
        for j in drop:
            expected[j // inputs] += weights[j] * (means[j % inputs] - x[j % inputs])
        np.testing.assert_allclose(substituted.activate(x), expected, rtol=1e-9, atol=1e-9)


@settings(max_examples=30, deadline=None)
@given(inputs=st.integers(1, 5), outputs=st.integers(1, 3), split=st.sampled_from(["linear", "axis"]),
       growths=st.integers(0, 2), seed=st.integers(0, 2**32 - 1))
def test_a_terms_effect_is_its_weight_times_its_inputs_std(inputs, outputs, split, growths, seed):
    tree = treevo.Tree(inputs, outputs, leaf="linear", split=split, seed=seed)
    for g in range(growths):
        tree.add_node(seed + g)
    rng = np.random.default_rng(seed)
    weights = rng.normal(size=tree.num_weights)
    tree.set_weights(weights)
    stds = rng.uniform(0.1, 2.0, size=inputs)
    effects = _effects(tree, weights, stds)
    terms = tree.input_terms()
    assert np.all(np.isinf(effects[~terms])) and np.all(np.isfinite(effects[terms]))
    # Each term's input, read off the tree: the one input whose change moves that term's product.
    for j in np.flatnonzero(terms):
        assert np.isclose(effects[j] / abs(weights[j]), stds, rtol=1e-12).any()
    if growths == 0:  # one leaf: W (outputs x inputs) row-major
        np.testing.assert_array_equal(effects[terms], np.abs(weights[terms]) * np.tile(stds, outputs))


def test_order_effect_removes_the_small_terms_in_few_rounds():
    policy = balancing_policy(0.01)
    lines = []
    result = simplify(policy, None, episodes=3, tolerance=0.0, order="effect", note=lines.append)
    w = result.policy.tree.get_weights()
    assert np.all(w[[0, 1, 4, 5]] == 0) and result.terms_after < 8  # the four 0.01 terms went first
    removed = set(np.flatnonzero(w[:8] == 0))
    played = _played(policy, 3).observations
    _, stds = observation_moments(played.reshape(-1, played.shape[-1]).sum(axis=0))
    effects = _effects(policy.tree, policy.tree.get_weights(), stds)[:8]
    assert removed == set(np.argsort(effects, kind="stable")[:len(removed)].tolist())  # smallest effects first
    assert len(lines) <= 3  # in batches, not one round per term
    assert score(result.policy, 3) == result.score >= result.original


def balancing_policy(noise_terms: float) -> treevo.Policy:
    """Push toward the pole's fall (angle and angular velocity), plus small terms that do little."""
    tree = treevo.Tree(4, 2, leaf="linear", seed=0)
    z = np.array([noise_terms, noise_terms, 10.0, 2.0])
    tree.set_weights(np.concatenate([-z, z, [0.0, 0.0]]))  # W (2 x 4) row-major, then b
    return treevo.Policy(tree, gym.spaces.Discrete(2), env_id=ENV)


def _played(policy: treevo.Policy, episodes: int):
    with opened(ENV, observe=True) as ev:
        ev.set_tree(policy.tree)
        return ev.evaluate(policy.tree.get_weights()[None, :], seeds.draw(seeds.simplify(0), episodes))


def score(policy: treevo.Policy, episodes: int, seed: int = 0) -> float:
    return float(treevo.evaluate(policy, seeds.draw(seeds.simplify(seed), episodes)).raw_returns.mean())


@pytest.mark.parametrize("substitute", ["mean", "zero"])
@pytest.mark.parametrize("tolerance", [0.0, 50.0])
def test_simplify_removes_terms_and_never_scores_below_the_tolerance(tolerance, substitute):
    policy = balancing_policy(0.01)
    result = simplify(policy, None, episodes=5, tolerance=tolerance, substitute=substitute)
    assert result.original == pytest.approx(score(policy, 5))
    assert result.terms_after < result.terms_before == 8
    assert result.nonzero_after <= result.nonzero_before  # a substituted term may make a zero bias nonzero
    # What is written scores what simplify says, on its seeds, within the tolerance.
    assert score(result.policy, 5) == result.score >= result.original - tolerance
    w, before = result.policy.tree.get_weights(), policy.tree.get_weights()
    terms = policy.tree.input_terms()
    assert set(np.flatnonzero(w[terms])) <= set(np.flatnonzero(before[terms]))  # terms only removed
    if substitute == "zero":
        assert set(np.flatnonzero(w)) <= set(np.flatnonzero(before))  # only removals


def test_with_substitute_mean_a_removed_terms_average_lands_in_its_bias():
    policy = balancing_policy(0.01)  # biases 0
    result = simplify(policy, None, episodes=3, tolerance=50.0, keep_biases=True, substitute="mean")
    w = result.policy.tree.get_weights()
    assert result.terms_after < 8 and np.count_nonzero(w[8:]) == 2  # both outputs lost terms
    assert score(result.policy, 3) == result.score


def test_keep_biases_removes_only_input_terms():
    policy = balancing_policy(0.01)
    policy.tree.set_weights(np.concatenate([policy.tree.get_weights()[:8], [0.3, -0.2]]))
    result = simplify(policy, None, episodes=3, tolerance=500.0, keep_biases=True, substitute="zero")
    np.testing.assert_array_equal(result.policy.tree.get_weights()[8:], [0.3, -0.2])
    assert result.terms_after == 0  # a tolerance of 500 lets every input term go


def test_a_policy_without_terms_is_left_as_it_is():
    tree = treevo.Tree(4, 2, leaf="constant", seed=0)  # no input terms at all
    tree.set_weights([0.2, 0.7])
    policy = treevo.Policy(tree, gym.spaces.Discrete(2), env_id=ENV)
    result = simplify(policy, None, episodes=2, tolerance=0.0)
    assert result.terms_before == result.terms_after == 0
    np.testing.assert_array_equal(result.policy.tree.get_weights(), tree.get_weights())


def test_refit_is_kept_only_when_it_scores_higher():
    result = simplify(balancing_policy(0.01), None, episodes=3, tolerance=400.0, refit_generations=3)
    plain = simplify(balancing_policy(0.01), None, episodes=3, tolerance=400.0)
    assert result.score >= plain.score
    assert result.terms_after == plain.terms_after  # the same removals; zeros stay zero


def test_cli_simplify_writes_a_smaller_policy_and_refuses_to_overwrite(tmp_path, capsys):
    source = tmp_path / "p.json"
    balancing_policy(0.01).save(source)
    assert main(["simplify", str(source), "--episodes", "3", "--tolerance", "5", "--quiet"]) == 0
    out = tmp_path / "p-simplified.json"
    assert "input terms 8 ->" in capsys.readouterr().out
    small = treevo.Policy.load(out)
    assert np.count_nonzero(small.tree.get_weights()) < 8
    assert main(["simplify", str(source), "--episodes", "3", "--quiet"]) == 2
    assert "exists; pass --overwrite" in capsys.readouterr().err
    assert main(["simplify", str(source), "--tolerance", "-1", "--overwrite", "--quiet"]) == 2
    assert "--tolerance: expected a finite number >= 0, got -1.0" in capsys.readouterr().err
    assert main(["simplify", str(source), "--refit", "-1", "--overwrite", "--quiet"]) == 2
    assert "treevo simplify: error: --refit: expected at least 0, got -1\n" == capsys.readouterr().err
