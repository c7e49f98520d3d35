"""The cart-pole swing-up in pure Python: ``treevo/CartPoleSwingUpPy-v1``.

The same task as the native C++ ``treevo/CartPoleSwingUp-v1``
(cpp/include/treevo/envs/cartpole_swingup.hpp), written the way Gymnasium
writes its classic-control envs, so the two can be compared step for step and
for speed.
"""

from __future__ import annotations

import math
from typing import Any

import gymnasium as gym
import numpy as np
from gymnasium import spaces


class CartPoleSwingUpEnv(gym.Env[np.ndarray, int]):
    """Cart-pole swing-up: the pole starts hanging down and must be swung up, then balanced.

    The thesis' motivating discontinuous task (§1.4): a good policy switches
    between pumping energy into the pole and balancing it, which a tree
    expresses with a split.

    - **Dynamics**: Gymnasium's CartPole-v1, unchanged: the same constants
      (g = 9.8, cart 1.0 kg, pole 0.1 kg, half-length 0.5 m, 10 N) and the same
      euler step at tau = 0.02 s; the cart-pole equations hold at every angle.
    - **Actions**: ``Discrete(2)`` as in CartPole-v1: 0 pushes the cart left,
      1 right, with 10 N (no zero-force action, so the task shares CartPole's
      action interface).
    - **Start**: x, x_dot and theta_dot from U(-0.05, 0.05), theta = pi +
      U(-0.05, 0.05): hanging down (theta = 0 is upright).
    - **Reward**: ``(1 + cos(theta)) / 2`` per step, of the state after the
      step: 1 upright, 0 hanging down, never negative, so leaving the track
      early never pays.
    - **Termination**: the cart leaves the track, ``|x| > 2.4``. The pole may
      turn freely.
    - **Time limit**: 500 steps (10 s), by the registered TimeLimit.
    - **Reward threshold**: 400, a mean of 0.8 per step: swung up within a
      couple of seconds and kept near upright for the rest of the episode.
    - **State** (``env.unwrapped.state``, float64): (x, x_dot, theta,
      theta_dot), theta not wrapped.
    - **Observation** (float32): (x, x_dot, cos theta, sin theta, theta_dot),
      so the angle wraps smoothly.
    """

    metadata: dict[str, Any] = {"render_modes": []}

    gravity = 9.8
    masscart = 1.0
    masspole = 0.1
    total_mass = masspole + masscart
    length = 0.5  # half the pole's length
    polemass_length = masspole * length
    force_mag = 10.0
    tau = 0.02
    x_threshold = 2.4

    def __init__(self, render_mode: str | None = None):
        if render_mode is not None:
            raise ValueError("CartPoleSwingUp does not render")
        high = np.array([self.x_threshold * 2, np.inf, 1.0, 1.0, np.inf], dtype=np.float32)
        self.observation_space = spaces.Box(-high, high, dtype=np.float32)
        self.action_space = spaces.Discrete(2)
        self.state: np.ndarray | None = None

    def reset(self, *, seed: int | None = None, options: dict | None = None):
        super().reset(seed=seed)
        if options:
            raise ValueError(f"CartPoleSwingUp takes no reset options, got {options!r}")
        state = self.np_random.uniform(low=-0.05, high=0.05, size=(4,))
        state[2] += math.pi  # hanging down
        self.state = state
        return self._observation(), {}

    def step(self, action):
        assert self.action_space.contains(action), f"{action!r} ({type(action)}) invalid"
        assert self.state is not None, "Call reset before using step method."
        x, x_dot, theta, theta_dot = (float(v) for v in self.state)
        force = self.force_mag if action == 1 else -self.force_mag
        # CartPoleEnv.step's euler step, term for term.
        costheta = math.cos(theta)
        sintheta = math.sin(theta)
        temp = (force + self.polemass_length * (theta_dot * theta_dot) * sintheta) / self.total_mass
        thetaacc = (self.gravity * sintheta - costheta * temp) / (
            self.length * (4.0 / 3.0 - self.masspole * (costheta * costheta) / self.total_mass)
        )
        xacc = temp - self.polemass_length * thetaacc * costheta / self.total_mass
        x = x + self.tau * x_dot
        x_dot = x_dot + self.tau * xacc
        theta = theta + self.tau * theta_dot
        theta_dot = theta_dot + self.tau * thetaacc
        self.state = np.array((x, x_dot, theta, theta_dot), dtype=np.float64)

        terminated = bool(x < -self.x_threshold or x > self.x_threshold)
        reward = (1.0 + math.cos(theta)) / 2.0
        return self._observation(), reward, terminated, False, {}

    def _observation(self) -> np.ndarray:
        x, x_dot, theta, theta_dot = self.state
        return np.array([x, x_dot, math.cos(theta), math.sin(theta), theta_dot], dtype=np.float32)
