"""The native MuJoCo envs (treevo/Swimmer-v5 ... treevo/Ant-v5) against Gymnasium's v5 envs: the same
model files, the same trajectories from the same state, the same scores. Skipped without MuJoCo
(`pip install .[mujoco]`), except the model files, which need only Gymnasium."""

from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest

import treevo
from treevo import _core

ROOT = Path(__file__).resolve().parents[2]
IDS = ["Swimmer-v5", "Hopper-v5", "HalfCheetah-v5", "Walker2d-v5", "Ant-v5"]
MODEL_FILES = ["swimmer.xml", "hopper.xml", "half_cheetah.xml", "walker2d_v5.xml", "ant.xml"]
GYM_ASSETS = Path(gym.__file__).parent / "envs" / "mujoco" / "assets"

needs_mujoco = pytest.mark.skipif(not _core.mujoco_loaded(), reason="MuJoCo is not installed (pip install .[mujoco])")


@pytest.mark.parametrize("name", MODEL_FILES)
def test_the_embedded_models_are_gymnasiums_files(name):
    assert (ROOT / "cpp" / "src" / "envs" / "mujoco" / name).read_bytes() == (GYM_ASSETS / name).read_bytes()


def test_the_extra_pins_the_release_of_the_compiled_headers():
    import tomllib

    extra = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]["optional-dependencies"]["mujoco"]
    assert f"mujoco=={_core.mujoco_required_version()}" in extra


@needs_mujoco
def test_the_compiled_headers_are_the_loaded_librarys():
    import mujoco

    assert mujoco.__version__ == _core.mujoco_required_version()
    installed = Path(mujoco.__file__).parent / "include" / "mujoco"
    for header in (ROOT / "cpp" / "third_party" / "mujoco" / "include" / "mujoco").iterdir():
        assert header.read_bytes() == (installed / header.name).read_bytes(), header.name


@needs_mujoco
@pytest.mark.parametrize("env_id", IDS)
def test_a_trajectory_is_gymnasiums_from_the_same_state(env_id):
    """1,000 steps of random actions (terminations ignored) from Gymnasium's start state: every
    observation, reward and termination the same, to the bit."""
    reference = gym.make(env_id).unwrapped
    expected_obs, _ = reference.reset(seed=3)
    native = _core.NativeEnv(env_id)
    state = np.concatenate([reference.data.qpos, reference.data.qvel])
    np.testing.assert_array_equal(native.set_state(state), expected_obs)
    np.testing.assert_array_equal(native.get_state(), state)
    actions = np.random.default_rng(0).uniform(-1.0, 1.0, (1000, reference.action_space.shape[0]))
    terminations = 0
    for t, action in enumerate(actions):
        expected_obs, expected_reward, expected_terminated, _, _ = reference.step(action)
        obs, reward, terminated = native.step(action)
        np.testing.assert_array_equal(obs, expected_obs, err_msg=f"step {t}")
        assert (reward, terminated) == (expected_reward, expected_terminated), f"step {t}"
        terminations += terminated
    if env_id in ("Hopper-v5", "Walker2d-v5"):
        assert terminations > 0  # the unhealthy side was compared too


@needs_mujoco
@pytest.mark.parametrize(("env_id", "index", "value"), [
    ("Hopper-v5", 2, 0.21), ("Hopper-v5", 7, 150.0), ("Walker2d-v5", 1, 2.01), ("Walker2d-v5", 2, -1.01),
    ("Ant-v5", 2, 1.2)])  # above or beside the healthy range (below it, the floor pushes the body back up)
def test_leaving_the_healthy_range_terminates_as_in_gymnasium(env_id, index, value):
    reference = gym.make(env_id).unwrapped
    reference.reset(seed=0)
    state = np.concatenate([reference.data.qpos, reference.data.qvel])
    state[index] = value
    nq = reference.model.nq
    reference.set_state(state[:nq], state[nq:])
    native = _core.NativeEnv(env_id)
    native.set_state(state)
    action = np.zeros(reference.action_space.shape)
    expected_obs, expected_reward, expected_terminated, _, _ = reference.step(action)
    obs, reward, terminated = native.step(action)
    assert expected_terminated and terminated and reward == expected_reward
    np.testing.assert_array_equal(obs, expected_obs)


@needs_mujoco
@pytest.mark.parametrize("env_id", IDS)
def test_the_gymnasium_env_has_gymnasiums_spaces_and_registration(env_id):
    env, reference = gym.make(f"treevo/{env_id}"), gym.make(env_id)
    assert env.observation_space.shape == reference.observation_space.shape
    assert env.action_space == reference.action_space
    native = _core.NativeEnv(env_id)
    assert (env.spec.max_episode_steps, env.spec.reward_threshold) == (
        reference.spec.max_episode_steps, reference.spec.reward_threshold) == (
        native.max_episode_steps, native.reward_threshold)
    obs, _ = env.reset(seed=1)
    assert obs.dtype == np.float32 and env.observation_space.contains(obs)
    np.testing.assert_array_equal(env.reset(seed=1)[0], obs)


@needs_mujoco
@pytest.mark.parametrize(("env_id", "normal_velocity"), [("Hopper-v5", False), ("HalfCheetah-v5", True)])
def test_resets_draw_gymnasiums_distributions(env_id, normal_velocity):
    reference = gym.make(env_id).unwrapped
    scale, nq = reference._reset_noise_scale, reference.model.nq
    native = _core.NativeEnv(env_id)
    states = np.array([(native.reset(seed), native.get_state())[1] for seed in range(2000)])
    qpos_noise, qvel = states[:, :nq] - reference.init_qpos, states[:, nq:]
    assert np.abs(qpos_noise).max() <= scale and np.abs(qpos_noise).max() > 0.95 * scale
    assert qpos_noise.std() == pytest.approx(scale / np.sqrt(3), rel=0.05)  # U(-s, s)
    assert qvel.mean() == pytest.approx(0.0, abs=0.05 * scale)
    if normal_velocity:
        assert qvel.std() == pytest.approx(scale, rel=0.05) and np.abs(qvel).max() > 2.5 * scale
    else:
        assert np.abs(qvel).max() <= scale and qvel.std() == pytest.approx(scale / np.sqrt(3), rel=0.05)


@needs_mujoco
@pytest.mark.parametrize("env_id", ["Hopper-v5", "Ant-v5"])
def test_a_policy_scores_alike_on_both(env_id):
    """The same linear policy over 30 episodes on each: the start states are drawn by different
    generators from the same distribution, so the means agree within their noise."""
    reference = gym.make(env_id)
    tree = treevo.Tree(reference.observation_space.shape[0], reference.action_space.shape[0], leaf="linear", seed=4)
    tree.set_weights(tree.get_weights() * 0.3)
    seeds = list(range(30))
    gymnasium = treevo.evaluate(treevo.Policy(tree, reference.action_space, env_id=env_id), seeds)
    native = treevo.evaluate(treevo.Policy(tree, reference.action_space, env_id=f"treevo/{env_id}"), seeds)
    spread = np.hypot(gymnasium.returns.std(), native.returns.std()) / np.sqrt(len(seeds))
    assert abs(gymnasium.returns.mean() - native.returns.mean()) < 4 * spread + 0.01 * abs(gymnasium.returns.mean())
    assert abs(gymnasium.lengths.mean() - native.lengths.mean()) <= 4 * np.hypot(
        gymnasium.lengths.std(), native.lengths.std()) / np.sqrt(len(seeds)) + 1


@needs_mujoco
def test_native_rollouts_replay_the_python_loop():
    """The C++ episode loop is the Gymnasium-API loop on treevo/Walker2d-v5, to the bit."""
    env = gym.make("treevo/Walker2d-v5")
    tree = treevo.Tree(17, 6, leaf="linear", seed=2)
    policy = treevo.Policy(tree, env.action_space, env_id="treevo/Walker2d-v5")
    returns, lengths = _core.native_rollouts(policy, "treevo/Walker2d-v5", [5, 6])
    python = treevo.evaluate(policy, [5, 6])
    np.testing.assert_array_equal(returns, python.returns)
    np.testing.assert_array_equal(lengths, python.lengths)


@needs_mujoco
def test_clones_continue_exactly_and_states_are_checked():
    env = _core.NativeEnv("Ant-v5")
    env.reset(0)
    for _ in range(20):
        env.step(np.full(8, 0.5))
    twin = env.clone()
    np.testing.assert_array_equal([twin.step(np.full(8, -0.3))[0] for _ in range(20)],
                                  [env.step(np.full(8, -0.3))[0] for _ in range(20)])
    with pytest.raises(ValueError, match=r"Ant-v5: a state has 29 values \(qpos, qvel\), got 3"):
        env.set_state([0.0, 0.0, 0.0])


def test_a_library_that_does_not_load_leaves_the_envs_out_with_a_warning():
    import os
    import subprocess
    import sys

    script = ("import gymnasium as gym, treevo; from treevo import _core; "
              "print('Hopper-v5' in _core.native_env_ids(), 'treevo/Hopper-v5' in gym.registry)")
    env = {**os.environ, "TREEVO_MUJOCO_LIB": "/nonexistent/libmujoco.so.4.2.0"}
    done = subprocess.run([sys.executable, "-c", script], env=env, capture_output=True, text=True, check=True)
    assert done.stdout.split() == ["False", "False"]
    assert "the MuJoCo envs are unavailable: cannot open libmujoco at /nonexistent/libmujoco.so.4.2.0" in done.stderr


@needs_mujoco
def test_a_population_plays_the_same_episodes_on_any_number_of_threads():
    tree = treevo.Tree(11, 3, leaf="linear", seed=1)
    population = tree.get_weights() + 0.1 * np.random.default_rng(0).standard_normal((4, tree.num_weights))
    one = _core.native_population(tree, "treevo/Hopper-v5", population, [0, 1], threads=1)
    two = _core.native_population(tree, "treevo/Hopper-v5", population, [0, 1], threads=2)
    np.testing.assert_array_equal(one[0], two[0])
    np.testing.assert_array_equal(one[1], two[1])
    assert len(set(one[0].ravel())) == 8  # eight different episodes


@needs_mujoco
@pytest.mark.parametrize("env_id", IDS)
def test_a_rendered_episode_follows_the_body_with_the_models_tracking_camera(env_id):
    import mujoco

    from treevo.envs import make_env

    env = make_env(env_id, render_mode="rgb_array")  # nothing is drawn: the renderer opens GL on its first frame
    core = env.unwrapped
    assert core.mujoco_renderer.camera_id == mujoco.mj_name2id(core.model, mujoco.mjtObj.mjOBJ_CAMERA, "track") >= 0
    assert core.model.cam_mode[core.mujoco_renderer.camera_id] == mujoco.mjtCamLight.mjCAMLIGHT_TRACKCOM
    env.close()
