"""add_node keeps the policy bit for bit: the invariant as a property."""

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

import treevo


@st.composite
def trees(draw):
    inputs = draw(st.integers(1, 24))
    outputs = draw(st.integers(1, 6))
    leaf = draw(st.sampled_from(["constant", "linear", "perceptron"]))
    split = draw(st.sampled_from(["linear", "axis"]))
    tree = treevo.Tree(inputs, outputs, leaf=leaf, split=split, seed=draw(st.integers(0, 2**32)))
    for _ in range(draw(st.integers(0, 14))):  # up to 29 nodes, so one more growth reaches 31
        tree.add_node(draw(st.integers(0, 2**63)))
    weights = np.random.default_rng(draw(st.integers(0, 2**32))).uniform(-2, 2, tree.num_weights)
    tree.set_weights(weights)
    return tree


@settings(max_examples=250, deadline=None)
@given(tree=trees(), growth_seed=st.integers(0, 2**64 - 1), obs_seed=st.integers(0, 2**32), data=st.data())
def test_growth_keeps_policy_and_map(tree, growth_seed, obs_seed, data):
    strategy = data.draw(st.sampled_from(["random", "most-activated"]))
    obs = np.random.default_rng(obs_seed).standard_normal((64, tree.inputs)).astype(np.float32) * 3
    before = np.stack([tree.activate(o) for o in obs])
    old_weights, old_nodes = tree.get_weights(), tree.num_nodes

    growth_map = tree.add_node(growth_seed, strategy=strategy)

    after = np.stack([tree.activate(o) for o in obs])
    np.testing.assert_array_equal(after, before)  # bit for bit
    assert tree.num_nodes == old_nodes + 2
    new_weights = tree.get_weights()
    assert growth_map.shape == new_weights.shape
    kept = growth_map >= 0
    np.testing.assert_array_equal(new_weights[kept], old_weights[growth_map[kept]])
    assert set(growth_map[kept].tolist()) == set(range(old_weights.size))
    # Fresh weights: a linear split's inputs + 1 where a root grew (deeper, the parent's split
    # is copied); an axis split's threshold at every growth (its feature is drawn anew).
    fresh = 1 if tree.split == "axis" else (tree.inputs + 1 if old_nodes == 1 else 0)
    assert (~kept).sum() == fresh
