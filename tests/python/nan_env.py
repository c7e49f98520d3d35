"""A CartPole whose observation turns NaN at step 5, for the tests of how a
broken env is reported; not a test module itself.

``nan_env:NanCartPole-v1`` (module:id) imports this module, which registers
the env, in whichever process makes it, spawned workers included.
"""

from __future__ import annotations

import numpy as np
import gymnasium as gym
from gymnasium.envs.classic_control import CartPoleEnv

ENV_ID = "nan_env:NanCartPole-v1"
BAD_STEP = 5


class NanCartPole(CartPoleEnv):
    def reset(self, *, seed=None, options=None):
        self._steps = 0
        return super().reset(seed=seed, options=options)

    def step(self, action):
        obs, reward, terminated, truncated, info = super().step(action)
        self._steps += 1
        if self._steps >= BAD_STEP:
            obs = obs.copy()
            obs[2] = np.nan
            terminated = False  # so the episode reaches the NaN whatever the policy does
        return obs, reward, terminated, truncated, info


gym.register("NanCartPole-v1", entry_point=NanCartPole, max_episode_steps=500)
