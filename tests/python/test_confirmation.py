"""Staged confirmation (confirmation.py) against a fake evaluator whose returns are set per
candidate and seed: who plays which episodes, who wins, and when a confirmation plays at all."""

import numpy as np
import pytest

from treevo import confirmation
from treevo.config import load_config
from treevo.runner import Episodes

TARGET = 200.0
SEEDS = list(range(100, 109))  # three stages of 3


class FakeEvaluator:
    """A candidate's weights are its returns on SEEDS, one per seed; every call is recorded."""

    def __init__(self):
        self.calls = []

    def evaluate(self, rows, seeds):
        self.calls.append((rows.copy(), list(seeds)))
        raw = np.array([[row[SEEDS.index(s)] for s in seeds] for row in rows])
        return Episodes(raw, np.full(raw.shape, 7), raw)  # 7 steps an episode


def returns(*stages):
    """A candidate that returns stage k's value on each of stage k's three seeds."""
    return np.repeat(np.array(stages, dtype=float), 3)


def play(candidates, stage=3):
    evaluator = FakeEvaluator()
    return (*confirmation.play(evaluator, candidates, SEEDS, TARGET, stage), evaluator.calls)


def test_a_candidate_below_the_target_at_the_first_stage_drops_out_after_its_first_episodes():
    winner, steps, note, calls = play({"best": returns(150, 300, 300), "mean": returns(250, 250, 250)})
    assert [(len(rows), seeds) for rows, seeds in calls] == [(2, SEEDS[:3]), (1, SEEDS[3:6]), (1, SEEDS[6:])]
    np.testing.assert_array_equal(calls[1][0], [returns(250, 250, 250)])  # only the mean plays on
    assert winner.score == 250.0 and winner.seeds == SEEDS and steps == 7 * (3 + 9)
    assert note == "best scored 150.0 on 3, mean scored 250.0 on 9 fresh episodes"


def test_a_pass_needs_the_target_at_every_stage_not_only_at_the_end():
    # 300 then 50: a mean of 175 after two stages, out, though 1000 at the third would pass overall.
    winner, steps, _, calls = play({"best": returns(300, 50, 1000)})
    assert len(calls) == 2 and winner.score == 175.0 and winner.seeds == SEEDS[:6] and steps == 7 * 6
    assert winner.score < TARGET


def test_the_candidate_that_stayed_in_longest_wins_even_with_a_lower_mean():
    winner, _, _, _ = play({"best": returns(199, 999, 999), "mean": returns(260, 0, 999)})
    assert winner.score == 130.0 and winner.seeds == SEEDS[:6]  # the mean, out after two stages; best after one


def test_of_two_that_play_every_episode_the_better_mean_wins_and_the_best_sample_on_a_tie():
    best, mean = returns(220, 220, 220), returns(240, 240, 240)
    assert play({"best": best, "mean": mean})[0].policy is mean
    tied = returns(240, 240, 240)
    winner = play({"best": tied, "mean": mean})[0]
    assert winner.policy is tied and winner.score == 240.0


def test_without_stages_everyone_plays_every_episode_in_one_call():
    winner, steps, _, calls = play({"best": returns(0, 0, 0), "mean": returns(100, 100, 100)}, stage=0)
    assert [(len(rows), seeds) for rows, seeds in calls] == [(2, SEEDS)]
    assert winner.score == 100.0 and steps == 7 * 18


def config(*overrides):
    return load_config("configs/cartpole.toml", [f"budget.target={TARGET}", "budget.confirm_episodes=3", *overrides])


@pytest.mark.parametrize("overrides, plays", [
    ([], True),
    (["optimizer.kind=rwg"], False),  # its "mean" is its best guess
    (["budget.target=none"], False),
    (["budget.confirm_episodes=0"], False),
    (["budget.confirm_mean=false"], False),
])
def test_the_optimisers_mean_plays_only_with_a_target_a_confirmation_and_a_mean(overrides, plays):
    run = config(*overrides)
    assert confirmation.plays_mean(run, run.optimizer.kind) == plays


def test_a_confirmation_is_due_when_the_best_or_the_mean_reaches_the_target_or_the_run_stops_short():
    run, below = config(), TARGET - 1
    assert not confirmation.due(run, below, below, final=False)
    assert confirmation.due(run, TARGET, below, final=False) and confirmation.due(run, below, TARGET, final=False)
    assert confirmation.due(run, below, -np.inf, final=True)
    only_mean = config("budget.confirm_best=false")
    assert not confirmation.due(only_mean, TARGET, below, final=False)  # the best sample does not trigger it
    assert confirmation.due(only_mean, below, TARGET, final=False)
    assert not confirmation.due(config("budget.target=none"), 1e9, 1e9, final=True)


def test_the_mean_s_moving_average_starts_at_the_first_mean_and_decays():
    first, second = np.array([1.0, 2.0]), np.array([3.0, 6.0])
    average = confirmation.moving_average(None, first, 0.75)
    np.testing.assert_array_equal(average, first)
    np.testing.assert_array_equal(confirmation.moving_average(average, second, 0.75), [1.5, 3.0])
    assert confirmation.moving_average(None, second, 0.0) is None  # decay 0: the latest mean plays
    assert confirmation.moving_average(average, second, 0.0) is average
