"""growth.strategy = "failures": the leaf the worse episodes act in grows, its split placed between their states."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import treevo
from treevo.config import ConfigError, load_config
from treevo.envs import Episode
from treevo.placement import failure_split, node_offset
from treevo.runner import fitness
from treevo.train import Trainer


def grown_tree(inputs, growths, seed):
    tree = treevo.Tree(inputs, 2, leaf="linear", split="linear", seed=seed)
    for k in range(growths):
        tree.add_node(seed + k)
    return tree


def preorder(tree):
    """The tree's node dicts in pre-order, left first (read from its dict, not from placement.py)."""
    nodes, stack = [], [tree.to_dict()]
    while stack:
        node = stack.pop()
        nodes.append(node)
        stack += [node[k] for k in ("right", "left") if k in node]
    return nodes


@given(inputs=st.integers(1, 6), growths=st.integers(0, 6), seed=st.integers(0, 2**31))
def test_node_offset_is_where_each_node_s_weights_start(inputs, growths, seed):
    tree = grown_tree(inputs, growths, seed)
    tree.set_weights(np.arange(tree.num_weights, dtype=np.float64))
    for index, node in enumerate(preorder(tree)):
        assert node["weights"][0] == node_offset(tree, index)
    with pytest.raises(IndexError, match="node 99"):
        node_offset(tree, 99)


@settings(max_examples=50, deadline=None)
@given(inputs=st.integers(1, 6), growths=st.integers(0, 5), seed=st.integers(0, 2**31), data=st.data())
def test_any_split_at_a_grown_leaf_keeps_the_policy_bit_for_bit(inputs, growths, seed, data):
    tree = grown_tree(inputs, growths, seed)
    obs = np.random.default_rng(seed).standard_normal((64, inputs)) * 3
    before = np.stack([tree.activate(o) for o in obs])
    leaf = data.draw(st.sampled_from([i for i, node in enumerate(preorder(tree)) if "left" not in node]))
    growth_map = tree.add_node_at(leaf, seed)
    weights, at = tree.get_weights(), node_offset(tree, leaf)
    weights[at:at + inputs + 1] = np.random.default_rng(seed + 1).uniform(-5, 5, inputs + 1)
    tree.set_weights(weights)
    np.testing.assert_array_equal(np.stack([tree.activate(o) for o in obs]), before)
    assert growth_map.size == tree.num_weights


def episodes(states_by_return):
    return [(np.asarray(s, dtype=np.float64), Episode(ret, len(s), ret)) for ret, s in states_by_return]


def test_the_split_parts_the_worse_episodes_states_from_the_others():
    rng = np.random.default_rng(0)
    tree = treevo.Tree(3, 1, leaf="linear", split="linear", seed=0)
    bad = [(-100.0 - i, rng.normal([-2, 0, 0], 0.5, (40, 3))) for i in range(3)]
    good = [(10.0 + i, rng.normal([2, 0, 0], 0.5, (40, 3))) for i in range(3)]
    leaf, split = failure_split(tree, episodes(good + bad))
    assert leaf == 0 and split.shape == (4,) and np.max(np.abs(split)) == 1.0
    assert all(((s @ split[:3] + split[3]) > 0).mean() > 0.95 for _, s in bad)
    assert all(((s @ split[:3] + split[3]) < 0).mean() > 0.95 for _, s in good)
    assert abs(split[0]) == 1.0  # the feature that tells them apart carries the split


def test_a_failure_window_splits_the_moments_before_a_fall_from_the_walking_before_them():
    rng = np.random.default_rng(2)
    tree = treevo.Tree(3, 1, leaf="linear", split="linear", seed=0)

    def walking(n):
        return rng.normal([0, 0, 0], 0.5, (n, 3))

    # The worse episodes walk like the better ones, then x1 leaves its range for their last 10 states.
    falls = [(-100.0 - i, np.vstack([walking(60), rng.normal([0, 3, 0], 0.5, (10, 3))])) for i in range(3)]
    walks = [(50.0 + i, walking(70)) for i in range(3)]
    leaf, split = failure_split(tree, episodes(walks + falls), window=10)

    def side(states):
        return states @ split[:3] + split[3] > 0

    assert leaf == 0 and abs(split[1]) > 5 * max(abs(split[0]), abs(split[2]))  # the feature that moved carries it
    assert all(side(s[-10:]).mean() > 0.95 and side(s[:-10]).mean() < 0.05 for _, s in falls)
    assert all(side(s).mean() < 0.05 for _, s in walks)
    # Without the window a worse episode's walking counts as failing too: the split blurs into it.
    _, whole = failure_split(tree, episodes(walks + falls))
    assert np.mean([(s[:-10] @ whole[:3] + whole[3] > 0).mean() for _, s in falls]) > 0.2
    # A window longer than an episode takes all of it, as none does.
    np.testing.assert_array_equal(failure_split(tree, episodes(walks + falls), window=1000)[1], whole)


def test_the_leaf_that_grows_is_the_one_the_worse_episodes_reach_most():
    tree = treevo.Tree(2, 1, leaf="linear", split="linear", seed=0)
    tree.add_node_at(0, 0)
    weights = tree.get_weights()
    weights[:3] = [1.0, 0.0, 0.0]  # the root splits on the sign of x0
    tree.set_weights(weights)
    rng = np.random.default_rng(1)
    right, left = tree.leaf_index(np.array([1.0, 0.0])), tree.leaf_index(np.array([-1.0, 0.0]))
    # The worse half spends most of its time on x0 > 0, the better half on x0 < 0; both visit both.
    def mixed(share):
        return np.vstack([rng.normal([3, 0], 0.5, (share, 2)), rng.normal([-3, 0], 0.5, (50 - share, 2))])
    leaf, _ = failure_split(tree, episodes([(-50.0, mixed(40)), (-60.0, mixed(45)), (5.0, mixed(10)), (8.0, mixed(5))]))
    assert leaf == right != left
    assert failure_split(tree, episodes([(-1.0, mixed(25))])) is None  # one episode: nothing to compare


def test_a_run_that_grows_at_its_failures_keeps_its_best_and_counts_the_episodes_it_played(tmp_path):
    config = load_config("configs/pendulum.toml", ["growth.strategy=failures", "growth.cma=warm",
                                                   "growth.failure_episodes=6",
                                                   "budget.target=none", "optimizer.popsize=6",
                                                   "evaluation.backend=serial"])
    trainer = Trainer(config, tmp_path)
    try:
        for _ in range(3):
            trainer._generation(0.0)
        before, steps = trainer.state.best, trainer.state.env_steps
        trainer._grow()
        assert trainer.tree.num_nodes == 3
        assert trainer.state.env_steps == steps + 6 * 200  # Pendulum's episodes always last 200 steps
        again = trainer.evaluator.evaluate(trainer.state.best.policy[None, :], before.seeds)
        assert fitness(again)[0] == before.score  # the grown tree plays the same policy
        split = trainer.tree.get_weights()[:4]
        assert np.max(np.abs(split)) == 1.0  # placed, not the random draw of a fresh root split
    finally:
        trainer.evaluator.close()


def test_the_run_places_its_split_on_the_config_s_failure_window(tmp_path):
    def grown_split(window):
        config = load_config("configs/pendulum.toml", ["growth.strategy=failures", "growth.failure_episodes=6",
                                                       f"growth.failure_window={window}", "budget.target=none",
                                                       "optimizer.popsize=6", "evaluation.backend=serial"])
        trainer = Trainer(config, tmp_path / str(window))
        try:
            trainer._generation(0.0)
            trainer._grow()
            return trainer.tree.get_weights()[:4]
        finally:
            trainer.evaluator.close()

    whole = grown_split(0)
    assert np.array_equal(grown_split(200), whole)  # a window as long as Pendulum's episodes is all of them
    assert not np.allclose(grown_split(20), whole)  # the last 20 states of the worse episodes place another


def test_failures_need_a_split_with_a_hyperplane():
    with pytest.raises(ConfigError, match='growth.strategy.*expected tree.split = "linear"'):
        load_config("configs/pendulum.toml", ["growth.strategy=failures", "tree.split=axis"])
