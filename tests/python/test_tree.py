"""The Tree bindings: construction, activation, weights, growth, serialisation."""

import copy
import pickle
import subprocess
import sys

import numpy as np
import pytest

import treevo


def grown_tree(inputs=8, outputs=4, leaf="perceptron", growths=3, seed=0):
    tree = treevo.Tree(inputs, outputs, leaf=leaf, seed=seed)
    for k in range(growths):
        tree.add_node(seed + 100 + k)
    tree.set_weights(np.random.default_rng(seed).uniform(-1, 1, tree.num_weights))
    return tree


def test_single_leaf_sizes_follow_the_leaf_kind():
    assert treevo.Tree(8, 4, leaf="perceptron").num_weights == 4 * 9
    assert treevo.Tree(8, 4, leaf="linear").num_weights == 4 * 9
    assert treevo.Tree(8, 4, leaf="constant").num_weights == 4
    tree = treevo.Tree(3, 2, seed=0)
    assert (tree.inputs, tree.outputs, tree.num_nodes, tree.num_leaves, tree.depth) == (3, 2, 1, 1, 0)


def test_same_seed_same_weights_in_minus_one_to_one():
    a, b = treevo.Tree(5, 3, seed=7), treevo.Tree(5, 3, seed=7)
    np.testing.assert_array_equal(a.get_weights(), b.get_weights())
    assert np.all(np.abs(a.get_weights()) <= 1.0)
    assert not np.array_equal(a.get_weights(), treevo.Tree(5, 3, seed=8).get_weights())


def test_perceptron_leaf_is_logistic_of_affine():
    tree = treevo.Tree(2, 1, leaf="perceptron", seed=0)
    tree.set_weights(np.array([0.5, -1.0, 0.25]))
    obs = np.array([2.0, 3.0])
    expected = 1.0 / (1.0 + np.exp(-(0.5 * 2.0 - 1.0 * 3.0 + 0.25)))
    np.testing.assert_allclose(tree.activate(obs), [expected], rtol=1e-15)


@pytest.mark.parametrize("leaf", ["constant", "linear", "perceptron"])
def test_float32_float64_and_lists_give_the_same_output(leaf):
    tree = grown_tree(leaf=leaf)
    obs32 = np.random.default_rng(1).standard_normal(8).astype(np.float32)
    out32 = tree.activate(obs32)
    np.testing.assert_array_equal(out32, tree.activate(obs32.astype(np.float64)))
    np.testing.assert_array_equal(out32, tree.activate([float(x) for x in obs32]))
    assert out32.dtype == np.float64 and out32.shape == (4,)


def test_non_contiguous_observation_is_read_correctly():
    tree = grown_tree()
    wide = np.random.default_rng(2).standard_normal(16).astype(np.float32)
    np.testing.assert_array_equal(tree.activate(wide[::2]), tree.activate(np.ascontiguousarray(wide[::2])))


def test_other_dtypes_and_byte_orders_are_read_as_their_values():
    tree = grown_tree()
    obs = np.random.default_rng(4).standard_normal(8).astype(np.float32)
    expected = tree.activate(obs.astype(np.float64))
    for swapped in (obs.astype(">f4"), obs.astype(">f8")):  # not the native layout: never read as raw bytes
        np.testing.assert_array_equal(tree.activate(swapped), expected)
    ints = np.arange(8, dtype=np.int32) - 3
    np.testing.assert_array_equal(tree.activate(ints), tree.activate(ints.astype(np.float64)))
    with pytest.raises(ValueError, match="the observation has dtype <U1, which does not convert to float64"):
        tree.activate(np.array(["x"] * 8))


@pytest.mark.parametrize("obs", [np.zeros(7), np.zeros(9, np.float32), np.zeros((1, 8))])
def test_wrong_observation_shape_names_the_shapes(obs):
    with pytest.raises(ValueError, match=r"shape \(.*\).*takes \(8,\)"):
        grown_tree().activate(obs)


def test_batch_equals_one_by_one():
    tree = grown_tree(growths=5)
    obs = np.random.default_rng(3).standard_normal((50, 8)).astype(np.float32)
    batch = tree.activate_batch(obs)
    assert batch.shape == (50, 4)
    for row, out in zip(obs, batch):
        np.testing.assert_array_equal(tree.activate(row), out)
    np.testing.assert_array_equal(tree.activate_batch(obs.astype(np.float64)), batch)
    with pytest.raises(ValueError, match=r"activate_batch takes \(n, 8\)"):
        tree.activate_batch(obs[:, :7])


def test_weights_round_trip_and_errors_leave_the_tree_unchanged():
    tree = grown_tree()
    w = np.random.default_rng(4).standard_normal(tree.num_weights)
    tree.set_weights(w)
    np.testing.assert_array_equal(tree.get_weights(), w)
    for bad, message in [
        (w[:-1], rf"has {tree.num_weights} learnable weights, got {tree.num_weights - 1}"),
        (np.where(np.arange(w.size) == 3, np.nan, w), r"weights\[3\] is not finite"),
        (np.where(np.arange(w.size) == 0, np.inf, w), r"weights\[0\] is not finite"),
        (w.reshape(1, -1), r"1-D array"),
    ]:
        with pytest.raises(ValueError, match=message):
            tree.set_weights(bad)
        np.testing.assert_array_equal(tree.get_weights(), w)


def test_weights_are_pre_order_root_first():
    tree = treevo.Tree(2, 1, leaf="constant", seed=0)
    tree.add_node(0)  # root becomes a split with 3 weights, two constant leaves with 1 each
    assert tree.num_weights == 5
    tree.set_weights(np.array([1.0, 0.0, 0.0, 10.0, 20.0]))  # split: x0 >= 0 goes left
    assert tree.activate(np.array([1.0, 0.0]))[0] == 10.0
    assert tree.activate(np.array([-1.0, 0.0]))[0] == 20.0
    assert tree.activate(np.array([0.0, 5.0]))[0] == 10.0  # exactly 0 goes left


def test_add_node_keeps_outputs_and_returns_the_map():
    tree = grown_tree(growths=2)
    obs = np.random.default_rng(5).standard_normal((200, 8))
    before, old = tree.activate_batch(obs), tree.get_weights()
    growth_map = tree.add_node(42)
    assert growth_map.dtype == np.int64 and growth_map.shape == (tree.num_weights,)
    np.testing.assert_array_equal(tree.activate_batch(obs), before)
    kept = growth_map >= 0
    np.testing.assert_array_equal(tree.get_weights()[kept], old[growth_map[kept]])
    assert set(growth_map[kept]) == set(range(old.size))


def test_growing_the_root_marks_the_fresh_split():
    tree = treevo.Tree(3, 2, seed=0)
    growth_map = tree.add_node(1)
    np.testing.assert_array_equal(growth_map[:4], [-1, -1, -1, -1])
    np.testing.assert_array_equal(growth_map[4:], [0, 1, 2, 3, 4, 5, 6, 7] * 2)


def test_most_activated_strategy_grows_where_traffic_is():
    tree = treevo.Tree(1, 1, leaf="constant", seed=0)
    tree.add_node(0)
    tree.set_weights(np.array([1.0, 0.0, 5.0, 6.0]))  # x >= 0 -> left leaf (index 1)
    tree.reset_activation_counts()
    for x in [1.0, 2.0, 3.0, -1.0]:
        tree.activate(np.array([x]))
    np.testing.assert_array_equal(tree.activation_counts(), [4, 3, 1])
    tree.add_node(0, strategy="most-activated")
    # The left leaf (3 activations) became a split over itself and a fresh copy.
    np.testing.assert_array_equal(tree.activation_counts(), [4, 4, 3, 0, 1])
    with pytest.raises(ValueError, match="unknown growth strategy"):
        tree.add_node(0, strategy="biggest")


def test_pick_random_leaf_predicts_add_node():
    tree = grown_tree(growths=4)
    for seed in range(20):
        leaf = tree.pick_random_leaf(seed)
        copy_ = tree.copy()
        assert np.array_equal(copy_.add_node(seed), tree.copy().add_node_at(leaf, seed))


def test_add_node_at_an_internal_node_is_an_error():
    tree = grown_tree(growths=1)
    with pytest.raises(ValueError, match="not a leaf"):
        tree.add_node_at(0)
    with pytest.raises(IndexError, match="out of range"):
        tree.add_node_at(99)


def test_activation_counts_and_reset():
    tree = grown_tree(growths=3)
    tree.reset_activation_counts()
    obs = np.random.default_rng(6).standard_normal((30, 8))
    tree.activate_batch(obs)
    counts = tree.activation_counts()
    assert counts.shape == (tree.num_nodes,) and counts[0] == 30
    leaves = [i for i, n in enumerate(_preorder_is_leaf(tree.to_dict())) if n]
    assert counts[leaves].sum() == 30
    tree.reset_activation_counts()
    assert not tree.activation_counts().any()


def _preorder_is_leaf(node):
    yield "left" not in node
    if "left" in node:
        yield from _preorder_is_leaf(node["left"])
        yield from _preorder_is_leaf(node["right"])


def test_dict_round_trip_is_exact():
    tree = grown_tree(growths=4)
    tree.activate(np.ones(8))
    again = treevo.Tree.from_dict(tree.to_dict())
    assert again.to_dict() == tree.to_dict()
    obs = np.random.default_rng(7).standard_normal((20, 8))
    np.testing.assert_array_equal(again.activate_batch(obs), tree.activate_batch(obs))


def test_from_dict_accepts_numpy_values():
    spec = treevo.Tree(2, 1, leaf="linear", seed=0).to_dict()
    spec["weights"] = np.array(spec["weights"])
    spec["inputs"] = np.int64(2)
    assert treevo.Tree.from_dict(spec).inputs == 2


@pytest.mark.parametrize(
    ("mutate", "message"),
    [
        (lambda d: d.pop("weights"), r"^tree\.weights: required field is missing"),
        (lambda d: d.update(function="tanh"), r"^tree\.function: expected one of .* got \"tanh\""),
        (lambda d: d.update(inputs="8"), r"^tree\.inputs: expected an integer, got a string"),
        (lambda d: d.update(inputs=True), r"^tree\.inputs: expected an integer, got a boolean"),
        (lambda d: d.update(colour="red"), r"^tree\.colour: unknown field"),
        (lambda d: d["left"]["weights"].pop(), r"^tree\.left\.weights: expected 27 numbers, got 26"),
        (lambda d: d["right"].update(outputs=2), r"^tree\.right\.weights: expected 18 numbers, got 27"),
        (lambda d: d["right"].update(outputs=2, weights=[0.0] * 18), r"^tree\.right\.outputs: every leaf must have the same number of outputs \(3\), got 2"),
        (lambda d: d.pop("right"), r"^tree: a node has two children or none"),
        (lambda d: d.update(function="perceptron", weights=[0.0] * 9), r"^tree\.function: an internal node splits"),
        (lambda d: d["left"]["weights"].__setitem__(0, "x"), r"^tree\.left\.weights\[0\]: expected a number"),
        (lambda d: d["left"].update(learnable="yes"), r"^tree\.left\.learnable: expected true or false"),
        (lambda d: d["left"].update(activations=-1), r"^tree\.left\.activations: expected an integer in"),
        (lambda d: d["left"].update(inputs=7), r"^tree\.left\.inputs: every node must take the tree's 8 inputs"),
    ],
)
def test_from_dict_errors_name_the_field(mutate, message):
    spec = grown_tree(growths=1, outputs=3).to_dict()
    mutate(spec)
    with pytest.raises(ValueError, match=message):
        treevo.Tree.from_dict(spec)


def test_from_dict_rejects_non_plain_data():
    with pytest.raises(ValueError, match=r"expected an object, got an array"):
        treevo.Tree.from_dict([1, 2])  # type: ignore[arg-type]
    spec = treevo.Tree(2, 1, seed=0).to_dict()
    spec["weights"] = object()
    with pytest.raises(ValueError, match=r"weights: expected plain data"):
        treevo.Tree.from_dict(spec)


def test_copy_pickle_and_deepcopy_are_independent():
    tree = grown_tree()
    for other in (tree.copy(), copy.copy(tree), copy.deepcopy(tree), pickle.loads(pickle.dumps(tree))):
        assert other.to_dict() == tree.to_dict()
        other.set_weights(np.zeros(other.num_weights))
        assert tree.get_weights().any()


def test_the_split_kind_survives_copies_and_pickles_of_a_single_leaf():
    leaf = treevo.Tree(3, 2, leaf="linear", split="axis", seed=0)
    for other in (leaf.copy(), copy.deepcopy(leaf), pickle.loads(pickle.dumps(leaf))):
        assert other.split == "axis"
    assert treevo.Tree.from_dict(leaf.to_dict()).split == "linear"  # a leaf's dict cannot say
    with pytest.raises(ValueError, match='split must be "linear" or "axis", got "perceptron"'):
        leaf.split = "perceptron"


def test_axis_rules_name_the_feature_and_threshold():
    tree = treevo.Tree(3, 1, leaf="constant", split="axis", seed=4)
    tree.add_node(0)
    spec = tree.to_dict()
    name = ["cart", "pole", "speed"][spec["feature"]]
    tree.set_weights(np.array([0.25, 1.0, -1.0]))
    assert tree.rules(names=["cart", "pole", "speed"]) == f"if {name} >= 0.25:\n    return [1]\nelse:\n    return [-1]\n"


def test_rules_and_dot_are_readable():
    tree = treevo.Tree(2, 1, leaf="constant", seed=0)
    tree.add_node(0)
    tree.set_weights(np.array([0.5, -1.25, 0.1, 3.0, -2.0]))
    assert tree.rules() == "if 0.5*x0 - 1.25*x1 + 0.1 >= 0:\n    return [3]\nelse:\n    return [-2]\n"
    assert "if 0.5*speed - 1.25*angle + 0.1 >= 0:" in tree.rules(names=["speed", "angle"])
    dot = tree.to_dot()
    assert dot.startswith("digraph tree {") and dot.count("->") == 2 and 'label="yes"' in dot


def test_constructor_errors():
    with pytest.raises(ValueError, match="unknown function kind"):
        treevo.Tree(2, 1, leaf="relu")
    with pytest.raises(ValueError, match='split must be "linear"'):
        treevo.Tree(2, 1, split="perceptron")
    with pytest.raises(ValueError, match="inputs: expected at least 1, got 0"):
        treevo.Tree(0, 1)


# Shapes whose weight count wraps in 32 bits (65535 x 65536 -> 2^32 -> 0) or
# overflows into a huge allocation; run in a child so a regression shows as a
# signal in this test, not as a dead test run.
@pytest.mark.parametrize(
    ("inputs", "outputs", "message"),
    [
        (65535, 65536, "weights: expected at most 16777216 weights in a node, got 4294967296 "
                       "(a linear node with 65535 inputs and 65536 outputs)"),
        (2048, 2**20, "outputs: expected at most 65536, got 1048576"),
        (70000, 1, "inputs: expected at most 65536, got 70000"),
    ],
)
def test_oversized_shapes_are_refused_before_allocating(inputs, outputs, message):
    code = ("import numpy as np, treevo\n"
            f"try:\n    treevo.Tree({inputs}, {outputs}, leaf='linear').activate(np.zeros({inputs}))\n"
            "except ValueError as e:\n    print(e)\n")
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert result.returncode == 0, result.stderr
    assert result.stdout.strip() == message


def test_the_limits_are_exported():
    from treevo import _core

    assert (_core.MAX_INPUTS, _core.MAX_OUTPUTS, _core.MAX_FUNCTION_WEIGHTS) == (2**16, 2**16, 2**24)
    assert (_core.MAX_TREE_WEIGHTS, _core.MAX_TREE_DEPTH, _core.MAX_POLICY_FILE_BYTES) == (2**26, 256, 64 << 20)
    assert _core.MAX_NESTING > _core.MAX_TREE_DEPTH + 3  # room for a valid file's levels around the tree
