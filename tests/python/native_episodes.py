"""The step-by-step Python reference for native rollouts: treevo.envs.run_episode's
loop (Algorithm 5), written out over treevo._core.NativeEnv. Shared by the
rollout-binding and evaluator tests; not a test module itself."""

from __future__ import annotations

import gymnasium as gym
import numpy as np

from treevo import Policy, _core


def _gym_seeds_are_native_seeds() -> bool:
    """Whether gym.make("treevo/<id>").reset(seed=s) starts where NativeEnv.reset(s) does."""
    obs, _ = gym.make("treevo/CartPole-v1").reset(seed=123)
    return bool(np.array_equal(obs, _core.NativeEnv("CartPole-v1").reset(123).astype(np.float32)))


# Native rollouts and treevo-eval reset the native env with the episode seed
# itself; the Python path must too for the two to play the same episodes.
GYM_SEEDS_ARE_NATIVE_SEEDS = _gym_seeds_are_native_seeds()
SEEDING_MISMATCH = ("treevo/ Gymnasium envs seed the native env with a number drawn from np_random(seed), "
                    "not with the seed itself, so the Python path plays other episodes than native rollouts")


def python_episode(policy: Policy, env: _core.NativeEnv, seed: int, limit: int) -> tuple[float, int]:
    """The policy acts on float32 observations, as the treevo/ Gymnasium envs give them."""
    obs = env.reset(seed)
    ret, steps = 0.0, 0
    while steps < limit:
        obs, reward, terminated = env.step(policy.act(obs.astype(np.float32)))
        ret += reward
        steps += 1
        if terminated:
            break
    return ret, steps


def python_rollouts(policy: Policy, env_id: str, seeds: list[int], max_steps: int | None = None):
    """(returns, lengths) arrays as native_rollouts gives them."""
    env = _core.NativeEnv(env_id)
    limit = env.max_episode_steps if max_steps is None else min(max_steps, env.max_episode_steps)
    episodes = [python_episode(policy, env, s, limit) for s in seeds]
    return np.array([r for r, _ in episodes]), np.array([n for _, n in episodes], dtype=np.int64)


def random_policy(env_id: str, nodes: int, seed: int, leaf: str = "perceptron") -> Policy:
    """A grown tree with random weights in [-2, 2], acting in the env's space."""
    env = _core.NativeEnv(env_id)
    space = env.action_space
    rng = np.random.default_rng(seed)
    tree = _core.Tree(env.observation_dim, space.tree_outputs, leaf=leaf, seed=int(rng.integers(2**32)))
    while tree.num_nodes < nodes:
        tree.add_node(int(rng.integers(2**32)))
    tree.set_weights(rng.uniform(-2.0, 2.0, tree.num_weights))
    return Policy(tree, space, env_id=env_id)
