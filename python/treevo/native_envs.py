"""Gymnasium envs on treevo's native C++ environments, registered as ``treevo/<Id>``.

Importing treevo registers ``treevo/CartPole-v1``, ``treevo/Acrobot-v1``,
``treevo/MountainCar-v0``, ``treevo/MountainCarContinuous-v0``,
``treevo/Pendulum-v1``, ``treevo/CartPoleSwingUp-v1``, ``treevo/BipedalWalker-v3``,
``treevo/BipedalWalkerHardcore-v3`` and ``treevo/BipedalWalkerHardcoreHalf-v3`` (C++, see
``treevo._core.NativeEnv``), and ``treevo/CartPoleSwingUpPy-v1``
(the pure-Python swing-up in ``treevo.swingup``), each with its time limit and reward threshold;
with MuJoCo installed (``pip install treevo[mujoco]``) also ``treevo/Swimmer-v5``,
``treevo/Hopper-v5``, ``treevo/HalfCheetah-v5``, ``treevo/Walker2d-v5`` and
``treevo/Ant-v5``, stepped by the mujoco wheel's libmujoco from C++.

They behave as Gymnasium's own envs of the same name: the same spaces, the
same dynamics (matched to 1e-6 over whole episodes by the tests), float32
observations, ``truncated`` always False (the registered TimeLimit truncates).
Seeding follows Gymnasium's API and matches the native env's: ``reset(seed=s)``
seeds ``self.np_random`` and starts the native episode ``NativeEnv.reset(s)``, so
a seed plays the same episode here, in native rollouts and in treevo-eval;
``reset()`` without a seed starts from a native seed drawn from
``self.np_random``, so a seeded sequence of resets is reproducible. The start
states come from Gymnasium's distributions, not its numbers.
"""

from __future__ import annotations

import importlib.util
import math
import os
import warnings
from pathlib import Path
from typing import Any, ClassVar

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from . import _core
from .swingup import CartPoleSwingUpEnv

NAMESPACE = "treevo"


def is_native(env_id: str) -> bool:
    """Whether ``env_id`` is a ``treevo/`` id whose episodes the C++ core can run
    (``treevo/CartPole-v1``: yes; ``CartPole-v1`` and the pure-Python
    ``treevo/CartPoleSwingUpPy-v1``: no)."""
    prefix = f"{NAMESPACE}/"
    return env_id.startswith(prefix) and env_id.removeprefix(prefix) in _core.native_env_ids()


def _gym_action_space(space: _core.ActionSpace) -> spaces.Space:
    if space.type == "discrete":
        return spaces.Discrete(space.n, start=space.start)
    return spaces.Box(np.array(space.low, dtype=np.float32), np.array(space.high, dtype=np.float32), dtype=np.float32)


def _symmetric_box(high: list[float]) -> spaces.Box:
    h = np.array(high, dtype=np.float32)
    return spaces.Box(-h, h, dtype=np.float32)


class NativeGymEnv(gym.Env[np.ndarray, Any]):
    """A native C++ environment (``self.native``, a ``treevo._core.NativeEnv``) as a Gymnasium env.

    Subclasses name the native id and Gymnasium's observation bounds.
    ``get_state``/``set_state`` reach the full simulator state, e.g. to start
    from the state of Gymnasium's own env.
    """

    metadata: ClassVar[dict[str, Any]] = {"render_modes": []}
    native_id: ClassVar[str]

    def __init__(self, render_mode: str | None = None):
        if render_mode is not None:
            raise ValueError(
                f"treevo/{self.native_id} does not render (render_mode={render_mode!r}); "
                "use Gymnasium's own env for videos"
            )
        self.native = _core.NativeEnv(self.native_id)
        self.action_space = _gym_action_space(self.native.action_space)

    def reset(self, *, seed: int | None = None, options: dict | None = None):
        if seed is not None and not 0 <= seed < 2**64:
            raise ValueError(f"treevo/{self.native_id} takes seeds from 0 to 2**64 - 1, got {seed}")
        super().reset(seed=seed)
        if options:
            raise ValueError(f"treevo/{self.native_id} takes no reset options, got {options!r}")
        # A given seed is the native seed itself, so this episode is NativeEnv.reset(seed)'s.
        native_seed = seed if seed is not None else int(self.np_random.integers(0, 2**64, dtype=np.uint64))
        return self.native.reset(native_seed).astype(np.float32), {}

    def step(self, action):
        obs, reward, terminated = self.native.step(action)
        return obs.astype(np.float32), reward, terminated, False, {}

    def get_state(self) -> np.ndarray:
        return self.native.get_state()

    def set_state(self, state) -> np.ndarray:
        """Continues from ``state``; returns the (float32) observation there."""
        return self.native.set_state(state).astype(np.float32)


class NativeCartPole(NativeGymEnv):
    """CartPole-v1 in C++: Gymnasium's dynamics; state (x, x_dot, theta, theta_dot)."""

    native_id = "CartPole-v1"
    observation_space = _symmetric_box([2.4 * 2, np.inf, 12 * 2 * math.pi / 360 * 2, np.inf])


class NativeAcrobot(NativeGymEnv):
    """Acrobot-v1 in C++ (book dynamics, RK4); state (theta1, theta2, dtheta1, dtheta2)."""

    native_id = "Acrobot-v1"
    observation_space = _symmetric_box([1.0, 1.0, 1.0, 1.0, 4 * math.pi, 9 * math.pi])


class NativeMountainCar(NativeGymEnv):
    """MountainCar-v0 in C++; state (position, velocity)."""

    native_id = "MountainCar-v0"
    observation_space = spaces.Box(
        np.array([-1.2, -0.07], dtype=np.float32), np.array([0.6, 0.07], dtype=np.float32), dtype=np.float32
    )


class NativeMountainCarContinuous(NativeGymEnv):
    """MountainCarContinuous-v0 in C++, with Gymnasium's float32 state; state (position, velocity)."""

    native_id = "MountainCarContinuous-v0"
    observation_space = spaces.Box(
        np.array([-1.2, -0.07], dtype=np.float32), np.array([0.6, 0.07], dtype=np.float32), dtype=np.float32
    )


class NativePendulum(NativeGymEnv):
    """Pendulum-v1 in C++ (g = 10); state (th, thdot)."""

    native_id = "Pendulum-v1"
    observation_space = _symmetric_box([1.0, 1.0, 8.0])


class NativeCartPoleSwingUp(NativeGymEnv):
    native_id = "CartPoleSwingUp-v1"
    observation_space = CartPoleSwingUpEnv().observation_space


NativeCartPoleSwingUp.__doc__ = (
    "CartPoleSwingUp-v1 in C++; the same task as treevo.swingup.CartPoleSwingUpEnv:\n\n"
    + (CartPoleSwingUpEnv.__doc__ or "")
)

_BIPEDAL_HIGH = [math.pi, 5.0, 5.0, 5.0, math.pi, 5.0, math.pi, 5.0, 5.0, math.pi, 5.0, math.pi, 5.0, 5.0] + [1.0] * 10


class NativeBipedalWalker(NativeGymEnv):
    """BipedalWalker-v3 on Box2D 2.3 in C++ (unless built with TREEVO_NATIVE_WALKER=OFF): a port of
    Gymnasium's walker, not a bit-exact mirror (cpp/include/treevo/envs/bipedal_walker.hpp);
    no state vector (get_state/set_state raise)."""

    native_id = "BipedalWalker-v3"
    observation_space = spaces.Box(
        np.array([-h if i not in (8, 13) else 0.0 for i, h in enumerate(_BIPEDAL_HIGH)], dtype=np.float32),
        np.array(_BIPEDAL_HIGH, dtype=np.float32),
        dtype=np.float32,
    )


class NativeBipedalWalkerHardcore(NativeBipedalWalker):
    """BipedalWalkerHardcore-v3 in C++: the same walker on Gymnasium's obstacle course (stumps,
    stairs, pits; _core.bipedal_walker_course(seed, id) lays out a seed's), 2000 steps."""

    native_id = "BipedalWalkerHardcore-v3"


class NativeBipedalWalkerHardcoreHalf(NativeBipedalWalker):
    """treevo's own course between the two (no Gymnasium twin): the hardcore course where a stretch of
    grass is followed by an obstacle with probability 1/2, else by more grass (about two thirds of the
    obstacles a course); 2000 steps. A curriculum's middle step, for training; results are claimed on
    Gymnasium's BipedalWalkerHardcore-v3."""

    native_id = "BipedalWalkerHardcoreHalf-v3"


class NativeMujocoEnv(NativeGymEnv):
    """A Gymnasium MuJoCo v5 env in C++ on libmujoco (cpp/include/treevo/envs/mujoco.hpp): Gymnasium's
    model, observation, reward and termination; state (qpos, qvel); observations float32, as for every
    native env (Gymnasium's are float64)."""

    def __init__(self, render_mode: str | None = None):
        super().__init__(render_mode)
        self.observation_space = spaces.Box(-np.inf, np.inf, (self.native.observation_dim,), dtype=np.float32)


class NativeSwimmer(NativeMujocoEnv):
    native_id = "Swimmer-v5"


class NativeHopper(NativeMujocoEnv):
    native_id = "Hopper-v5"


class NativeHalfCheetah(NativeMujocoEnv):
    native_id = "HalfCheetah-v5"


class NativeWalker2d(NativeMujocoEnv):
    native_id = "Walker2d-v5"


class NativeAnt(NativeMujocoEnv):
    native_id = "Ant-v5"


MUJOCO_ENVS: tuple[type[NativeMujocoEnv], ...] = (NativeSwimmer, NativeHopper, NativeHalfCheetah, NativeWalker2d,
                                                  NativeAnt)


def installed_libmujoco() -> str | None:
    """The libmujoco of the installed ``mujoco`` package (found, not imported), or None."""
    spec = importlib.util.find_spec("mujoco")
    for folder in (spec.submodule_search_locations or []) if spec else []:
        found = sorted(Path(folder).glob("libmujoco.so.*")) + sorted(Path(folder).glob("libmujoco.*.dylib"))
        if found:
            return str(found[0])
    return None


def load_mujoco() -> bool:
    """Opens libmujoco for the MuJoCo envs: $TREEVO_MUJOCO_LIB, else the installed mujoco package's.
    Whether it is loaded; a warning says why not when a library was found but does not fit."""
    path = os.environ.get("TREEVO_MUJOCO_LIB") or installed_libmujoco()
    if path is not None and not _core.mujoco_loaded():
        try:
            _core.load_mujoco(path)
        except RuntimeError as e:
            warnings.warn(f"treevo: the MuJoCo envs are unavailable: {e}", stacklevel=2)
    return _core.mujoco_loaded()


NATIVE_ENVS: tuple[type[NativeGymEnv], ...] = (
    NativeCartPole,
    NativeAcrobot,
    NativeMountainCar,
    NativeMountainCarContinuous,
    NativePendulum,
    NativeCartPoleSwingUp,
    *((NativeBipedalWalker, NativeBipedalWalkerHardcore, NativeBipedalWalkerHardcoreHalf)
      if "BipedalWalker-v3" in _core.native_env_ids() else ()),
    *(MUJOCO_ENVS if load_mujoco() else ()),
)


def register_envs() -> None:
    """Registers the ``treevo/`` ids with Gymnasium (again is a no-op)."""
    for cls in NATIVE_ENVS:
        if issubclass(cls, NativeMujocoEnv):
            # Gymnasium's registration, which the native env repeats (tested): making one here would
            # compile its model on every import.
            spec = gym.spec(cls.native_id)
            limit, threshold = spec.max_episode_steps, spec.reward_threshold
        else:
            native = _core.NativeEnv(cls.native_id)
            limit, threshold = native.max_episode_steps, native.reward_threshold
        _register(cls.native_id, f"{__name__}:{cls.__name__}", limit, threshold)
    swingup = _core.NativeEnv("CartPoleSwingUp-v1")
    _register(
        "CartPoleSwingUpPy-v1", "treevo.swingup:CartPoleSwingUpEnv", swingup.max_episode_steps, swingup.reward_threshold
    )


def _register(name: str, entry_point: str, max_episode_steps: int, reward_threshold: float | None) -> None:
    env_id = f"{NAMESPACE}/{name}"
    if env_id not in gym.registry:
        gym.register(
            id=env_id, entry_point=entry_point, max_episode_steps=max_episode_steps, reward_threshold=reward_threshold
        )


register_envs()
