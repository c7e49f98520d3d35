"""The Ray backend on a local Ray instance: same fitness as serial, structure changes, dead actors,
episode errors, chunking, whole runs."""

import os
import signal
import sys

import failing_env
import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

ray = pytest.importorskip("ray")

import treevo  # noqa: E402
from treevo.config import load_config  # noqa: E402
from treevo.seeds import generation_seeds  # noqa: E402
from treevo import ray_backend  # noqa: E402
from treevo.evaluation import SerialEvaluator, make_evaluator  # noqa: E402
from treevo.runner import EpisodeSettings, EvaluationError  # noqa: E402
from treevo.ray_backend import RayEvaluator, chunk_size, init_ray, min_chunk  # noqa: E402
from treevo.rundir import read_metrics  # noqa: E402
from treevo.train import train  # noqa: E402

SETTINGS = EpisodeSettings("CartPole-v1", 200)
# As in test_train.py: a small CartPole run that grows within a few generations.
GROWING = ["budget.target=none", "growth.stagnation_factor=0.1", "growth.max_nodes=7", "env.max_steps=200",
           "optimizer.popsize=6", "budget.confirm_episodes=0", "budget.generations=8"]


# Ray's workers take their environment from the Ray started here, not from the
# test that runs: every actor can make failing_env's CartPole, which kills its
# process on this seed (no generation_seeds() seed is this small).
KILLING_SEED = 7


@pytest.fixture(scope="module", autouse=True)
def local_ray():
    # Starting Ray costs seconds: once for the module. Every RayEvaluator here
    # finds it running, uses it, and leaves it running.
    if ray.is_initialized():  # another module's Ray: without the environment below
        ray.shutdown()
    with pytest.MonkeyPatch.context() as patch:
        patch.setenv("PYTHONPATH", os.pathsep.join([os.path.dirname(failing_env.__file__), *sys.path]))
        patch.setenv(failing_env.KILL_SEED, str(KILLING_SEED))
        started = init_ray(workers=2)
    yield
    if started:
        ray.shutdown()


def serial_results(tree, pop, seeds):
    serial = SerialEvaluator(SETTINGS)
    try:
        serial.set_tree(tree)
        return serial.evaluate(pop, seeds)
    finally:
        serial.close()


@pytest.fixture(scope="class")
def evaluator():
    # It holds both CPUs, so it is closed (with TestActors) before the tests
    # below start actors of their own.
    ev = RayEvaluator(SETTINGS, workers=2)
    yield ev
    ev.close()


class TestActors:
    """Tests sharing one evaluator."""

    def test_ray_and_serial_give_identical_fitness(self, evaluator, population):
        tree = treevo.Tree(4, 2, seed=0)
        pop, seeds = population(tree, 9), generation_seeds(0, 0, 2)
        expected = serial_results(tree, pop, seeds)
        evaluator.set_tree(tree)
        got = evaluator.evaluate(pop, seeds)
        np.testing.assert_array_equal(got.returns, expected.returns)
        np.testing.assert_array_equal(got.lengths, expected.lengths)
        assert evaluator.workers == 2

    def test_a_structure_change_reaches_the_actors(self, evaluator, population):
        tree = treevo.Tree(4, 2, seed=1)
        seeds = generation_seeds(0, 3, 2)
        evaluator.set_tree(tree)
        evaluator.evaluate(population(tree, 4), seeds)
        tree.add_node(1)
        tree.add_node(2)
        pop = population(tree, 6, seed=1)  # weight vectors of the new length: a stale tree would reject them
        evaluator.set_tree(tree)
        np.testing.assert_array_equal(evaluator.evaluate(pop, seeds).returns, serial_results(tree, pop, seeds).returns)

    def test_a_killed_actor_is_replaced_and_the_generation_completes(self, evaluator, population):
        tree = treevo.Tree(4, 2, seed=2)
        tree.add_node(0)
        pop, seeds = population(tree, 8), generation_seeds(0, 1, 2)
        evaluator.set_tree(tree)
        expected = evaluator.evaluate(pop, seeds)
        restarts = evaluator.restarts
        os.kill(ray.get(evaluator._actors[0].handle.pid.remote()), signal.SIGKILL)
        got = evaluator.evaluate(pop, seeds)
        assert evaluator.restarts == restarts + 1
        np.testing.assert_array_equal(got.returns, expected.returns)
        np.testing.assert_array_equal(got.lengths, expected.lengths)
        # The replacement got the structure: a second generation needs no further restart.
        np.testing.assert_array_equal(evaluator.evaluate(pop, seeds).returns, expected.returns)
        assert evaluator.restarts == restarts + 1

    def test_an_episode_that_raises_is_an_evaluation_error_and_leaves_the_evaluator_usable(self, evaluator, population):
        tree = treevo.Tree(4, 2, seed=4)
        seeds = generation_seeds(0, 2, 1)
        evaluator.set_tree(tree)
        wrong = np.zeros((6, tree.num_weights + 1))  # set_weights rejects the length in the actor
        # Every episode raises: the first to report is the one named.
        with pytest.raises(EvaluationError, match=rf"individual \d on seed {seeds[0]} raised:\n(.|\n)*ValueError"):
            evaluator.evaluate(wrong, seeds)
        pop = population(tree, 5, seed=4)
        np.testing.assert_array_equal(evaluator.evaluate(pop, seeds).returns, serial_results(tree, pop, seeds).returns)

    def test_short_episodes_go_out_in_one_call_per_actor(self, evaluator, monkeypatch, population):
        tree = treevo.Tree(4, 2, seed=5)
        pop, seeds = population(tree, 9, seed=5), generation_seeds(0, 4, 2)
        expected = serial_results(tree, pop, seeds)
        evaluator.set_tree(tree)
        monkeypatch.setattr(ray_backend, "CALL_SECONDS", 0.0)  # calls cost nothing: chunks shrink to one episode
        evaluator.evaluate(pop, seeds)
        calls = evaluator.calls
        np.testing.assert_array_equal(evaluator.evaluate(pop, seeds).returns, expected.returns)
        guided = evaluator.calls - calls
        assert guided > evaluator.workers
        monkeypatch.setattr(ray_backend, "CALL_SECONDS", 60.0)  # a call costs more than any episode: one per actor
        calls = evaluator.calls
        got = evaluator.evaluate(pop, seeds)
        assert evaluator.calls - calls == evaluator.workers
        np.testing.assert_array_equal(got.returns, expected.returns)
        np.testing.assert_array_equal(got.lengths, expected.lengths)

    def test_a_population_too_large_for_the_call_goes_through_the_object_store(self, evaluator, monkeypatch,
                                                                              population):
        tree = treevo.Tree(4, 2, seed=6)
        pop, seeds = population(tree, 7, seed=6), generation_seeds(0, 5, 2)
        monkeypatch.setattr(ray_backend, "INLINE_BYTES", 0)
        puts, real_put = [], ray.put
        monkeypatch.setattr(ray, "put", lambda value: puts.append(1) or real_put(value))
        evaluator.set_tree(tree)  # set_tree puts the structure: counted from here
        puts.clear()
        got = evaluator.evaluate(pop, seeds)
        assert len(puts) == 1  # once for the generation, not once per call
        np.testing.assert_array_equal(got.returns, serial_results(tree, pop, seeds).returns)


def test_an_episode_that_keeps_killing_actors_is_reported_and_the_evaluator_goes_on(population):
    tree = treevo.Tree(4, 2, seed=7)
    pop = population(tree, 1, seed=7)  # one individual: its episode on KILLING_SEED is the only killer
    killing = RayEvaluator(EpisodeSettings(failing_env.ENV_ID, 200), workers=2)
    try:
        killing.set_tree(tree)
        with pytest.raises(EvaluationError, match=rf"individual 0 on seed {KILLING_SEED} took down 3 actors"):
            killing.evaluate(pop, [KILLING_SEED, 11])
        assert killing.restarts == 3
        np.testing.assert_array_equal(killing.evaluate(pop, [11]).returns, serial_results(tree, pop, [11]).returns)
    finally:
        killing.close()


def test_actors_that_cannot_make_their_env_are_reported_not_replaced_forever(population):
    tree = treevo.Tree(4, 2, seed=8)
    broken = RayEvaluator(EpisodeSettings("failing_env:NoSuchEnv-v1", 200), workers=2)
    try:
        broken.set_tree(tree)
        with pytest.raises(EvaluationError, match=r"(?s)took down 3 actors.*NoSuchEnv"):
            broken.evaluate(population(tree, 4, seed=8), [11, 12])
        # The two episodes the fresh actors run first: 2 deaths each, then a 3rd.
        assert broken.restarts <= 2 * (3 - 1) + 1
    finally:
        broken.close()


@given(total=st.integers(1, 500), actors=st.integers(1, 16), smallest=st.integers(1, 100))
def test_chunks_cover_the_generation_and_shrink_toward_its_end(total, actors, smallest):
    fair_share = -(-total // actors)
    sizes, remaining = [], total
    while remaining:
        sizes.append(chunk_size(remaining, 2 * actors, fair_share, smallest))
        remaining -= sizes[-1]
    assert sum(sizes) == total
    assert sizes == sorted(sizes, reverse=True)
    assert all(1 <= size <= fair_share for size in sizes)
    assert all(size >= min(smallest, fair_share) for size in sizes[:-1])  # only the last may be shorter
    if smallest >= fair_share:  # episodes too short for more calls: one per actor at most
        assert len(sizes) <= actors


@given(episode_ms=st.floats(0.01, 10_000), episodes=st.integers(1, 1000), actors=st.integers(1, 64))
def test_short_episodes_make_long_chunks(episode_ms, episodes, actors):
    smallest = min_chunk(episode_ms / 1e3, episodes, actors)
    assert smallest >= 1
    assert smallest <= min_chunk(episode_ms / 2e3, episodes, actors)  # halve the episode: no shorter chunk
    assert min_chunk(0.0, episodes, actors) == 1  # nothing measured yet


def test_bipedal_walker_fitness_does_not_depend_on_an_actors_history(population):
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
        np.testing.assert_array_equal(backwards.returns[::-1], expected.returns)
        ray_evaluator.set_tree(tree)
        got = ray_evaluator.evaluate(pop, seeds)
        np.testing.assert_array_equal(got.returns, expected.returns)
        np.testing.assert_array_equal(got.lengths, expected.lengths)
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
