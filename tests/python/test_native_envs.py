"""Native C++ envs: Gymnasium's API and env_checker, and Gymnasium's own dynamics over whole episodes."""

import copy
import math
import pickle

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import treevo
from treevo import _core

CLASSIC = ["CartPole-v1", "Acrobot-v1", "MountainCar-v0", "MountainCarContinuous-v0", "Pendulum-v1"]
TREEVO_IDS = [f"treevo/{name}" for name in CLASSIC] + ["treevo/CartPoleSwingUp-v1", "treevo/CartPoleSwingUpPy-v1"]
TOLERANCE = 1e-6


# Actions that keep episodes going long enough to test the dynamics (and reach
# the goals, to test termination): a simple controller on Gymnasium's
# observation, overridden by a random action a third of the time.
def _heuristic(name, obs):
    if name == "CartPole-v1":
        return int(obs[2] + 0.3 * obs[3] > 0)
    if name == "CartPoleSwingUp-v1":
        return int(obs[4] * obs[2] < 0)  # pump energy
    if name == "Acrobot-v1":
        return 2 if obs[5] > 0 else 0  # torque along the second link's swing pumps energy
    if name == "MountainCar-v0":
        return 2 if obs[1] > 0 else 0
    if name == "MountainCarContinuous-v0":
        return np.array([1.0 if obs[1] > 0 else -1.0], dtype=np.float32)
    if name == "Pendulum-v1":
        return np.array([np.clip(2.0 * obs[2], -2, 2)], dtype=np.float32)
    raise KeyError(name)


def _actions(name, space, seed, mode):
    """A function of the reference env's observation giving the next action."""
    space.seed(seed)
    rng = np.random.default_rng(seed)

    def next_action(obs):
        if mode == "random" or rng.random() < 1 / 3:
            return space.sample()
        return _heuristic(name, obs)

    return next_action


def _assert_same_episode(name, reference, native, seed, mode, state_of):
    """Steps both (already in the same state) to termination or the time limit."""
    limit = gym.spec(f"treevo/{name}").max_episode_steps
    next_action = _actions(name, reference.action_space, seed, mode)
    obs = None
    ref_obs = reference._last_obs
    terminated = False
    steps = 0
    while not terminated and steps < limit:
        action = next_action(ref_obs)
        ref_obs, ref_reward, ref_terminated, ref_truncated, _ = reference.step(action)
        obs, reward, terminated, truncated, _ = native.step(action)
        steps += 1
        where = f"{name} seed {seed} ({mode}) step {steps}"
        assert obs.dtype == np.float32 and obs.shape == ref_obs.shape, where
        np.testing.assert_allclose(obs, ref_obs, rtol=0, atol=TOLERANCE, err_msg=where)
        np.testing.assert_allclose(native.get_state(), state_of(reference), rtol=0, atol=TOLERANCE, err_msg=where)
        assert reward == pytest.approx(ref_reward, abs=TOLERANCE), where
        assert terminated == ref_terminated, where
        assert not truncated and not ref_truncated
    return steps, terminated


def _reference_state(reference):
    return np.asarray(reference.state, dtype=np.float64)


def _start_both(reference_id, native_id, seed):
    reference = gym.make(reference_id).unwrapped
    ref_obs, _ = reference.reset(seed=seed)
    reference._last_obs = ref_obs
    native = gym.make(native_id).unwrapped
    native.reset(seed=seed)
    obs = native.set_state(_reference_state(reference))
    np.testing.assert_allclose(obs, ref_obs, rtol=0, atol=TOLERANCE)
    return reference, native


@pytest.mark.parametrize("name", CLASSIC)
@pytest.mark.parametrize("mode", ["random", "controlled"])
def test_whole_episodes_match_gymnasium(name, mode):
    lengths, terminations = [], 0
    for seed in range(6):
        reference, native = _start_both(name, f"treevo/{name}", seed)
        steps, terminated = _assert_same_episode(name, reference, native, seed, mode, _reference_state)
        lengths.append(steps)
        terminations += terminated
    assert max(lengths) >= (100 if mode == "controlled" else 10), lengths  # real episodes were compared
    if mode == "controlled" and name != "Pendulum-v1":
        assert terminations > 0  # and reached the terminal states


@pytest.mark.parametrize("mode", ["random", "controlled"])
def test_native_swingup_matches_the_python_swingup(mode):
    for seed in range(6):
        reference, native = _start_both("treevo/CartPoleSwingUpPy-v1", "treevo/CartPoleSwingUp-v1", seed)
        steps, _ = _assert_same_episode("CartPoleSwingUp-v1", reference, native, seed, mode, _reference_state)
        assert steps > 10


# The checker warns about these spaces for Gymnasium's own envs too: infinite
# velocity bounds (CartPole) and Pendulum's [-2, 2] torque.
@pytest.mark.filterwarnings("ignore:.*A Box observation space (minimum|maximum) value is")
@pytest.mark.filterwarnings("ignore:.*we recommend using a symmetric and normalized space")
@pytest.mark.parametrize("env_id", TREEVO_IDS)
def test_env_checker_passes(env_id):
    env = gym.make(env_id)
    check_env(env.unwrapped, skip_render_check=True)
    env.close()


@pytest.mark.parametrize("name", CLASSIC)
def test_registration_and_spaces_are_gymnasiums(name):
    ours, theirs = gym.spec(f"treevo/{name}"), gym.spec(name)
    assert ours.namespace == "treevo"
    assert ours.max_episode_steps == theirs.max_episode_steps
    assert ours.reward_threshold == theirs.reward_threshold
    env, reference = gym.make(f"treevo/{name}"), gym.make(name)
    assert env.observation_space == reference.observation_space
    assert env.action_space == reference.action_space


def test_swingup_registrations_agree():
    native, python = gym.spec("treevo/CartPoleSwingUp-v1"), gym.spec("treevo/CartPoleSwingUpPy-v1")
    assert native.max_episode_steps == python.max_episode_steps == 500
    assert native.reward_threshold == python.reward_threshold == 400.0
    spaces = [gym.make(f"treevo/CartPoleSwingUp{py}-v1").observation_space for py in ("", "Py")]
    assert spaces[0] == spaces[1]


@pytest.mark.parametrize("env_id", TREEVO_IDS)
def test_the_time_limit_truncates(env_id):
    env = gym.make(env_id)
    obs, _ = env.reset(seed=0)
    limit = env.spec.max_episode_steps
    for step in range(1, limit + 1):
        obs, _, terminated, truncated, _ = env.step(_staying_alive(env_id, env.action_space, obs, step))
        assert not terminated, step
        assert truncated == (step == limit)


def _staying_alive(env_id, space, obs, step):
    """An action that keeps the episode from terminating before its time limit."""
    if env_id == "treevo/CartPole-v1":
        return _heuristic("CartPole-v1", obs)  # balances
    if isinstance(space, gym.spaces.Discrete):
        return step % 2 if space.n == 2 else 1  # the swing-up's cart jitters in place; no push otherwise
    return np.zeros(space.shape, dtype=np.float32)


@pytest.mark.parametrize("env_id", TREEVO_IDS)
def test_reset_seeding_follows_gymnasium(env_id):
    env = gym.make(env_id)
    first, _ = env.reset(seed=123)
    again, _ = env.reset(seed=123)
    other, _ = env.reset(seed=124)
    np.testing.assert_array_equal(first, again)
    assert not np.array_equal(first, other)
    assert first.dtype == np.float32
    assert env.observation_space.contains(first)


@pytest.mark.parametrize("name", [*CLASSIC, "CartPoleSwingUp-v1"])
def test_a_seed_plays_the_native_episode_of_that_seed(name):
    env = gym.make(f"treevo/{name}").unwrapped
    native = _core.NativeEnv(name)
    for seed in (0, 7, 2**63 + 5, 2**64 - 1):
        obs, _ = env.reset(seed=seed)
        np.testing.assert_array_equal(obs, native.reset(seed).astype(np.float32))
        np.testing.assert_array_equal(env.get_state(), native.get_state())
    # Unseeded resets continue a reproducible sequence.
    env.reset(seed=3)
    first = [env.reset()[0] for _ in range(3)]
    env.reset(seed=3)
    np.testing.assert_array_equal([env.reset()[0] for _ in range(3)], first)
    with pytest.raises(ValueError, match="seeds from 0 to 2\\*\\*64 - 1"):
        env.reset(seed=2**64)


def test_swingup_starts_hanging_down_and_rewards_upright():
    env = gym.make("treevo/CartPoleSwingUp-v1")
    obs, _ = env.reset(seed=0)
    assert obs[2] < -0.99  # cos theta
    native = env.unwrapped
    native.set_state([0.0, 0.0, 0.0, 0.0])
    _, reward, terminated, _, _ = env.step(1)
    assert reward == pytest.approx(1.0) and not terminated
    native.set_state([2.39, 1.0, math.pi, 0.0])
    _, reward, terminated, _, _ = env.step(1)
    assert terminated and reward == pytest.approx(0.0, abs=1e-3)


def test_native_env_api():
    walker = ["BipedalWalker-v3", "BipedalWalkerHardcore-v3", "BipedalWalkerHardcoreHalf-v3"] if "BipedalWalker-v3" in _core.native_env_ids() else []
    mujoco = ["Swimmer-v5", "Hopper-v5", "HalfCheetah-v5", "Walker2d-v5", "Ant-v5"] if _core.mujoco_loaded() else []
    assert _core.native_env_ids() == [*CLASSIC, "CartPoleSwingUp-v1", *walker, *mujoco]
    env = _core.NativeEnv("treevo/CartPole-v1")
    assert env.id == "CartPole-v1" and repr(env) == "NativeEnv('CartPole-v1')"
    assert (env.observation_dim, env.max_episode_steps, env.reward_threshold) == (4, 500, 475.0)
    assert env.action_space == treevo.ActionSpace.discrete(2)
    assert _core.NativeEnv("Pendulum-v1").reward_threshold is None
    obs = env.reset(5)
    assert obs.dtype == np.float64 and obs.shape == (4,)
    np.testing.assert_array_equal(env.get_state(), obs)
    obs, reward, terminated = env.step(np.int64(1))
    assert (reward, terminated) == (1.0, False)
    obs, reward, terminated = env.step(True)  # a Python bool is an integer
    box = _core.NativeEnv("Pendulum-v1")
    box.reset(0)
    obs, reward, terminated = box.step(np.array([0.5], dtype=np.float32))
    assert obs.shape == (3,) and reward < 0 and terminated is False
    assert isinstance(box.step([0.5])[1], float)


@pytest.mark.filterwarnings("ignore:.*that is not in the possible render_modes")
def test_native_env_errors():
    with pytest.raises(ValueError, match=r"no native environment \"Nope-v0\".*CartPole-v1"):
        _core.NativeEnv("Nope-v0")
    env = _core.NativeEnv("CartPole-v1")
    env.reset(0)
    with pytest.raises(ValueError, match="action 2 is not one of 0..1"):
        env.step(2)
    with pytest.raises(TypeError):
        env.step(0.5)
    with pytest.raises(ValueError, match="a state has 4 values, got 3"):
        env.set_state([0.0, 0.0, 0.0])
    with pytest.raises(ValueError, match=r"the action has shape \(2,\), the env takes \(1,\)"):
        _core.NativeEnv("Pendulum-v1").step(np.zeros(2))
    with pytest.raises(ValueError, match="does not render"):
        gym.make("treevo/CartPole-v1", render_mode="rgb_array")
    with pytest.raises(ValueError, match="no reset options"):
        gym.make("treevo/CartPole-v1").reset(options={"low": -0.1})


@pytest.mark.parametrize(
    "duplicate", [copy.copy, copy.deepcopy, lambda e: pickle.loads(pickle.dumps(e)), lambda e: e.clone()]
)
def test_copies_are_independent(duplicate):
    env = _core.NativeEnv("Acrobot-v1")
    env.reset(1)
    env.step(2)
    twin = duplicate(env)
    np.testing.assert_array_equal(twin.get_state(), env.get_state())
    a = [twin.step(k % 3)[0] for k in range(5)]
    b = [env.step(k % 3)[0] for k in range(5)]
    np.testing.assert_array_equal(a, b)
    twin.reset(2)
    assert not np.array_equal(twin.get_state(), env.get_state())


def test_gymnasium_env_pickles():
    env = gym.make("treevo/MountainCarContinuous-v0")
    env.reset(seed=3)
    env.step(np.array([0.3], dtype=np.float32))
    clone = pickle.loads(pickle.dumps(env))
    np.testing.assert_array_equal(clone.unwrapped.get_state(), env.unwrapped.get_state())


def test_benchmark_runs_in_cpp():
    for name in _core.native_env_ids():
        steps = 1_000 if name.endswith("-v5") else 10_000  # a MuJoCo step costs 100x a classic one
        seconds = _core.NativeEnv(name).benchmark_random_steps(steps, seed=1)
        assert 0.0 < seconds < 5.0
