"""A CartPole that kills its process or raises on a chosen seed, for the
process pool's failure tests; not a test module itself.

``failing_env:FailingCartPole-v1`` (module:id) imports this module, which
registers the env, in whichever process makes it, spawned workers included.
What it does comes from environment variables, which the workers inherit.
"""

from __future__ import annotations

import os
import signal

import gymnasium as gym
from gymnasium.envs.classic_control import CartPoleEnv

ENV_ID = "failing_env:FailingCartPole-v1"
KILL_SEED = "TREEVO_TEST_KILL_SEED"  # SIGKILL the process on reset with this seed ...
KILL_ONCE_MARKER = "TREEVO_TEST_KILL_ONCE_MARKER"  # ... unless this file exists (it is made before dying)
RAISE_SEED = "TREEVO_TEST_RAISE_SEED"  # raise on reset with this seed


class FailingCartPole(CartPoleEnv):
    def reset(self, *, seed=None, options=None):
        if seed is not None and str(seed) == os.environ.get(RAISE_SEED):
            raise RuntimeError(f"seed {seed} is cursed")
        if seed is not None and str(seed) == os.environ.get(KILL_SEED):
            marker = os.environ.get(KILL_ONCE_MARKER)
            if marker is None or not os.path.exists(marker):
                if marker is not None:
                    open(marker, "w").close()
                os.kill(os.getpid(), signal.SIGKILL)
        return super().reset(seed=seed, options=options)


gym.register("FailingCartPole-v1", entry_point=FailingCartPole, max_episode_steps=500)
