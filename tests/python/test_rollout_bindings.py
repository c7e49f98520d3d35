"""native_rollouts / native_population: whole episodes in C++ equal the
step-by-step Python loop over NativeEnv, for the same seeds, bit for bit."""

import threading

import gymnasium as gym
import numpy as np
import pytest
from native_episodes import GYM_SEEDS_ARE_NATIVE_SEEDS, SEEDING_MISMATCH, python_episode, python_rollouts, random_policy

from treevo import Policy, _core
from treevo.envs import episode_limit, run_episode

ENV_IDS = [f"treevo/{i}" for i in _core.native_env_ids()]
SEEDS = [3, 17, 2**31 + 5, 12345, 0, 99, 7, 2**40, 31, 64, 5, 1]


@pytest.mark.parametrize("env_id", ENV_IDS)
def test_native_rollouts_equal_the_python_loop(env_id):
    for tree_seed in range(3):
        policy = random_policy(env_id, nodes=7, seed=tree_seed)
        returns, lengths = _core.native_rollouts(policy, env_id, SEEDS[:5])
        expected_returns, expected_lengths = python_rollouts(policy, env_id, SEEDS[:5])
        assert returns.dtype == np.float64 and lengths.dtype == np.int64
        np.testing.assert_array_equal(returns, expected_returns)
        np.testing.assert_array_equal(lengths, expected_lengths)


@pytest.mark.xfail(not GYM_SEEDS_ARE_NATIVE_SEEDS, reason=SEEDING_MISMATCH, strict=True)
@pytest.mark.parametrize("env_id", ENV_IDS)
def test_native_rollouts_equal_run_episode_on_the_gymnasium_env(env_id):
    # The training loop's step-by-step path: treevo.envs.run_episode on gym.make(env_id).
    env = gym.make(env_id)
    limit = episode_limit(env, 10**9)
    native = _core.NativeEnv(env_id)
    for s in SEEDS[:4]:  # the same episodes: the same start states
        np.testing.assert_array_equal(env.reset(seed=s)[0], native.reset(s).astype(np.float32))
    for tree_seed in range(2):
        policy = random_policy(env_id, nodes=7, seed=100 + tree_seed)
        returns, lengths = _core.native_rollouts(policy, env_id, SEEDS[:4])
        for s, ret, steps in zip(SEEDS[:4], returns, lengths):
            episode = run_episode(env, policy, s, limit)
            assert (episode.ret, episode.steps) == (ret, steps), f"seed {s}"


def test_a_bare_tree_acts_in_the_envs_space():
    policy = random_policy("treevo/Pendulum-v1", nodes=5, seed=1)
    by_policy = _core.native_rollouts(policy, "treevo/Pendulum-v1", SEEDS[:3])
    by_tree = _core.native_rollouts(policy.tree, "Pendulum-v1", SEEDS[:3])
    for a, b in zip(by_policy, by_tree):
        np.testing.assert_array_equal(a, b)


def test_native_rollouts_count_activations_like_policy_act():
    policy = random_policy("treevo/CartPole-v1", nodes=9, seed=4)
    twin = Policy.from_dict(policy.to_dict())
    policy.tree.reset_activation_counts()
    twin.tree.reset_activation_counts()
    _core.native_rollouts(policy, "treevo/CartPole-v1", SEEDS[:4])
    python_rollouts(twin, "treevo/CartPole-v1", SEEDS[:4])
    np.testing.assert_array_equal(policy.tree.activation_counts(), twin.tree.activation_counts())
    assert policy.tree.activation_counts()[0] > 0


def test_max_steps_is_capped_at_the_envs_time_limit(population):
    policy = random_policy("treevo/Pendulum-v1", nodes=3, seed=2)  # Pendulum never terminates
    limit = _core.NativeEnv("Pendulum-v1").max_episode_steps
    assert list(_core.native_rollouts(policy, "treevo/Pendulum-v1", [1, 2])[1]) == [limit, limit]
    assert list(_core.native_rollouts(policy, "treevo/Pendulum-v1", [1, 2], 10**6)[1]) == [limit, limit]
    assert list(_core.native_rollouts(policy, "treevo/Pendulum-v1", [1, 2], 7)[1]) == [7, 7]
    tree = policy.tree
    weights = population(tree, 3, seed=0, spread=2.0)
    _, lengths = _core.native_population(tree, "treevo/Pendulum-v1", weights, [1, 2], max_steps=7)
    assert lengths.tolist() == [[7, 7]] * 3


@pytest.mark.parametrize("env_id", ENV_IDS)
def test_native_population_equals_a_python_loop_over_native_env(env_id, population):
    policy = random_policy(env_id, nodes=5, seed=11)
    tree = policy.tree
    weights = population(tree, 5, seed=12, spread=2.0)
    returns, lengths = _core.native_population(tree, env_id, weights, SEEDS, max_steps=300)
    assert returns.shape == lengths.shape == (5, len(SEEDS))
    env = _core.NativeEnv(env_id)
    limit = min(300, env.max_episode_steps)
    for i, w in enumerate(weights):
        tree.set_weights(w)
        episodes = [python_episode(policy, env, s, limit) for s in SEEDS]
        assert returns[i].tolist() == [r for r, _ in episodes], f"individual {i}"
        assert lengths[i].tolist() == [n for _, n in episodes]
    assert returns.dtype == np.float64 and lengths.dtype == np.int64


def test_native_population_does_not_depend_on_the_thread_count(population):
    tree = random_policy("treevo/Acrobot-v1", nodes=7, seed=5).tree
    weights = population(tree, 13, seed=6, spread=2.0)
    serial = _core.native_population(tree, "treevo/Acrobot-v1", weights, SEEDS[:3], threads=1)
    for threads in (0, 2, 3, 16):
        parallel = _core.native_population(tree, "treevo/Acrobot-v1", weights, SEEDS[:3], threads=threads)
        np.testing.assert_array_equal(parallel[0], serial[0])
        np.testing.assert_array_equal(parallel[1], serial[1])


def test_native_population_leaves_the_tree_alone(population):
    tree = random_policy("treevo/CartPole-v1", nodes=5, seed=7).tree
    weights, counts = tree.get_weights(), tree.activation_counts()
    _core.native_population(tree, "treevo/CartPole-v1", population(tree, 4, seed=1, spread=2.0), SEEDS[:2])
    np.testing.assert_array_equal(tree.get_weights(), weights)
    np.testing.assert_array_equal(tree.activation_counts(), counts)


def test_native_population_converts_other_arrays(population):
    tree = random_policy("treevo/MountainCarContinuous-v0", nodes=5, seed=8).tree
    wide = population(tree, 8, seed=2, spread=2.0)
    columns = np.asfortranarray(wide)
    every_other = np.repeat(wide, 2, axis=0)[::2]  # not contiguous
    expected = _core.native_population(tree, "treevo/MountainCarContinuous-v0", wide, SEEDS[:2])
    for weights in (columns, every_other, wide.tolist()):
        got = _core.native_population(tree, "treevo/MountainCarContinuous-v0", weights, SEEDS[:2])
        np.testing.assert_array_equal(got[0], expected[0])


def test_an_empty_population_has_empty_results():
    tree = random_policy("treevo/CartPole-v1", nodes=3, seed=1).tree
    returns, lengths = _core.native_population(tree, "CartPole-v1", np.empty((0, tree.num_weights)), [1])
    assert returns.shape == lengths.shape == (0, 1)


def test_concurrent_calls_from_python_threads_agree(population):
    # The GIL is released inside: two Python threads run at once.
    tree = random_policy("treevo/CartPole-v1", nodes=7, seed=3).tree
    weights = population(tree, 10, seed=4, spread=2.0)
    expected = _core.native_population(tree, "CartPole-v1", weights, SEEDS[:4], threads=1)
    results = [None, None]

    def run(slot: int) -> None:
        results[slot] = _core.native_population(tree, "CartPole-v1", weights, SEEDS[:4], threads=2)

    workers = [threading.Thread(target=run, args=(slot,)) for slot in range(2)]
    for w in workers:
        w.start()
    for w in workers:
        w.join()
    for fitness, steps in results:
        np.testing.assert_array_equal(fitness, expected[0])
        np.testing.assert_array_equal(steps, expected[1])


@pytest.mark.parametrize(
    ("change", "message"),
    [
        (lambda a: dict(a, population=a["population"][0]), "2-D"),
        (lambda a: dict(a, population=a["population"][:, 1:]), "weights per individual"),
        (lambda a: dict(a, seeds=[]), "at least one episode seed"),
        (lambda a: dict(a, env_id="treevo/NoSuchEnv-v0"), "NoSuchEnv-v0"),
        (lambda a: dict(a, env_id="treevo/Acrobot-v1"), "must take 6 observation values"),
        (lambda a: dict(a, max_steps=0), "max_steps"),
        (lambda a: dict(a, threads=-1), "threads"),
    ],
)
def test_native_population_errors_name_the_problem(change, message, population):
    tree = random_policy("treevo/CartPole-v1", nodes=3, seed=1).tree
    args = {"tree": tree, "env_id": "treevo/CartPole-v1", "population": population(tree, 3, seed=0, spread=2.0),
            "seeds": [1, 2]}
    with pytest.raises(ValueError, match=message):
        _core.native_population(**change(args))


def test_a_non_finite_weight_is_named_by_row_and_column(population):
    tree = random_policy("treevo/CartPole-v1", nodes=3, seed=1).tree
    weights = population(tree, 3, seed=0, spread=2.0)
    weights[1, 2] = np.nan
    with pytest.raises(ValueError, match=r"population\[1\]\[2\]"):
        _core.native_population(tree, "treevo/CartPole-v1", weights, [1])


def test_native_rollouts_reject_a_policy_for_another_env():
    policy = random_policy("treevo/CartPole-v1", nodes=3, seed=1)
    with pytest.raises(ValueError, match="must take 3 observation values"):
        _core.native_rollouts(policy, "treevo/Pendulum-v1", [1])
    box = Policy(_core.Tree(4, 2, seed=1), _core.ActionSpace.box([0.0, 0.0], [1.0, 1.0]))
    with pytest.raises(ValueError, match="must act in the discrete actions 0..1"):
        _core.native_rollouts(box, "treevo/CartPole-v1", [1])
