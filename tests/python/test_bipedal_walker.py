"""treevo/BipedalWalker-v3, the walker on Box2D 2.3 in C++, against Gymnasium's own
BipedalWalker-v3: the same physics, so trajectories and scores carry over."""

from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest

import treevo
from treevo import _core
from treevo.envs import reset_episode
from treevo.held_out import evaluate_policy

pytestmark = pytest.mark.skipif("BipedalWalker-v3" not in _core.native_env_ids(),
                                reason="built without the native walker (TREEVO_NATIVE_WALKER=OFF)")


def open_loop_actions() -> list[np.ndarray]:
    phases = [([0, 1, 0, 0], 3), ([1, -1, -1, 1], 15), ([-0.5, 1, 0.7, -1], 15), ([0.2, 0.3, -0.9, 0.5], 20)]
    return [np.array(a, dtype=np.float32) for a, n in phases for _ in range(n)]


def test_an_open_loop_walk_follows_gymnasiums_trajectory():
    # Both start on the flat pad; only the random push at the start differs
    # (the port draws it from its own generator), so the paths stay close.
    gymnasium = gym.make("BipedalWalker-v3")
    native = _core.NativeEnv("BipedalWalker-v3")
    reset_episode(gymnasium, 0)
    native.reset(0)
    for t, action in enumerate(open_loop_actions()):
        expected, reward, *_ = gymnasium.unwrapped.step(action)
        got, got_reward, _ = native.step(action.astype(np.float64))
        np.testing.assert_allclose(got[:14], expected[:14], atol=0.05, err_msg=f"step {t}")
        assert got_reward == pytest.approx(reward, abs=0.02), t
    gymnasium.close()


def test_a_policy_trained_on_gymnasium_scores_alike_on_the_port():
    # A 7-node tree trained on Gymnasium's walker only (265 there over 30 held-out episodes;
    # 255 and 268 over these 20).
    policy = treevo.Policy.load(Path(__file__).parent / "data" / "bipedal_walker_gymnasium_tree.json")
    scores = {env_id: evaluate_policy(policy, env_id, episodes=20, workers=2).returns.mean()
              for env_id in ("BipedalWalker-v3", "treevo/BipedalWalker-v3")}
    assert scores["BipedalWalker-v3"] > 200  # it walks: the comparison means something
    assert abs(scores["treevo/BipedalWalker-v3"] - scores["BipedalWalker-v3"]) < 40, scores


def test_the_gymnasium_env_has_no_state_vector():
    env = gym.make("treevo/BipedalWalker-v3")
    obs, _ = env.reset(seed=4)
    assert obs.shape == (24,) and env.observation_space.contains(obs)
    with pytest.raises(ValueError, match="no state vector"):
        env.unwrapped.get_state()
