"""benchmarks/vs_nn.py: its table, its argument errors, the tree side end to end, and (with the baselines
extra: stable-baselines3, sb3-contrib, torch) a network smoke run. Its numbers are not checked."""

import importlib.util
import json
import os
import signal
import subprocess
import sys
from pathlib import Path

import pytest

from treevo.config import load_config

ROOT = Path(__file__).resolve().parents[2]
SCRIPT = ROOT / "benchmarks" / "vs_nn.py"
spec = importlib.util.spec_from_file_location("vs_nn", SCRIPT)
vs_nn = importlib.util.module_from_spec(spec)
spec.loader.exec_module(vs_nn)

HAS_SB3 = all(importlib.util.find_spec(m) for m in ("stable_baselines3", "sb3_contrib", "torch"))


def row(method, seed, mean, reached, params=4):
    return {"task": "pendulum", "env_id": "Pendulum-v1", "method": method, "seed": seed, "episodes": 100,
            "mean": mean, "std": 10.0, "min": mean - 30, "threshold": -160.0, "share_above": 0.5,
            "budget_steps": None, "env_steps": 1_000_000, "seconds": 12.34,
            "steps_to_threshold": 500_000 if reached else None, "seconds_to_threshold": 6.0 if reached else None,
            "params": params, "trained_params": params, "us_python": 0.6, "us_native": 0.02}


def test_table_has_a_row_per_run_and_medians_per_method_with_unreached_thresholds_said():
    rows = [row("tree", 0, -150.0, True), row("tree", 1, -170.0, False), row("tree", 2, -155.0, True),
            row("TD3 (net)", 0, -145.0, True, params=244_402)]
    text = vs_nn.table(rows, "a note")
    assert "a note" in text
    assert "| Pendulum-v1 | tree | 1 | -170.0 ± 10.0 | -200.0 | 50 % | not reached | not reached | 1,000,000 |" in text
    # medians: held-out over all three seeds, steps and seconds over the two that reached the threshold
    assert "| Pendulum-v1 | tree | 3 | -155.0 | 2/3 | 500,000 | 6.0 | 4 | 0.6 | 0.02 |" in text
    assert "| Pendulum-v1 | TD3 (net) | 1 | -145.0 | 1/1 | 500,000 | 6.0 | 244,402 |" in text


@pytest.mark.parametrize("argv, said", [(["--tasks", "humanoid"], "--tasks: unknown ['humanoid']"),
                                        (["--methods", "ppo"], "--methods: unknown ['ppo']"),
                                        (["--steps", "0"], "--steps: expected a positive number"),
                                        (["--episodes", "0"], "--episodes: expected at least 1"),
                                        (["--net-seconds", "0"], "--net-seconds: expected a positive number"),
                                        (["--net-seconds", "inf"], "--net-seconds: expected a positive number"),
                                        (["--net-seconds", "trees"], "--net-seconds: expected a positive number")])
def test_bad_arguments_are_refused_by_name(argv, said):
    with pytest.raises(SystemExit, match=said.replace("[", r"\[").replace("]", r"\]")):
        vs_nn.parse(argv)


def test_a_network_s_seconds_are_given_or_the_tree_s_and_key_its_row(tmp_path):
    tree = row("tree", 0, -150.0, True)  # 6.0 s to the threshold, 12.34 s in all
    assert vs_nn.net_seconds(vs_nn.parse(["--net-seconds", "90"]), [], "pendulum", 0, tmp_path) == 90.0
    assert vs_nn.net_seconds(vs_nn.parse([]), [tree], "pendulum", 0, tmp_path) is None
    trees = vs_nn.parse(["--net-seconds", "tree"])
    assert vs_nn.net_seconds(trees, [tree], "pendulum", 0, tmp_path) == 6.0
    assert vs_nn.net_seconds(trees, [row("tree", 0, -170.0, False)], "pendulum", 0, tmp_path) == 12.34
    with pytest.raises(SystemExit, match="no tree row for pendulum seed 1; run --methods tree net"):
        vs_nn.net_seconds(trees, [tree], "pendulum", 1, tmp_path)
    net = {**row("TD3 (net)", 0, -145.0, True), "budget_steps": 20_000}
    assert vs_nn.finished(net, "pendulum", "net", 0, vs_nn.parse([]), None)  # rows from before the key: no limit
    assert not vs_nn.finished(net, "pendulum", "net", 0, vs_nn.parse([]), 6.0)
    assert vs_nn.finished({**net, "budget_seconds": 6.0}, "pendulum", "net", 0, vs_nn.parse([]), 6.0)
    assert not vs_nn.finished(net, "pendulum", "net", 0, vs_nn.parse(["--steps", "300"]), None)
    assert not vs_nn.finished(net, "pendulum", "tree", 0, vs_nn.parse([]), None)


def test_every_task_has_a_config_and_a_zoo_entry_with_a_budget():
    assert set(vs_nn.TASKS) == set(vs_nn.ZOO)
    for task, (config, env_id, _) in vs_nn.TASKS.items():
        assert (ROOT / config).is_file(), config
        assert vs_nn.ZOO[task][1]["n_timesteps"] > 0


def test_a_mujoco_task_s_threshold_is_its_config_s_target():
    # ARS's thresholds: the tree trains to its config's target, and the network is held to the same one
    for task in ("swimmer", "hopper", "half_cheetah"):
        config, env_id, threshold = vs_nn.TASKS[task]
        assert load_config(ROOT / config).budget.target == threshold, task
        assert load_config(ROOT / config).env.id == f"treevo/{env_id}", task  # the native twin of the scored env


@pytest.mark.skipif(HAS_SB3, reason="the baselines extra is installed")
def test_the_network_side_without_the_extra_says_how_to_install_it(tmp_path):
    with pytest.raises(SystemExit, match=r"pip install \.\[baselines\]"):
        vs_nn.main(["--methods", "net", "--out", str(tmp_path / "t"), "--runs", str(tmp_path / "runs")])


def benchmark(tmp_path, treevo_eval, *argv):
    env = {**os.environ, **({"TREEVO_EVAL": str(treevo_eval)} if treevo_eval else {})}
    return subprocess.run([sys.executable, str(SCRIPT), "--tasks", "pendulum", "--seeds", "0", "--episodes", "3",
                           "--out", str(tmp_path / "t"), "--runs", str(tmp_path / "runs"), *argv],
                          capture_output=True, text=True, timeout=600, env=env, cwd=ROOT)


def run(tmp_path, treevo_eval, *argv):
    result = benchmark(tmp_path, treevo_eval, *argv)
    assert result.returncode == 0, result.stderr
    return json.loads((tmp_path / "t.json").read_text())


def test_the_tree_side_scores_a_run_and_does_not_run_a_finished_row_again(tmp_path, treevo_eval):
    if treevo_eval is None:
        pytest.skip("no treevo-eval built")
    rows = run(tmp_path, treevo_eval, "--methods", "tree", "--set", "budget.env_steps=4000")
    assert [(r["method"], r["seed"], r["episodes"]) for r in rows] == [("tree", 0, 3)]
    assert rows[0]["env_steps"] >= 4000 and rows[0]["params"] >= 3  # at least one linear leaf: 3 inputs + bias
    assert rows[0]["us_python"] > 0 and rows[0]["us_native"] > 0
    assert "| Pendulum-v1 | tree | 0 |" in (tmp_path / "t.md").read_text()
    assert run(tmp_path, treevo_eval, "--methods", "tree", "--set", "budget.env_steps=4000") == rows
    (tmp_path / "t.json").unlink()  # the row is gone, its finished run of 4,000 steps is not another config's
    refused = benchmark(tmp_path, treevo_eval, "--methods", "tree", "--set", "budget.env_steps=5000")
    assert refused.returncode != 0 and "holds a finished run of another config" in refused.stderr


def test_rows_another_run_writes_meanwhile_are_kept_and_replace_runs_a_row_again(tmp_path, monkeypatch):
    out, saved = tmp_path / "t", tmp_path / "t.json"
    theirs = {**row("TD3 (net)", 0, -145.0, True), "task": "hopper", "env_id": "Hopper-v5"}
    meanwhile = {**theirs, "seed": 1}  # what a network's run of hours on the same OUT writes while this one runs
    saved.write_text(json.dumps([theirs]))

    def tree_run(task, seed, overrides, episodes, runs):
        saved.write_text(json.dumps(json.loads(saved.read_text()) + [meanwhile]))
        return row("tree", seed, -150.0, True)

    monkeypatch.setattr(vs_nn, "run_tree", tree_run)
    vs_nn.main(["--methods", "tree", "--seeds", "0", "--out", str(out)])
    assert json.loads(saved.read_text()) == [theirs, meanwhile, row("tree", 0, -150.0, True)]
    assert "| Hopper-v5 | TD3 (net) | 1 |" in (tmp_path / "t.md").read_text()

    monkeypatch.setattr(vs_nn, "run_tree", lambda *a: row("tree", 0, -140.0, True))
    vs_nn.main(["--methods", "tree", "--seeds", "0", "--out", str(out)])  # done: not run again
    assert [r["mean"] for r in json.loads(saved.read_text()) if r["method"] == "tree"] == [-150.0]
    vs_nn.main(["--methods", "tree", "--seeds", "0", "--out", str(out), "--replace"])
    assert json.loads(saved.read_text()) == [theirs, meanwhile, row("tree", 0, -140.0, True)]


@pytest.mark.skipif(not HAS_SB3, reason="needs the baselines extra (pip install .[baselines])")
def test_the_network_side_trains_scores_and_times_a_smoke_run(tmp_path, treevo_eval):
    result = benchmark(tmp_path, treevo_eval, "--methods", "net", "--steps", "300")
    assert result.returncode == 0, result.stderr
    assert "Pendulum-v1 net seed 0: 200 env steps, check -" in result.stderr  # progress at every check (200 steps)
    (net,) = json.loads((tmp_path / "t.json").read_text())
    # TD3 trains once per episode (the zoo's train_freq), so it stops at the end of the episode past the budget
    assert net["method"] == "TD3 (net, 300 steps: reduced)" and net["budget_steps"] == 300 and 300 <= net["env_steps"] <= 500
    assert net["params"] == (3 * 400 + 400) + (400 * 300 + 300) + (300 * 1 + 1)  # the zoo's [400, 300] actor
    assert net["trained_params"] > net["params"]  # the twin critics train beside it
    assert net["us_python"] > net["us_native"] > 0


@pytest.mark.skipif(not HAS_SB3, reason="needs the baselines extra (pip install .[baselines])")
def test_the_network_can_train_for_the_tree_s_seconds_after_the_tree(tmp_path, treevo_eval):
    if treevo_eval is None:
        pytest.skip("no treevo-eval built")
    tree, net = run(tmp_path, treevo_eval, "--methods", "net", "tree", "--net-seconds", "tree",
                    "--set", "budget.env_steps=4000")
    assert tree["method"] == "tree" and net["method"] == "TD3 (net, the tree's seconds)"
    assert net["budget_seconds"] == (tree["seconds_to_threshold"] or tree["seconds"])
    # TD3 trains once per episode: it stops at the first step past the tree's seconds, far short of 20,000
    assert net["env_steps"] < net["budget_steps"] == 20_000 and net["seconds"] >= net["budget_seconds"]


@pytest.mark.skipif(not HAS_SB3, reason="needs the baselines extra (pip install .[baselines])")
def test_a_stopped_network_run_checkpoints_and_the_same_command_resumes_it(tmp_path, treevo_eval):
    command = [sys.executable, str(SCRIPT), "--tasks", "pendulum", "--seeds", "0", "--episodes", "2", "--methods",
               "net", "--steps", "3000", "--out", str(tmp_path / "t"), "--runs", str(tmp_path / "runs")]
    env = {**os.environ, **({"TREEVO_EVAL": str(treevo_eval)} if treevo_eval else {})}
    run = subprocess.Popen(command, stderr=subprocess.PIPE, text=True, env=env, cwd=ROOT)
    for line in run.stderr:  # the first check's progress line: it is training
        if "net seed 0: 200 env steps" in line:
            run.send_signal(signal.SIGTERM)
            break
    stderr = run.stderr.read()
    assert run.wait(timeout=600) == 128 + signal.SIGTERM, stderr
    assert "stopped by SIGTERM, pendulum net seed 0; the same command resumes it from its last checkpoint" in stderr
    folder = tmp_path / "runs" / "pendulum-net-seed0-3000"
    stopped = json.loads((folder / "progress.json").read_text())
    assert 200 <= stopped["num_timesteps"] < 3000 and not stopped["finished"] and not (tmp_path / "t.json").exists()
    assert stopped["algorithm"] == "TD3"  # what a resume checks it loads
    assert sorted(p.name for p in folder.iterdir()) == sorted(["progress.json", *stopped["files"].values()])

    result = subprocess.run(command, capture_output=True, text=True, timeout=600, env=env, cwd=ROOT)
    assert result.returncode == 0, result.stderr
    assert f"resuming {folder} at {stopped['num_timesteps']:,} env steps" in result.stderr
    (net,) = json.loads((tmp_path / "t.json").read_text())
    # on to the budget from where it stopped, to the end of the episode past it (TD3 trains once an episode):
    # before 3,000 + 200, where a resume that trained a whole budget again would end
    assert net["resumes"] == 1 and 3000 <= net["env_steps"] < 3000 + 200
    assert net["seconds"] > stopped["training_seconds"]  # the first session's seconds count
    done = json.loads((folder / "progress.json").read_text())
    assert done["finished"] and list(done["files"]) == ["model"]  # the buffer is gone with the run's end
    assert sorted(p.name for p in folder.iterdir()) == sorted(["progress.json", done["files"]["model"]])


class FakeModel:
    """What NetCheckpoint.save asks of a model: its step count, and a file for the model and its buffer."""

    def __init__(self, steps):
        self.num_timesteps = steps

    def save(self, path):
        Path(path).write_text(f"model {self.num_timesteps}")

    def save_replay_buffer(self, path):
        Path(path).write_text(f"buffer {self.num_timesteps}")


def test_a_checkpoint_keeps_only_its_own_files_even_after_a_save_cut_short(tmp_path):
    checkpoint = vs_nn.NetCheckpoint(tmp_path)
    checkpoint.save(FakeModel(100), {"checks": 1})
    # a later save cut after its renames, before progress.json: files that no progress.json names
    (tmp_path / "model-150.zip").write_text("cut")
    (tmp_path / "replay_buffer-150.pkl").write_text("cut")
    (tmp_path / "model-170.zip.part").write_text("cut")
    assert checkpoint.progress()["num_timesteps"] == 100  # the checkpoint before the cut is whole
    checkpoint.save(FakeModel(200), {"checks": 2})
    assert sorted(p.name for p in tmp_path.iterdir()) == ["model-200.zip", "progress.json", "replay_buffer-200.pkl"]
    assert checkpoint.progress()["files"] == {"model": "model-200.zip", "replay_buffer": "replay_buffer-200.pkl"}
    checkpoint.save(FakeModel(300), {"checks": 3, "finished": True}, buffer=False)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["model-300.zip", "progress.json"]


@pytest.mark.skipif(not HAS_SB3, reason="needs the baselines extra (pip install .[baselines])")
def test_a_network_run_folder_another_process_trains_in_is_refused_untouched(tmp_path):
    from treevo.rundir import RunDir
    folder = tmp_path / "pendulum-net-seed0-3000"
    folder.mkdir()
    (folder / "model-100.zip").write_text("the other run's")  # its save would delete ours, and ours its files
    with RunDir(folder).locked(), pytest.raises(ValueError, match="no other process is training in"):
        vs_nn.run_net("pendulum", 0, 3000, 2, runs=tmp_path)
    assert sorted(p.name for p in folder.iterdir()) == ["model-100.zip"]


@pytest.mark.skipif(not HAS_SB3, reason="needs the baselines extra (pip install .[baselines])")
def test_a_resumed_network_run_counts_the_seconds_of_the_sessions_before():
    progress = {"next_check": 400, "checks": 1, "reached": None, "training_seconds": 1000.0, "resumes": 0,
                "finished": False}
    callback = vs_nn.threshold_callback("pendulum", 0, 200, progress=progress)
    assert 1000.0 <= callback.training_seconds() < 1010.0 and callback.resumes == 1
    assert (callback.next_check, callback.checks) == (400, 1)
    read_back = vs_nn.threshold_callback("pendulum", 0, 200, progress={**progress, "finished": True})
    assert read_back.resumes == 0  # a finished run read back is not another resume


@pytest.mark.skipif(not HAS_SB3, reason="needs the baselines extra (pip install .[baselines])")
def test_a_checkpoint_of_another_algorithm_than_the_task_s_is_refused_by_name(tmp_path):
    folder = tmp_path / "pendulum-net-seed0-3000"
    vs_nn.NetCheckpoint(folder).save(FakeModel(100), {"algorithm": "SAC", "checks": 1})
    before = sorted(p.name for p in folder.iterdir())
    with pytest.raises(SystemExit, match=r"holds a SAC run, but the zoo's algorithm for pendulum is now TD3"):
        vs_nn.run_net("pendulum", 0, 3000, 2, runs=tmp_path)
    assert sorted(p.name for p in folder.iterdir()) == before  # nothing loaded, nothing deleted
