"""Starting a search afresh (search.py): its start point and seed, IPOP's population, how many
restarts a run gets, the search kept when one ends, and a Trainer's restart on native CartPole."""

import gymnasium as gym
import numpy as np
import pytest

import treevo
from treevo.config import load_config
from treevo.evaluation import make_evaluator
from treevo.runner import EpisodeSettings
from treevo.envs import env_shape
from treevo.search import Candidate, keeps, may_restart, new_search
from treevo.train import Stagnation, Trainer

# One leaf that never grows, on the native CartPole (fast); no target, so nothing confirms.
SMALL = ["env.id=treevo/CartPole-v1", "growth.strategy=none", "optimizer.popsize=6", "optimizer.restarts=3",
         "budget.target=none", "env.max_steps=200", "evaluation.backend=serial"]


def config(*overrides):
    return load_config("configs/cartpole.toml", [*SMALL, *overrides])


def search(run, restart):
    """new_search's tree, space and optimiser for `run` at `restart` (no episodes played without tree.init)."""
    evaluator = make_evaluator("serial", EpisodeSettings(run.env.id, run.env.max_steps))
    try:
        *started, steps = new_search(run, evaluator, env_shape(run.env.id), restart)
    finally:
        evaluator.close()
    assert steps == 0
    return started


@pytest.mark.parametrize("kind, popsizes", [("cma", [6, 9, 14, 21]), ("ars", [6, 10, 14, 22])])
def test_each_restart_multiplies_the_population_ars_keeping_it_even(kind, popsizes):
    run = config(f"optimizer.kind={kind}", "optimizer.restart_popsize=1.5")
    assert [search(run, k)[2].popsize for k in range(4)] == popsizes


START = ["optimizer.x0_range=[-0.5, 0.5]"]


def test_the_start_draws_x0_from_the_seed_and_each_restart_from_a_stream_of_its_own():
    run = config(*START)
    tree, _, first = search(run, 0)
    np.testing.assert_array_equal(first.mean, np.random.default_rng([0, 0]).uniform(-0.5, 0.5, tree.num_weights))
    starts = [first.mean] + [search(run, k)[2].mean for k in (1, 2)] + [search(config("seed=1", *START), 1)[2].mean]
    assert all(not np.allclose(a, b) for i, a in enumerate(starts) for b in starts[i + 1:])
    np.testing.assert_array_equal(search(run, 2)[2].mean, starts[2])  # the same restart, the same start
    assert all(np.all(np.abs(x0) <= 0.5) for x0 in starts)


def test_a_run_restarts_at_most_optimizer_restarts_times():
    run = config("optimizer.restarts=2")
    assert [may_restart(k, run) for k in range(4)] == [True, True, False, False]
    assert not may_restart(0, config("optimizer.restarts=0"))


def test_an_ended_search_is_kept_only_if_it_scored_more_than_the_one_kept_before():
    kept = Candidate(150.0, {"kept": True}, [1])
    assert keeps(None, Candidate(-1e9))
    assert keeps(kept, Candidate(150.5)) and not keeps(kept, Candidate(150.0)) and not keeps(kept, Candidate(10.0))


def test_with_a_start_policy_every_restart_starts_at_it(tmp_path):
    tree = treevo.Tree(4, 2, seed=0)
    tree.add_node(0)
    path = tmp_path / "start.json"
    treevo.Policy(tree, gym.spaces.Discrete(2), env_id="treevo/CartPole-v1").save(path)
    run = config(f"tree.init={path}", "optimizer.restart_popsize=2")
    for restart in (0, 1, 3):
        _, _, optimizer = search(run, restart)
        np.testing.assert_array_equal(optimizer.mean, tree.get_weights())
        assert optimizer.popsize == 6 * 2**restart


def test_a_restart_starts_a_new_search_under_a_new_normaliser_and_keeps_the_run_s_best(tmp_path):
    trainer = Trainer(config("optimizer.normalize_observations=true"), tmp_path)
    try:
        for _ in range(3):
            trainer._generation(0.0)
        s = trainer.state
        s.stagnation.since_improvement = 5
        first, observed, overall = s.optimizer.mean.copy(), s.space.sums.copy(), s.overall
        assert observed[0] > 0 and s.best.score > -np.inf
        trainer._restart()
        assert s.restarts == 1 and s.best == Candidate() and s.stagnation == Stagnation()
        assert s.optimizer.popsize == 12 and s.optimizer.dim == first.size
        assert not np.any(s.space.sums)  # the new search's normaliser has seen nothing yet
        assert not np.allclose(s.optimizer.mean, first)  # a new start, not where the first search was
        assert s.overall is overall  # the run's best (best.json) stays the one to beat
        assert np.array_equal(trainer.tree.get_weights(), s.space.to_tree(trainer.tree, s.optimizer.mean[None])[0])
        trainer._generation(0.0)
        assert s.space.sums[0] > 0 and s.evaluations == 3 * 6 + 12
    finally:
        trainer.evaluator.close()
