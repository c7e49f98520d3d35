"""Held-out evaluation of a saved policy: episodes on seeds no training run uses."""

from __future__ import annotations

import io
from dataclasses import dataclass

import gymnasium as gym
import numpy as np

from . import seeds
from .atomic import atomic_write_bytes
from .envs import env_id_for, episode_limit, make_env, run_episode
from .evaluation import evaluate
from .policy import Policy


@dataclass
class EvalReport:
    env_id: str
    episodes: int
    returns: np.ndarray
    lengths: np.ndarray
    threshold: float | None  # the env's registered reward_threshold

    def as_dict(self) -> dict:
        r, above = self.returns, None if self.threshold is None else float(np.mean(self.returns >= self.threshold))
        return {"env_id": self.env_id, "episodes": self.episodes, "mean": float(r.mean()), "std": float(r.std()),
                "min": float(r.min()), "max": float(r.max()), "mean_length": float(self.lengths.mean()),
                "threshold": self.threshold, "share_above_threshold": above}

    def text(self) -> str:
        d = self.as_dict()
        line = (f"{self.env_id}: {self.episodes} episodes, return {d['mean']:.2f} ± {d['std']:.2f} "
                f"(min {d['min']:.2f}, max {d['max']:.2f}), mean length {d['mean_length']:.1f}")
        if self.threshold is not None:
            line += f", {100 * d['share_above_threshold']:.0f}% of episodes >= {self.threshold:g}"
        return line


def evaluate_policy(policy: Policy, env_id: str | None = None, episodes: int = 100, seed: int = 0,
                    max_steps: int | None = None, workers: int = 1) -> EvalReport:
    """Raw (unshaped) returns under the env's registered time limit, on `workers`
    processes (1: this one; 0: one per core), as training plays its episodes."""
    env_id, held_out = env_id_for(policy, env_id), seeds.held_out(seed, episodes)
    played = evaluate(policy, held_out, env_id=env_id, workers=workers, max_steps=max_steps)
    threshold = gym.spec(env_id).reward_threshold
    return EvalReport(env_id, episodes, played.returns, played.lengths, threshold)


GIF_FRAME_EVERY = 2  # steps per frame: keeps rendering time and file size down


def record_gif(policy: Policy, env_id: str, seed: int, path: str, limit: int | None = None) -> None:
    """The first held-out episode of `evaluate_policy(..., seed)`, replayed on a rendering env, as a GIF."""
    from PIL import Image

    env = make_env(env_id, render_mode="rgb_array")
    limit = episode_limit(env, limit or 10**9)
    frames: list[Image.Image] = []
    step = 0

    def capture(core) -> None:
        # Half size, one shared 64-colour palette: GIF encoding is otherwise the slow part.
        nonlocal step
        if step % GIF_FRAME_EVERY == 0:
            frame = Image.fromarray(core.render()).reduce(2)
            frames.append(frame.quantize(64) if not frames else frame.quantize(palette=frames[0]))
        step += 1

    run_episode(env, policy, seeds.held_out(seed, 1)[0], limit, on_step=capture)
    env.close()
    gif = io.BytesIO()
    frames[0].save(gif, format="GIF", save_all=True, append_images=frames[1:], duration=40 * GIF_FRAME_EVERY, loop=0)
    atomic_write_bytes(path, gif.getvalue())
