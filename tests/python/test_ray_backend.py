"""The Ray backend on a local Ray instance: same fitness as serial, structure changes, dead actors, whole runs."""

import os
import signal
import sys

import numpy as np
import pytest

ray = pytest.importorskip("ray")

import treevo  # noqa: E402
from treevo.config import load_config  # noqa: E402
from treevo.envs import generation_seeds  # noqa: E402
from treevo.evaluation import EpisodeSettings, SerialEvaluator, make_evaluator  # noqa: E402
from treevo.ray_backend import RayEvaluator, init_ray  # noqa: E402
from treevo.rundir import read_metrics  # noqa: E402
from treevo.train import train  # noqa: E402

SETTINGS = EpisodeSettings("CartPole-v1", 200)
# As in test_train.py: a small CartPole run that grows within a few generations.
GROWING = ["budget.target=none", "growth.stagnation_factor=0.1", "growth.max_nodes=7", "env.max_steps=200",
           "optimizer.popsize=6", "budget.confirm_episodes=0", "budget.generations=8"]


@pytest.fixture(scope="module", autouse=True)
def local_ray():
    # Starting Ray costs seconds: once for the module. Every RayEvaluator here
    # finds it running, uses it, and leaves it running.
    started = init_ray(workers=2)
    yield
    if started:
        ray.shutdown()


def population(tree, n=5, seed=0):
    return np.random.default_rng(seed).uniform(-1, 1, (n, tree.num_weights))


def serial_results(tree, pop, seeds):
    serial = SerialEvaluator(SETTINGS)
    try:
        serial.set_tree(tree)
        return serial.evaluate(pop, seeds)
    finally:
        serial.close()


class TestActors:
    """Tests sharing one evaluator: it holds both CPUs, so it is closed (with the
    class) before the tests below start actors of their own."""

    @pytest.fixture(scope="class")
    def evaluator(self):
        ev = RayEvaluator(SETTINGS, workers=2)
        yield ev
        ev.close()

    def test_ray_and_serial_give_identical_fitness(self, evaluator):
        tree = treevo.Tree(4, 2, seed=0)
        pop, seeds = population(tree, 9), generation_seeds(0, 0, 2)
        expected = serial_results(tree, pop, seeds)
        evaluator.set_tree(tree)
        got = evaluator.evaluate(pop, seeds)
        np.testing.assert_array_equal(got.fitness, expected.fitness)
        np.testing.assert_array_equal(got.steps, expected.steps)
        assert evaluator.workers == 2

    def test_a_structure_change_reaches_the_actors(self, evaluator):
        tree = treevo.Tree(4, 2, seed=1)
        seeds = generation_seeds(0, 3, 2)
        evaluator.set_tree(tree)
        evaluator.evaluate(population(tree, 4), seeds)
        tree.add_node(1)
        tree.add_node(2)
        pop = population(tree, 6, seed=1)  # weight vectors of the new length: a stale tree would reject them
        evaluator.set_tree(tree)
        np.testing.assert_array_equal(evaluator.evaluate(pop, seeds).fitness, serial_results(tree, pop, seeds).fitness)

    def test_a_killed_actor_is_replaced_and_the_generation_completes(self, evaluator):
        tree = treevo.Tree(4, 2, seed=2)
        tree.add_node(0)
        pop, seeds = population(tree, 8), generation_seeds(0, 1, 2)
        evaluator.set_tree(tree)
        expected = evaluator.evaluate(pop, seeds)
        restarts = evaluator.restarts
        os.kill(ray.get(evaluator._actors[0].handle.pid.remote()), signal.SIGKILL)
        got = evaluator.evaluate(pop, seeds)
        assert evaluator.restarts == restarts + 1
        np.testing.assert_array_equal(got.fitness, expected.fitness)
        np.testing.assert_array_equal(got.steps, expected.steps)
        # The replacement got the structure: a second generation needs no further restart.
        np.testing.assert_array_equal(evaluator.evaluate(pop, seeds).fitness, expected.fitness)
        assert evaluator.restarts == restarts + 1

    def test_an_error_in_an_actor_reaches_the_caller_and_leaves_the_evaluator_usable(self, evaluator):
        tree = treevo.Tree(4, 2, seed=4)
        seeds = generation_seeds(0, 2, 1)
        evaluator.set_tree(tree)
        wrong = np.zeros((6, tree.num_weights + 1))  # set_weights rejects the length
        with pytest.raises(ValueError):
            evaluator.evaluate(wrong, seeds)
        pop = population(tree, 5, seed=4)
        np.testing.assert_array_equal(evaluator.evaluate(pop, seeds).fitness, serial_results(tree, pop, seeds).fitness)


def test_bipedal_walker_fitness_does_not_depend_on_an_actors_history():
    # BipedalWalker's Box2D world used to carry state from one episode to the
    # next (envs.reset_episode now gives each episode a fresh one): with actors
    # that evaluate different individuals in different orders, fitness would differ.
    settings = EpisodeSettings("BipedalWalker-v3", 120)
    tree = treevo.Tree(24, 4, leaf="constant", seed=0)
    tree.add_node(0)
    pop, seeds = population(tree, 8, seed=3), generation_seeds(0, 0, 1)
    serial = SerialEvaluator(settings)
    ray_evaluator = RayEvaluator(settings, workers=2)
    try:
        serial.set_tree(tree)
        expected = serial.evaluate(pop, seeds)
        backwards = serial.evaluate(pop[::-1], seeds)  # the same episodes after another history
        np.testing.assert_array_equal(backwards.fitness[::-1], expected.fitness)
        ray_evaluator.set_tree(tree)
        got = ray_evaluator.evaluate(pop, seeds)
        np.testing.assert_array_equal(got.fitness, expected.fitness)
        np.testing.assert_array_equal(got.steps, expected.steps)
    finally:
        serial.close()
        ray_evaluator.close()


def test_without_ray_the_backend_asks_for_the_extra(monkeypatch):
    monkeypatch.setitem(sys.modules, "ray", None)  # `import ray` now fails as if it were not installed
    monkeypatch.delitem(sys.modules, "treevo.ray_backend")
    with pytest.raises(ValueError, match=r"pip install \.\[ray\]"):
        make_evaluator("ray", SETTINGS, workers=1)


def test_ray_backend_gives_the_identical_run(tmp_path):
    def metrics(backend):
        overrides = [*GROWING, f"evaluation.backend={backend}", "evaluation.workers=2"]
        train(load_config("configs/cartpole.toml", overrides), tmp_path / backend)
        return [{k: v for k, v in row.items() if k != "elapsed_s"} for row in read_metrics(tmp_path / backend)]

    serial = metrics("serial")
    assert any(row["grew"] for row in serial), "the run must grow, so a structure change is part of it"
    assert metrics("ray") == serial  # the run's evaluator came from make_evaluator("ray", ...)
    assert ray.is_initialized(), "an evaluator that did not start Ray must not shut it down"
