"""An env that returns a NaN or infinite observation stops training with an
episode error naming the env and the seed; Policy.act refuses such an observation."""

from __future__ import annotations

import gymnasium as gym
import nan_env
import numpy as np
import pytest

import treevo
from treevo.cli import main
from treevo.evaluation import ProcessEvaluator, SerialEvaluator
from treevo.runner import EpisodeSettings, EvaluationError


def cartpole_policy() -> treevo.Policy:
    return treevo.Policy(treevo.Tree(4, 2, leaf="perceptron", seed=0), gym.spaces.Discrete(2))


@pytest.mark.parametrize(("value", "word"), [(np.nan, "nan"), (np.inf, "inf"), (-np.inf, "-inf")])
@pytest.mark.parametrize("dtype", [np.float32, np.float64, None])
def test_policy_act_refuses_a_non_finite_observation(value, word, dtype):
    policy = cartpole_policy()
    obs = [0.1, 0.0, value, 0.0]
    obs = obs if dtype is None else np.array(obs, dtype=dtype)
    with pytest.raises(ValueError, match=rf"^observation\[2\] is {word}: a policy acts on finite observations only$"):
        policy.act(obs)
    with pytest.raises(ValueError, match=rf"observation\[2\] is {word}"):
        policy.actor()(obs)
    assert policy.act(np.zeros(4, dtype=np.float32)) in (0, 1)  # the policy is unharmed


def nan_case():
    tree = treevo.Tree(4, 2, leaf="perceptron", seed=0)
    population = np.random.default_rng(0).uniform(-1, 1, (3, tree.num_weights))
    return tree, population, [101, 102]


MESSAGE = (rf"^{nan_env.ENV_ID}: the episode of individual 0 on seed 101 raised:\n(?s:.*)"
           rf"ValueError: observation\[2\] is nan: a policy acts on finite observations only \(after step "
           rf"{nan_env.BAD_STEP}\)")


def test_the_serial_backend_names_the_env_and_the_seed():
    tree, population, seeds = nan_case()
    evaluator = SerialEvaluator(EpisodeSettings(nan_env.ENV_ID, 200))
    evaluator.set_tree(tree)
    with pytest.raises(EvaluationError, match=MESSAGE):
        evaluator.evaluate(population, seeds)
    evaluator.close()


def test_the_process_backend_names_the_env_and_the_seed():
    tree, population, seeds = nan_case()
    pool = ProcessEvaluator(EpisodeSettings(nan_env.ENV_ID, 200), workers=2)
    try:
        pool.set_tree(tree)
        # Whichever worker meets a NaN first reports it: every episode has one.
        with pytest.raises(EvaluationError, match=MESSAGE.replace("individual 0 on seed 101", r"individual \d on seed 10\d")):
            pool.evaluate(population, seeds)
    finally:
        pool.close()


def test_training_stops_with_the_episode_error_and_status_1(tmp_path, capsys):
    assert main(["train", "configs/cartpole.toml", "--out", str(tmp_path / "run"), "--quiet",
                 "--set", f"env.id={nan_env.ENV_ID}", "--set", "evaluation.backend=serial"]) == 1
    err = capsys.readouterr().err
    assert err.startswith(f"treevo train: error: {nan_env.ENV_ID}: the episode of individual 0 on seed ")
    assert "observation[2] is nan" in err
