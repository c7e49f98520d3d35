"""Where a walker's hardcore episodes end: falls per obstacle kind, on Gymnasium's course and the port's.

    python benchmarks/walker_falls.py POLICY [--episodes 100] [--seed 0] [--env BipedalWalkerHardcore-v3 ...]

(--env: Gymnasium's hardcore course, the port's, or the port's half course, treevo/BipedalWalkerHardcoreHalf-v3.)

Plays the held-out episodes `treevo eval` plays (the same seeds, returns and lengths) on each env, and
sorts each episode's end: "finish" (the far end), "time limit", or a fall at the obstacle the hull is
over or just before (treevo.walker_course.obstacle_at; "grass" if none). The hull's position is read
from the observed speed (walker_course.hull_x), so both envs are read alike. "passed" counts the
obstacles of each kind an episode got over; a kind's fall rate is its falls over its falls plus passes.
Prints a Markdown table per env, and the episode that got furthest with the `treevo eval --gif` command that
records it (the picture of a walker that falls at the first obstacle most of the time).
"""

from __future__ import annotations

import argparse
from collections import Counter
from dataclasses import dataclass

import numpy as np

from treevo import Policy, _core, seeds
from treevo.envs import episode_limit, make_env, run_episode
from treevo.walker_course import PAST, STEP, gymnasium_boxes, hull_x, obstacle_at, obstacles

FINISH_X = (200 - 10) * STEP  # Gymnasium ends the episode there: TERRAIN_LENGTH - TERRAIN_GRASS steps
KINDS = ["stump", "pit", "stairs up", "stairs down"]


@dataclass
class Furthest:
    """The episode whose hull got furthest: its offset from --seed, its end, and its course's obstacle kinds."""
    episode: int = -1
    x: float = -np.inf
    end: str = ""
    kinds: tuple[str, ...] = ()


def play(policy: Policy, env_id: str, episodes: int, seed: int) -> tuple[np.ndarray, Counter, Counter, Furthest]:
    """Returns, each end's count, how many obstacles of each kind were passed, and the furthest episode."""
    env = make_env(env_id)
    limit = episode_limit(env, 10**9)
    native = env_id.startswith("treevo/")
    returns, ends, passed, furthest = [], Counter(), Counter(), Furthest()
    for i, s in enumerate(seeds.held_out(seed, episodes)):
        states: list[np.ndarray] = []
        episode = run_episode(env, policy, s, limit, trajectory=states)
        boxes = _core.bipedal_walker_course(s, env_id)[1] if native else gymnasium_boxes(env.unwrapped)
        course, x = obstacles(boxes), hull_x(np.array(states))
        returns.append(episode.raw_return)
        passed.update(o.kind for o in course if o.end + PAST * STEP < x)
        if x >= FINISH_X - STEP:
            end = "finish"
        elif episode.steps == limit:
            end = "time limit"
        else:
            at = obstacle_at(course, x)
            end = at.kind if at else "grass"
        ends[end] += 1
        if x > furthest.x:
            furthest = Furthest(i, x, end, tuple(k for k in KINDS if any(o.kind == k for o in course)))
    env.close()
    return np.array(returns), ends, passed, furthest


# The courses whose obstacles play() reads: Gymnasium's hardcore one, and the port's (_core.bipedal_walker_course),
# the curriculum's half course among them; the first two are the default.
COURSES = ("BipedalWalkerHardcore-v3", "treevo/BipedalWalkerHardcore-v3", "treevo/BipedalWalkerHardcoreHalf-v3")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("policy")
    parser.add_argument("--episodes", type=int, default=100)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--env", nargs="+", default=list(COURSES[:2]))
    args = parser.parse_args()
    other = [env_id for env_id in args.env if env_id not in COURSES]
    if other:
        parser.error(f"--env: expected some of {sorted(COURSES)}, got {other}")
    policy = Policy.load(args.policy)
    for env_id in args.env:
        returns, ends, passed, furthest = play(policy, env_id, args.episodes, args.seed)
        print(f"\n{env_id}: {returns.mean():.1f} ± {returns.std():.1f} over {len(returns)} held-out episodes, "
              f"{np.mean(returns >= 300):.0%} ≥ 300\n")
        print("| end | episodes | passed | fall rate |\n|---|---|---|---|")
        for kind in KINDS:
            met = ends[kind] + passed[kind]
            rate = f"{ends[kind] / met:.0%}" if met else "-"
            print(f"| fall: {kind} | {ends[kind]} | {passed[kind]} | {rate} |")
        for end in ("grass", "time limit", "finish"):
            print(f"| {'fall: grass' if end == 'grass' else end} | {ends[end]} | | |")
        print(f"\nfurthest: episode {furthest.episode}, x = {furthest.x:.1f} ({furthest.end}; its course has "
              f"{', '.join(furthest.kinds) or 'no obstacle'}): treevo eval {args.policy} --env {env_id} "
              f"--seed {args.seed + furthest.episode} --episodes 1 --gif walker.gif")


if __name__ == "__main__":
    main()
