"""Episodes, seeds and evaluation backends."""

import gymnasium as gym
import numpy as np
import pytest

import treevo
from treevo.envs import (HELD_OUT_SEED_BASE, TRAIN_SEED_LIMIT, episode_limit, generation_seeds, held_out_seeds,
                         make_env, run_episode, shaping_for)
from treevo.evaluation import EpisodeSettings, ProcessEvaluator, SerialEvaluator, make_evaluator

SETTINGS = EpisodeSettings("CartPole-v1", 200)


def population(tree, n=5, seed=0):
    return np.random.default_rng(seed).uniform(-1, 1, (n, tree.num_weights))


def test_held_out_seeds_never_meet_training_seeds():
    train = {s for g in range(200) for s in generation_seeds(0, g, 3)}
    assert max(train) < TRAIN_SEED_LIMIT <= min(held_out_seeds(0, 100)) == HELD_OUT_SEED_BASE


def test_episode_limit_never_exceeds_the_registered_limit():
    env = make_env("CartPole-v1")
    assert episode_limit(env, 10_000) == 500 and episode_limit(env, 50) == 50


def test_run_episode_matches_a_plain_gymnasium_loop():
    env = make_env("CartPole-v1")
    tree = treevo.Tree(4, 2, seed=3)
    policy = treevo.Policy(tree, env.action_space)
    episode = run_episode(env, policy, seed=11, max_steps=500)
    reference = gym.make("CartPole-v1")
    obs, _ = reference.reset(seed=11)
    total, steps, done = 0.0, 0, False
    while not done:
        obs, reward, terminated, truncated, _ = reference.step(policy.act(obs))
        total, steps, done = total + reward, steps + 1, terminated or truncated
    assert (episode.ret, episode.steps) == (total, steps)


def test_bipedal_shaping_removes_only_the_fall_penalty():
    shaping = shaping_for("bipedal")
    assert shaping(-100.0, True, np.zeros(24)) == 0.0 and shaping(0.25, False, np.zeros(24)) == 0.25
    assert shaping_for("none") is None
    with pytest.raises(ValueError, match="unknown shaping"):
        shaping_for("sparse")


def test_serial_and_process_backends_agree():
    tree = treevo.Tree(4, 2, seed=0)
    pop, seeds = population(tree, 7), generation_seeds(0, 0, 2)
    serial = SerialEvaluator(SETTINGS)
    serial.set_tree(tree)
    expected = serial.evaluate(pop, seeds)
    pool = ProcessEvaluator(SETTINGS, workers=2)
    try:
        pool.set_tree(tree)
        got = pool.evaluate(pop, seeds)
        np.testing.assert_array_equal(got.fitness, expected.fitness)
        np.testing.assert_array_equal(got.steps, expected.steps)
        tree.add_node(1)  # a new structure reaches the workers
        serial.set_tree(tree)
        pool.set_tree(tree)
        pop = population(tree, 4, seed=1)
        np.testing.assert_array_equal(pool.evaluate(pop, seeds).fitness, serial.evaluate(pop, seeds).fitness)
    finally:
        pool.close()


def test_a_dead_worker_is_replaced_and_its_work_redone():
    tree = treevo.Tree(4, 2, seed=0)
    pop, seeds = population(tree, 6), generation_seeds(0, 1, 2)
    pool = ProcessEvaluator(SETTINGS, workers=2)
    try:
        pool.set_tree(tree)
        expected = pool.evaluate(pop, seeds)
        pool._workers[0].process.kill()
        pool._workers[0].process.join()
        got = pool.evaluate(pop, seeds)
        np.testing.assert_array_equal(got.fitness, expected.fitness)
        assert pool.restarts == 1
    finally:
        pool.close()


def test_unknown_backend_and_env_are_clear_errors():
    with pytest.raises(ValueError, match="unknown evaluation backend 'gpu'"):
        make_evaluator("gpu", SETTINGS)
    with pytest.raises(ValueError, match="cannot make environment 'Nope-v0'"):
        make_env("Nope-v0")
