"""The command line end to end: train, eval, plot, show; errors exit non-zero with a message."""

import json
import subprocess
import sys

import failing_env
import pytest

from treevo.cli import main
from treevo.envs import generation_seeds


def run(*args):
    return subprocess.run([sys.executable, "-m", "treevo", *args], capture_output=True, text=True, timeout=600)


@pytest.fixture(scope="module")
def trained(tmp_path_factory):
    out = tmp_path_factory.mktemp("run")
    result = run("train", "configs/cartpole.toml", "--out", str(out), "--quiet", "--set", "budget.generations=6",
                 "--set", "budget.target=none", "--set", "growth.stagnation_factor=0.1",
                 "--set", "evaluation.backend=serial")
    assert result.returncode == 0, result.stderr
    assert "stopped on generations after 6 generations" in result.stdout
    return out


def test_eval_reports_mean_std_and_share(trained):
    result = run("eval", str(trained / "policies/best.json"), "--episodes", "5", "--json")
    assert result.returncode == 0, result.stderr
    report = json.loads(result.stdout)
    assert report["episodes"] == 5 and report["env_id"] == "CartPole-v1" and report["threshold"] == 475.0
    assert report["min"] <= report["mean"] <= report["max"] and 0 <= report["share_above_threshold"] <= 1
    text = run("eval", str(trained / "policies/best.json"), "--episodes", "3").stdout
    assert "CartPole-v1: 3 episodes, return" in text and "% of episodes >= 475" in text


def test_plot_writes_the_figures(trained):
    result = run("plot", str(trained))
    assert result.returncode == 0, result.stderr
    for name in ("score.png", "population_means.png", "tree_size.png"):
        path = trained / "plots" / name
        assert path.stat().st_size > 5000 and path.read_bytes()[:4] == b"\x89PNG"


def test_show_prints_rules_and_dot(trained):
    rules = run("show", str(trained / "policies/best.json"))
    assert rules.returncode == 0 and "CartPole-v1" in rules.stdout
    assert "if " in rules.stdout and "pole_angle" in rules.stdout and "logistic(" in rules.stdout
    dot = run("show", str(trained / "policies/best.json"), "--dot")
    assert dot.stdout.startswith("digraph tree {")


def test_gif(trained, tmp_path):
    gif = tmp_path / "episode.gif"
    result = run("eval", str(trained / "policies/best.json"), "--episodes", "1", "--gif", str(gif))
    assert result.returncode == 0, result.stderr
    assert gif.read_bytes()[:3] == b"GIF"


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["train", "configs/missing.toml"], "missing.toml"),
        (["train", "configs/cartpole.toml", "--set", "optimizer.popsize=1"], "optimizer.popsize: expected an integer >= 2, got 1"),
        (["train", "configs/cartpole.toml", "--set", "optimizer.speed=3"], "optimizer.speed"),
        (["train", "--resume", "/nonexistent/run"], "not a run folder"),
        (["eval", "/nonexistent/policy.json"], "cannot read the policy file"),
        (["plot", "/nonexistent/run"], "no metrics.jsonl rows"),
    ],
)
def test_errors_exit_non_zero_and_name_the_problem(args, message, capsys):
    assert main(args) == 2
    err = capsys.readouterr().err
    assert message in err and err.startswith(f"treevo {args[0]}: error: ")


def test_unknown_env_is_a_clear_error(tmp_path, capsys):
    assert main(["train", "configs/cartpole.toml", "--out", str(tmp_path), "--set", "env.id=NoSuchEnv-v0",
                 "--set", "evaluation.backend=serial"]) == 2
    assert "cannot make environment 'NoSuchEnv-v0'" in capsys.readouterr().err


def test_an_episode_that_raises_stops_training_with_its_traceback(tmp_path, monkeypatch, capsys):
    monkeypatch.setenv(failing_env.RAISE_SEED, str(generation_seeds(0, 0, 2)[1]))  # configs/cartpole.toml's seed 0
    assert main(["train", "configs/cartpole.toml", "--out", str(tmp_path / "run"), "--quiet",
                 "--set", f"env.id={failing_env.ENV_ID}", "--set", "evaluation.backend=process",
                 "--set", "evaluation.workers=2"]) == 1
    err = capsys.readouterr().err
    assert err.startswith("treevo train: error: failing_env:FailingCartPole-v1: the episode of individual ")
    assert f"on seed {generation_seeds(0, 0, 2)[1]} raised:" in err and "is cursed" in err
