"""treevo/BipedalWalker-v3 and treevo/BipedalWalkerHardcore-v3, the walker on Box2D 2.3 in C++,
against Gymnasium's own: the same physics and the same course generator, so trajectories and
scores carry over; and treevo's half-hardcore course between the two."""

from collections import Counter
from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils import seeding

import treevo
from treevo import _core
from treevo.envs import reset_episode
from treevo.held_out import evaluate_policy
from treevo.walker_course import STEP, Obstacle, gymnasium_boxes, obstacle_at, obstacles

ROOT = Path(__file__).resolve().parents[2]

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


def test_the_hardcore_walker_registers_gymnasiums_limits():
    env = gym.make("treevo/BipedalWalkerHardcore-v3")
    assert (env.spec.max_episode_steps, env.spec.reward_threshold) == (2000, 300)
    assert env.observation_space == gym.make("treevo/BipedalWalker-v3").observation_space
    obs, _ = env.reset(seed=2)
    assert env.observation_space.contains(obs)
    assert len(_core.bipedal_walker_course(2, "treevo/BipedalWalker-v3")[1]) == 0  # the normal course has no obstacles


def gymnasium_courses(seeds):
    """Gymnasium's own hardcore generator, run on a fresh world per seed (no walker: 6 ms a course)."""
    import Box2D

    core = gym.make("BipedalWalkerHardcore-v3").unwrapped
    for seed in seeds:
        core._np_random, _ = seeding.np_random(seed)
        core.world = Box2D.b2World()
        core._generate_terrain(True)
        yield np.array(core.terrain_y), gymnasium_boxes(core)


def summary(courses):
    """Per course: the obstacles of each kind, and the ground's lowest and highest point;
    over all: how often each (kind, size) occurs."""
    per_course, sizes = [], Counter()
    for ground_y, boxes in courses:
        found = obstacles(boxes)
        kinds = Counter(o.kind for o in found)
        per_course.append([kinds["stump"], kinds["pit"], kinds["stairs up"], kinds["stairs down"],
                           ground_y.min(), ground_y.max()])
        sizes.update((o.kind, o.size) for o in found)
    return np.array(per_course), sizes


def test_hardcore_courses_follow_gymnasiums_distribution():
    # The port draws its own numbers (treevo::Rng): the same distribution, not the same courses.
    seeds = range(200)
    gymnasium, gymnasium_sizes = summary(gymnasium_courses(seeds))
    native, native_sizes = summary(_core.bipedal_walker_course(s) for s in seeds)
    # Gymnasium's sizes: stumps of 1-2 steps, pits 3-4 wide, staircases of 3-4 stairs, up or down.
    kinds = {(kind, size) for kind in ("stairs up", "stairs down") for size in (3, 4)}
    assert set(native_sizes) == set(gymnasium_sizes) == kinds | {("stump", 1), ("stump", 2), ("pit", 3), ("pit", 4)}
    assert gymnasium[:, :4].sum(axis=1).mean() > 10  # a dozen obstacles a course: the counts mean something
    # Obstacles of each kind per course, the ground's extremes: means within 4 standard errors.
    error = np.sqrt((gymnasium.var(axis=0) + native.var(axis=0)) / len(seeds))
    assert (np.abs(native.mean(axis=0) - gymnasium.mean(axis=0)) < 4 * error).all(), (
        native.mean(axis=0), gymnasium.mean(axis=0))
    # Each size's share of its kind (about 1/2), within 4 standard errors of a proportion.
    for kind, size in native_sizes:
        shares = [sizes[kind, size] / sum(n for (k, _), n in sizes.items() if k == kind)
                  for sizes in (native_sizes, gymnasium_sizes)]
        assert abs(shares[0] - shares[1]) < 4 * np.sqrt(0.5 / native_sizes[kind, size]), (kind, size, shares)


def test_the_committed_walker_falls_alike_on_both_hardcore_courses():
    # The normal course's walker (310 there) falls at the obstacles of either course: -88.7 and -91.7
    # over 30 held-out episodes; these 20 were -85.6 (Gymnasium) and -90.3 (the port).
    policy = treevo.Policy.load(ROOT / "results/bipedal_walker/ars_linear_leaf/policy.json")
    scores = {env_id: evaluate_policy(policy, env_id, episodes=20, workers=2).returns.mean()
              for env_id in ("BipedalWalkerHardcore-v3", "treevo/BipedalWalkerHardcore-v3")}
    assert scores["BipedalWalkerHardcore-v3"] < 0  # on the normal course it scores 310: the obstacles are there
    assert abs(scores["treevo/BipedalWalkerHardcore-v3"] - scores["BipedalWalkerHardcore-v3"]) < 25, scores


# Courses laid before the half-hardcore course was added (2026-12-24): adding it must not move a draw of the
# two Gymnasium courses. Per seed: the ground's summed height on the normal and the hardcore course, the
# hardcore course's box count and first box.
LAID_BEFORE = {
    0: (664.3007027482897, 358.9503809839878, 28, (9.333333333333334, 1.4666666666666668, 9.8, 3.3333333333333335)),
    1: (667.254723208355, 590.3374588853206, 29, (9.333333333333334, 3.3333333333333335, 9.8, 3.8000000000000003)),
    2: (657.1509243756614, 623.711657196641, 28,
        (9.333333333333334, 3.3333333333333335, 10.266666666666667, 4.266666666666667)),
}


@pytest.mark.parametrize("seed", sorted(LAID_BEFORE))
def test_the_normal_and_hardcore_courses_are_laid_as_before(seed):
    normal_sum, hardcore_sum, boxes, first = LAID_BEFORE[seed]
    ground, none = _core.bipedal_walker_course(seed, "BipedalWalker-v3")
    assert ground.sum() == pytest.approx(normal_sum, rel=1e-12) and len(none) == 0
    ground, hard = _core.bipedal_walker_course(seed, "BipedalWalkerHardcore-v3")
    assert ground.sum() == pytest.approx(hardcore_sum, rel=1e-12) and len(hard) == boxes
    np.testing.assert_allclose(hard[0], first, rtol=1e-12)


def test_the_half_hardcore_course_lies_between_the_normal_and_the_hardcore_one():
    # treevo's curriculum step: the same walker (tree.init takes a normal course's policy), the hardcore
    # time limit, and fewer obstacles, so the normal course's walker goes further before it falls.
    env = gym.make("treevo/BipedalWalkerHardcoreHalf-v3")
    assert env.spec.max_episode_steps == 2000 and env.observation_space.shape == (24,)
    policy = treevo.Policy.load(ROOT / "results/bipedal_walker/ars_linear_leaf/policy.json")
    scores = [evaluate_policy(policy, f"treevo/{env_id}", episodes=30, workers=2).returns.mean()
              for env_id in ("BipedalWalker-v3", "BipedalWalkerHardcoreHalf-v3", "BipedalWalkerHardcore-v3")]
    assert scores[0] > scores[1] > scores[2], scores


def test_a_course_is_asked_for_by_its_walkers_id():
    half = _core.bipedal_walker_course(5, "treevo/BipedalWalkerHardcoreHalf-v3")
    hard = _core.bipedal_walker_course(5)  # the hardcore course, as the walker's fall counts read it
    np.testing.assert_array_equal(hard[1], _core.bipedal_walker_course(5, "BipedalWalkerHardcore-v3")[1])
    assert 0 < len(half[1]) and not np.array_equal(half[1], hard[1][: len(half[1])])
    with pytest.raises(ValueError, match='no walker course for "treevo/Pendulum-v1": expected one of BipedalWalker-v3, '):
        _core.bipedal_walker_course(5, "treevo/Pendulum-v1")


def test_a_fall_is_put_at_the_obstacle_the_hull_is_over_or_just_before():
    # One course of each kind, in steps: a 2-step stump at 30, a pit of 3 at 50, 3 stairs down at 70.
    boxes = np.array([[30, 5, 32, 7], [50, 1, 51, 5], [53, 1, 54, 5], [70, 4, 74, 5], [74, 3, 78, 4],
                      [78, 2, 82, 3]]) * STEP
    course = obstacles(boxes[::-1])  # any order: read left to right
    assert course == [Obstacle("stump", 30 * STEP, 32 * STEP, 2), Obstacle("pit", 50 * STEP, 54 * STEP, 3),
                      Obstacle("stairs down", 70 * STEP, 82 * STEP, 3)]
    assert [getattr(obstacle_at(course, x * STEP), "kind", None) for x in (20, 26, 33, 40, 52, 75, 90)] == [
        None, "stump", "stump", None, "pit", "stairs down", None]
    with pytest.raises(ValueError, match="a box 3 x 1 steps at x = 4.67 is no obstacle"):
        obstacles(np.array([[10, 0, 13, 1]]) * STEP)
