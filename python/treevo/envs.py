"""Environments by Gymnasium id, fitness shaping, and the episode loop (Algorithm 5); episode seeds are seeds.py's."""

from __future__ import annotations

import functools
import sys
from collections.abc import Callable
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import gymnasium as gym
import numpy as np

from . import _core

if TYPE_CHECKING:
    from .policy import Policy  # the episode loops take one; annotations only

# Envs whose policies play another's as they are: the same body, observations and actions on
# another course (a walker trained on the normal course starts the hardcore one with tree.init).
SAME_AGENT: dict[str, str] = {"BipedalWalkerHardcore-v3": "BipedalWalker-v3",
                              "BipedalWalkerHardcoreHalf-v3": "BipedalWalker-v3"}

# Readable input names for `treevo show`, in each env's observation order.
OBSERVATION_NAMES: dict[str, list[str]] = {
    "LunarLander-v3": ["x", "y", "vx", "vy", "angle", "angular_velocity", "left_leg", "right_leg"],
    "CartPole-v1": ["cart_position", "cart_velocity", "pole_angle", "pole_angular_velocity"],
    "Acrobot-v1": ["cos_theta1", "sin_theta1", "cos_theta2", "sin_theta2", "theta1_velocity", "theta2_velocity"],
    "MountainCar-v0": ["position", "velocity"],
    "MountainCarContinuous-v0": ["position", "velocity"],
    "Pendulum-v1": ["cos_theta", "sin_theta", "angular_velocity"],
    "BipedalWalker-v3": [
        "hull_angle", "hull_angular_velocity", "vx", "vy",
        "hip1_angle", "hip1_speed", "knee1_angle", "knee1_speed", "leg1_contact",
        "hip2_angle", "hip2_speed", "knee2_angle", "knee2_speed", "leg2_contact",
    ] + [f"lidar{i}" for i in range(10)],
}
OBSERVATION_NAMES["BipedalWalkerHardcore-v3"] = OBSERVATION_NAMES["BipedalWalker-v3"]
# The native envs observe what Gymnasium's do (a course of treevo's own, as its agent does); the swing-up is
# treevo's own.
OBSERVATION_NAMES |= {f"treevo/{env_id}": OBSERVATION_NAMES[SAME_AGENT.get(env_id, env_id)]
                      for env_id in _core.native_env_ids() if SAME_AGENT.get(env_id, env_id) in OBSERVATION_NAMES}
# Names of the discrete actions, in order (`treevo show` prints a constant leaf as its action).
ACTION_NAMES: dict[str, list[str]] = {
    "LunarLander-v3": ["nothing", "left_engine", "main_engine", "right_engine"],
    "CartPole-v1": ["push_left", "push_right"],
    "Acrobot-v1": ["torque_minus", "no_torque", "torque_plus"],
    "MountainCar-v0": ["accelerate_left", "no_acceleration", "accelerate_right"],
}
ACTION_NAMES |= {f"treevo/{env_id}": ACTION_NAMES[env_id] for env_id in _core.native_env_ids()
                 if env_id in ACTION_NAMES}
_SWINGUP_NAMES = ["cart_position", "cart_velocity", "cos_theta", "sin_theta", "pole_angular_velocity"]
OBSERVATION_NAMES |= {"treevo/CartPoleSwingUp-v1": _SWINGUP_NAMES, "treevo/CartPoleSwingUpPy-v1": _SWINGUP_NAMES}
ACTION_NAMES |= {"treevo/CartPoleSwingUp-v1": ACTION_NAMES["CartPole-v1"],
                 "treevo/CartPoleSwingUpPy-v1": ACTION_NAMES["CartPole-v1"]}

def same_agent(a: str, b: str) -> bool:
    """Whether a policy for env `a` is one for env `b`: the same id up to SAME_AGENT, namespace kept."""
    def agent(env_id: str) -> str:
        namespace, slash, name = env_id.rpartition("/")
        return namespace + slash + SAME_AGENT.get(name, name)

    return agent(a) == agent(b)


Shaping = Callable[[float, bool, np.ndarray], float]


def make_env(env_id: str, render_mode: str | None = None) -> gym.Env:
    """The environment for an id, with a clear error for an unknown id."""
    try:
        # Gymnasium's MuJoCo models have a camera that follows the body; its default camera stays where the
        # episode began (it sets trackbodyid on a free camera, which ignores it), so a hopper walks out of view.
        follow = render_mode is not None and "mujoco" in str(gym.spec(env_id).entry_point)
        return gym.make(env_id, render_mode=render_mode, **({"camera_name": "track"} if follow else {}))
    except (gym.error.Error, ImportError) as e:  # ImportError: a namespace whose package is missing (phys2d: jax)
        raise ValueError(f"cannot make environment {env_id!r}: {e}") from None


@functools.cache  # an id's spaces never change: a command that resolves, checks and opens an env makes it once
def env_spaces(env_id: str) -> tuple[gym.Space, gym.Space]:
    """The observation and action spaces of `env_id` (an env made and closed for them);
    ValueError unless the observation is a flat vector, as a tree reads it."""
    env = make_env(env_id)
    spaces = env.observation_space, env.action_space
    env.close()
    shape = spaces[0].shape
    if not isinstance(spaces[0], gym.spaces.Box) or shape is None or len(shape) != 1:
        raise ValueError(f"{env_id}: a tree reads a flat vector observation (a 1-D Box), but this env observes "
                         f"{spaces[0]}")
    return spaces


def env_shape(env_id: str) -> tuple[int, int, Any]:
    """The env's (inputs, outputs, action space): what a search's tree is built for."""
    observation_space, action_space = env_spaces(env_id)
    outputs = int(action_space.n) if hasattr(action_space, "n") else int(np.prod(action_space.shape))
    return int(np.prod(observation_space.shape)), outputs, action_space


def env_id_for(policy: Policy, env_id: str | None, role: str = "policy") -> str:
    """`env_id` if given, else the one the policy file names; a ValueError if neither is there, or if the
    policy's tree does not fit that env (checked here, before any episode, the same for native and Gymnasium ids)."""
    env_id = env_id or policy.env_id
    if not env_id:
        raise ValueError(f"the {role} names no environment; pass --env")
    inputs, outputs, _ = env_shape(env_id)
    if (policy.tree.inputs, policy.tree.outputs) != (inputs, outputs):
        raise ValueError(f"the {role}'s tree takes {policy.tree.inputs} inputs and gives {policy.tree.outputs} "
                         f"outputs, {env_id} needs {inputs} and {outputs}")
    return env_id


def episode_limit(env: gym.Env, max_steps: int) -> int:
    """`max_steps`, but never beyond the environment's registered time limit."""
    registered = env.spec.max_episode_steps if env.spec is not None else None
    return min(max_steps, registered) if registered else max_steps


def _reuses_its_box2d_world(core: gym.Env) -> bool:
    # An env can only be a BipedalWalker once its module is loaded: looking it
    # up, not importing it, keeps Box2D out of every other run.
    module = sys.modules.get("gymnasium.envs.box2d.bipedal_walker")
    return module is not None and isinstance(core, module.BipedalWalker)


def reset_episode(env: gym.Env, seed: int) -> np.ndarray:
    """Reset the unwrapped env for an episode that depends on `seed` alone; the first observation.

    BipedalWalker keeps one Box2D world for its whole life, and the world's
    bookkeeping (body and contact order) carries over from one episode to the
    next: the same seed and actions then give a different episode depending on
    what the instance ran before, so a fitness would depend on which worker
    evaluated it after which individuals. A fresh world per episode, as
    LunarLander makes itself, removes that.
    """
    core = env.unwrapped
    if _reuses_its_box2d_world(core):
        import Box2D

        core._destroy()  # the old world left empty, its contact listener unhooked: freeing it is safe
        core.world = Box2D.b2World()  # as BipedalWalker.__init__ makes it
    obs, _ = core.reset(seed=seed)
    return obs


@dataclass
class Episode:
    ret: float  # the summed (shaped) reward
    steps: int
    raw_return: float  # the environment's own summed reward


def run_episode(
    env: gym.Env,
    policy: Policy,
    seed: int,
    max_steps: int,
    shaping: Shaping | None = None,
    on_step: Callable[[gym.Env], None] | None = None,
    observations: np.ndarray | None = None,
    trajectory: list[np.ndarray] | None = None,
) -> Episode:
    """One episode (Algorithm 5) on the unwrapped env: Gymnasium's wrappers add
    per-step cost, so the time limit is enforced here instead (see episode_limit).

    The step loop runs in C++ (``_core.play_steps``): the interpreter runs only
    the env's own step (and the shaping and on_step hooks, if given).
    ``observations`` (float64, 1 + 2 * inputs values), if given, gets the
    episode's observation sums added (see _core.play_steps). ``trajectory``, if
    given, gets every observation the policy acted on appended."""
    core = env.unwrapped
    obs = reset_episode(env, seed)
    hook = None if on_step is None else functools.partial(on_step, core)
    step = core.step if trajectory is None else _recording(core.step, trajectory)
    if trajectory is not None:
        trajectory.append(np.array(obs, dtype=np.float64))
    ret, steps, raw = _core.play_steps(policy, step, obs, max_steps, shaping, hook, observations)
    if trajectory is not None:
        trajectory.pop()  # the observation after the last step: nothing acted on it
    return Episode(ret=ret, steps=steps, raw_return=raw)


def trajectories(env: gym.Env, policy: Policy, seeds: list[int], max_steps: int
                 ) -> list[tuple[list[np.ndarray], Episode]]:
    """Each seed's episode of `policy` (unshaped): the states it acted in, and the episode
    (distill's students and teacher; refine's split labels and the current tree its moves are
    paired with, through an evaluator's ``trajectories``)."""
    played = []
    for s in seeds:
        states: list[np.ndarray] = []
        played.append((states, run_episode(env, policy, s, max_steps, trajectory=states)))
    return played


def replayed_episode(env: gym.Env, policy: Policy, seed: int, actions: list, max_steps: int) -> Episode:
    """The unshaped episode on `seed` that takes `actions` first, then `policy`'s: the one step
    loop, with the policy's first actions overridden (an env that is deterministic given its seed
    and actions replays the policy's own episode up to where `actions` differ from it)."""
    core, forced = env.unwrapped, iter(actions)
    ret, steps, raw = _core.play_steps(policy, lambda action: core.step(next(forced, action)),
                                       reset_episode(env, seed), max_steps)
    return Episode(ret=ret, steps=steps, raw_return=raw)


def _recording(step: Callable, trajectory: list[np.ndarray]) -> Callable:
    def recorded(action):
        result = step(action)
        trajectory.append(np.array(result[0], dtype=np.float64))
        return result

    return recorded


def shaping_for(name: str) -> Shaping | None:
    """env.shaping's `name` as C++ defines it (_core.RewardShaping, the shaping native episodes run:
    "clip", rewards in [-1, 1], as ARS trains on BipedalWalker; "bipedal", no -100 for a fall, with
    which standing still is the safest policy, thesis §4.3.2), which play_steps applies without a
    Python call per step; None for "none". C++ refuses an unknown name, naming the known ones."""
    return None if name == "none" else _core.RewardShaping(name)
