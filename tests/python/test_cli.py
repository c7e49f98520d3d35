"""The command line end to end: train, eval, plot, show; errors exit non-zero with a message."""

import json
import subprocess
import sys

import failing_env
import pytest

from treevo.cli import main
from treevo.seeds import generation_seeds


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
    for name in ("score.png", "population_means.png", "tree_size.png", "tree.png"):
        path = trained / "plots" / name
        assert path.stat().st_size > 5000 and path.read_bytes()[:4] == b"\x89PNG"


@pytest.mark.parametrize(("row", "missing"), [('{"generation": 0}', "generation_best"), ("[1]", "a JSON object")])
def test_plot_of_a_row_missing_a_key_names_the_file_line_and_key(trained, tmp_path, capsys, row, missing):
    lines = (trained / "metrics.jsonl").read_text().splitlines()
    (tmp_path / "metrics.jsonl").write_text("\n".join([lines[0], row, *lines[2:]]) + "\n")
    assert main(["plot", str(tmp_path)]) == 2
    err = capsys.readouterr().err
    assert err.startswith(f"treevo plot: error: {tmp_path / 'metrics.jsonl'}: line 2: expected a row with generation, ")
    assert err.endswith(f", got no {missing}\n") and err.count("\n") == 1


def test_show_prints_rules_and_dot(trained):
    rules = run("show", str(trained / "policies/best.json"))
    assert rules.returncode == 0 and "CartPole-v1" in rules.stdout
    assert "if " in rules.stdout and "pole_angle" in rules.stdout and "logistic(" in rules.stdout
    dot = run("show", str(trained / "policies/best.json"), "--dot")
    assert dot.stdout.startswith("digraph tree {") and "pole_angle" in dot.stdout
    assert "% of steps" in dot.stdout  # the saved best carries its activation profile


def test_show_into_a_closed_pipe_exits_quietly(trained):
    # `treevo show ... | head -1`: the reader is gone (closed here before the command starts to print)
    show = subprocess.Popen([sys.executable, "-m", "treevo", "show", str(trained / "policies/best.json")],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    show.stdout.close()
    assert show.wait(timeout=60) == 141 and show.stderr.read() == ""  # 128 + SIGPIPE, as a Unix tool's


def test_show_counts_the_nonzero_weights_and_input_terms(trained):
    import numpy as np

    import treevo

    tree = treevo.Policy.load(trained / "policies/best.json").tree
    w = tree.get_weights()
    header = run("show", str(trained / "policies/best.json")).stdout.splitlines()[0]
    assert (f"{tree.num_weights} weights ({np.count_nonzero(w)} nonzero, "
            f"{np.count_nonzero(w[tree.input_terms()])} input terms)") in header


def test_show_prints_a_constant_leaf_as_the_action_it_chooses(tmp_path, capsys):
    import treevo

    tree = treevo.Tree.from_dict({"function": "axis", "inputs": 8, "outputs": 1, "feature": 3, "weights": [-0.5],
                                  "left": {"function": "constant", "inputs": 8, "outputs": 4, "weights": [0, 0, 1, 0]},
                                  "right": {"function": "constant", "inputs": 8, "outputs": 4,
                                            "weights": [0.2, 0.9, 0.9, 0]}})
    policy = treevo.Policy(tree, treevo.ActionSpace.discrete(4), "LunarLander-v3")
    path = tmp_path / "axis.json"
    policy.save(path)
    assert main(["show", str(path)]) == 0
    # Ties go to the first largest output, as the policy acts.
    assert capsys.readouterr().out.splitlines()[1:] == [
        "if vy >= -0.5:", "    return main_engine", "else:", "    return left_engine"]
    assert main(["show", str(path), "--raw-names"]) == 0
    assert capsys.readouterr().out.splitlines()[1:] == ["if x3 >= -0.5:", "    return action 2", "else:",
                                                        "    return action 1"]
    assert policy.act([0, 0, 0, -1, 0, 0, 0, 0]) == 1
    assert main(["show", str(path), "--dot"]) == 0
    assert 'label="main_engine"' in capsys.readouterr().out


def test_show_png_draws_the_tree(trained, tmp_path):
    out = tmp_path / "tree.png"
    result = run("show", str(trained / "policies/best.json"), "--png", str(out))
    assert result.returncode == 0, result.stderr
    assert out.read_bytes()[:4] == b"\x89PNG" and out.stat().st_size > 1000


def test_show_png_without_graphviz_says_what_to_install(trained, tmp_path, monkeypatch, capsys):
    monkeypatch.setenv("PATH", str(tmp_path))  # no dot here
    assert main(["show", str(trained / "policies/best.json"), "--png", str(tmp_path / "t.png")]) == 2
    assert "needs Graphviz's `dot` on PATH (Debian: apt-get install graphviz)" in capsys.readouterr().err
    assert not (tmp_path / "t.png").exists()


def test_gif(trained, tmp_path):
    gif = tmp_path / "episode.gif"
    result = run("eval", str(trained / "policies/best.json"), "--episodes", "1", "--gif", str(gif))
    assert result.returncode == 0, result.stderr
    assert gif.read_bytes()[:3] == b"GIF"


def test_gif_steps_records_only_the_episodes_first_steps(trained, tmp_path, capsys):
    from PIL import Image

    from treevo.held_out import GIF_FRAME_EVERY

    whole, first = tmp_path / "whole.gif", tmp_path / "first.gif"
    policy = str(trained / "policies/best.json")
    assert main(["eval", policy, "--episodes", "1", "--gif", str(whole)]) == 0
    assert main(["eval", policy, "--episodes", "1", "--gif", str(first), "--gif-steps", "6"]) == 0
    frames = Image.open(first).n_frames
    assert frames == -(-6 // GIF_FRAME_EVERY) < Image.open(whole).n_frames  # steps 0-5, one frame each EVERY
    assert main(["eval", policy, "--episodes", "1", "--gif", str(tmp_path / "none.gif"), "--gif-steps", "0"]) == 2
    assert "--gif-steps: expected a positive number of steps, got 0" in capsys.readouterr().err
    assert not (tmp_path / "none.gif").exists()
    assert main(["eval", policy, "--episodes", "1", "--gif-steps", "6"]) == 2  # no GIF to limit
    assert "--gif-steps: records a GIF's steps; give --gif FILE too" in capsys.readouterr().err


@pytest.mark.parametrize("where", ["folder", "a/folder", "/proc/no/such.gif"])
def test_gif_to_an_unwritable_path_is_refused_before_the_episodes(trained, tmp_path, monkeypatch, capsys, where):
    from treevo import held_out

    monkeypatch.chdir(tmp_path)
    (tmp_path / "a").mkdir()
    (tmp_path / where).mkdir(exist_ok=True) if where != "/proc/no/such.gif" else None  # an existing folder
    monkeypatch.setattr(held_out, "evaluate", lambda *a, **k: pytest.fail("episodes played first"))
    assert main(["eval", str(trained / "policies/best.json"), "--episodes", "1", "--gif", where]) == 2
    err = capsys.readouterr().err
    assert err.startswith("treevo eval: error: [Errno ") and f"] {where}: cannot write: " in err
    assert sorted(p.name for p in tmp_path.rglob("*")) == sorted({"a", where.split("/")[-1]} - {"such.gif"})


def test_gif_that_fails_after_the_episodes_still_prints_the_score(trained, tmp_path, monkeypatch, capsys):
    from treevo import atomic

    monkeypatch.chdir(tmp_path)
    monkeypatch.setattr(atomic.os, "fsync", lambda fd: (_ for _ in ()).throw(OSError(28, "No space left on device")))
    assert main(["eval", str(trained / "policies/best.json"), "--episodes", "1", "--gif", "x.gif"]) == 2
    out, err = capsys.readouterr()
    assert "CartPole-v1: 1 episodes, return" in out and "] x.gif: cannot write: No space left on device" in err
    assert list(tmp_path.iterdir()) == []  # no temporary GIF left


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["train", "configs/missing.toml"], "missing.toml"),
        (["train", "configs/cartpole.toml", "--set", "optimizer.popsize=1"], "optimizer.popsize: expected an integer from 2 to 100000, got 1"),
        (["train", "configs/cartpole.toml", "--out", "/nonexistent/run", "--set", "optimizer.popsize=1000000000"],
         "optimizer.popsize: expected an integer from 2 to 100000, got 1000000000"),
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


@pytest.mark.parametrize("env_id", ["NoSuchEnv-v0", "phys2d/CartPole-v1", "no_such_module:Env-v0"])
def test_unknown_env_is_a_clear_error(tmp_path, capsys, env_id):
    # phys2d is registered but needs jax, not installed: an ImportError, once a traceback
    assert main(["train", "configs/cartpole.toml", "--out", str(tmp_path), "--quiet", "--set", f"env.id={env_id}",
                 "--set", "evaluation.backend=serial"]) == 2
    err = capsys.readouterr().err
    assert err.startswith(f"treevo train: error: cannot make environment '{env_id}': ") and err.count("\n") == 1


def test_an_episode_that_raises_stops_training_with_its_traceback(tmp_path, monkeypatch, capsys):
    monkeypatch.setenv(failing_env.RAISE_SEED, str(generation_seeds(0, 0, 2)[1]))  # configs/cartpole.toml's seed 0
    assert main(["train", "configs/cartpole.toml", "--out", str(tmp_path / "run"), "--quiet",
                 "--set", f"env.id={failing_env.ENV_ID}", "--set", "evaluation.backend=process",
                 "--set", "evaluation.workers=2"]) == 1
    err = capsys.readouterr().err
    assert err.startswith("treevo train: error: failing_env:FailingCartPole-v1: the episode of individual ")
    assert f"on seed {generation_seeds(0, 0, 2)[1]} raised:" in err and "is cursed" in err


# -- --out at an existing run: refused, or replaced with --overwrite ---------------------------

def train_args(out, *extra):
    return ["train", "configs/cartpole.toml", "--out", str(out), "--quiet", "--set", "budget.generations=2",
            "--set", "budget.target=none", "--set", "evaluation.backend=serial", *extra]


@pytest.mark.parametrize("run_file", ["config.toml", "metrics.jsonl", "checkpoint.pkl"])
def test_out_at_a_folder_holding_a_run_is_refused_and_left_alone(tmp_path, capsys, run_file):
    out = tmp_path / "R1"
    out.mkdir()
    (out / run_file).write_text("earlier run\n")
    assert main(train_args(out)) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and err.startswith(f"treevo train: error: {out}: --out expected a new or empty ")
    assert f"({run_file})" in err and "--overwrite" in err
    # only a checkpoint can be resumed: a run killed before its first one is not told to --resume
    assert (f"--resume {out}" in err) == (run_file == "checkpoint.pkl")
    assert ("stopped before its first checkpoint, so there is nothing to resume" in err) == (run_file != "checkpoint.pkl")
    assert sorted(p.name for p in out.iterdir()) == [run_file]  # nothing written, nothing removed
    assert (out / run_file).read_text() == "earlier run\n"


def test_training_twice_into_one_folder_needs_overwrite_and_then_starts_afresh(tmp_path, capsys):
    out = tmp_path / "R1"
    assert main(train_args(out)) == 0
    first = (out / "metrics.jsonl").read_text().splitlines()
    (out / "policies" / "nodes-99.json").write_text("{}")  # as a larger tree of the first run would leave
    (out / "notes.txt").write_text("mine")  # not a run file: kept
    assert main(train_args(out)) == 2  # the default: refused, the run untouched
    assert (out / "metrics.jsonl").read_text().splitlines() == first
    assert main(train_args(out, "--overwrite")) == 0
    rows = [json.loads(line) for line in (out / "metrics.jsonl").read_text().splitlines()]
    assert [r["generation"] for r in rows] == [0, 1]  # each generation once, not appended to the first run's
    assert not (out / "policies" / "nodes-99.json").exists() and (out / "policies" / "best.json").is_file()
    assert (out / "notes.txt").read_text() == "mine"


def test_out_at_an_empty_or_unrelated_folder_is_fine(tmp_path):
    out = tmp_path / "R1"
    out.mkdir()
    (out / "README").write_text("x")
    assert main(train_args(out)) == 0 and (out / "metrics.jsonl").is_file()


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["train", "configs/cartpole.toml", "--overwrite"], "--overwrite: expected with --out DIR"),
        (["train", "--resume", "runs/x", "--overwrite"], "--overwrite: expected with --out DIR"),
    ],
)
def test_overwrite_without_out_is_an_error(args, message, capsys):
    assert main(args) == 2
    assert message in capsys.readouterr().err


# -- treevo eval's numbers, checked up front --------------------------------------------------

@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["--episodes", "0"], "--episodes: expected an integer in [1, 2147483647], got 0"),
        (["--episodes", "-3"], "--episodes: expected an integer in [1, 2147483647], got -3"),
        (["--seed", "-5"], "--seed: expected an integer in [0, 18446744071562067867] (for 100 episodes), got -5"),
        (["--seed", str(2**64)], f"--seed: expected an integer in [0, 18446744071562067867] (for 100 episodes), "
                                 f"got {2**64}"),
        (["--seed", str(2**64 - 2**31 - 100)], "(for 100 episodes), got 18446744071562067868"),  # one too many
    ],
)
def test_eval_rejects_episode_counts_and_seeds_out_of_range(args, message, capsys):
    # Checked before the policy is read: the file need not exist.
    assert main(["eval", "missing.json", *args]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and err.startswith("treevo eval: error: ") and message in err


def test_eval_accepts_the_largest_seed(trained):
    largest = 2**64 - 1 - 2**31 - 2
    result = run("eval", str(trained / "policies/best.json"), "--episodes", "2", "--seed", str(largest), "--json")
    assert result.returncode == 0, result.stderr


def test_a_run_that_fails_before_writing_anything_leaves_no_folder(tmp_path, capsys):
    out = tmp_path / "run"
    assert main(["train", "configs/cartpole.toml", "--out", str(out), "--set", "env.id=CarRacing-v3"]) == 2
    assert "a tree reads a flat vector observation" in capsys.readouterr().err
    assert not out.exists()


@pytest.mark.parametrize("content", [b"", b"\x80\x04\x95"])  # empty; a pickle cut short
def test_a_damaged_checkpoint_is_a_one_line_error(tmp_path, capsys, content):
    assert main(["train", "configs/cartpole.toml", "--out", str(tmp_path), "--quiet",
                 "--set", "budget.generations=1", "--set", "evaluation.backend=serial"]) == 0
    (tmp_path / "checkpoint.pkl").write_bytes(content)
    assert main(["train", "--resume", str(tmp_path), "--quiet"]) == 2
    err = capsys.readouterr().err
    assert "checkpoint.pkl: not a readable checkpoint" in err and len(err.strip().splitlines()) == 1


@pytest.mark.parametrize("command", ["eval", "simplify", "prune", "refine", "distill"])
@pytest.mark.parametrize("env_id", ["treevo/Acrobot-v1", "Acrobot-v1"])
def test_a_policy_on_an_env_it_does_not_fit_names_the_file_and_exits_2(trained, tmp_path, capsys, command, env_id):
    policy = str(trained / "policies" / "best.json")
    extra = ["--leaves", "2"] if command == "distill" else [] if command == "eval" else ["--out", str(tmp_path / "o")]
    assert main([command, policy, "--env", env_id, *extra]) == 2  # native ids once exited 1
    err = capsys.readouterr().err
    assert err == (f"treevo {command}: error: {policy}: the {'teacher' if command == 'distill' else 'policy'}'s "
                   f"tree takes 4 inputs and gives 2 outputs, {env_id} needs 6 and 3\n")
    assert not (tmp_path / "o").exists()


def test_a_write_that_fails_names_the_file(tmp_path, monkeypatch):
    from treevo import atomic

    def full_disk(fd):
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(atomic.os, "fsync", full_disk)
    with pytest.raises(OSError, match=r"policy.json: cannot write: No space left on device"):
        atomic.atomic_write_text(tmp_path / "policy.json", "{}")
    assert list(tmp_path.iterdir()) == []  # no temporary file left behind
