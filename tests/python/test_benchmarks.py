"""The benchmark scripts run end to end on tiny budgets (their numbers are not checked: timing
belongs in benchmarks/, not in tests)."""

import functools
import importlib.util
import json
import os
import re
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from treevo.config import load_config
from treevo.held_out import evaluate_policy
from treevo.policy import Policy
from treevo.rundir import RunDir, made_by

BENCHMARKS = Path(__file__).resolve().parents[2] / "benchmarks"


@functools.cache
def benchmark_module(name):
    """A benchmark script imported as a module, once (they are scripts, not a package)."""
    spec = importlib.util.spec_from_file_location(name, BENCHMARKS / f"{name}.py")
    module = sys.modules[name] = importlib.util.module_from_spec(spec)  # dataclasses look their module up
    spec.loader.exec_module(module)
    return module


def test_throughput_prints_every_ratio_for_every_case():
    cases = ("CartPole-v1", "CartPole-v1 late", "LunarLander-v3")
    result = subprocess.run(
        [sys.executable, str(BENCHMARKS / "throughput.py"), "--envs", *cases,
         "--popsize", "3", "--episodes", "1", "--repeats", "1", "--min-seconds", "0.01", "--cma-generations", "2"],
        capture_output=True, text=True, timeout=600)
    assert result.returncode == 0, result.stderr
    assert re.search(r"\|\s+b/a\s+c/a\s+d/a\s+a2/a\s+c/a2\n", result.stdout), result.stdout
    for case in cases:
        row = re.search(rf"^{re.escape(case)}\s+3x1\s+\d+ \|((?:\s+\d+){{6}}) \|((?:\s+[\d.]+){{5}})$", result.stdout,
                        re.M)
        assert row, f"no throughput row for {case}:\n{result.stdout}"
        assert all(float(x) > 0 for x in row.group(1).split() + row.group(2).split())
        assert re.search(rf"^{re.escape(case)}\s+\|\s+[\d.]+ \|\s+[\d.]+\s+[\d.]+% \|\s+[\d.]+\s+[\d.]+%$",
                         result.stdout, re.M)
    late = re.search(r"^CartPole-v1 late\s+3x1\s+(\d+) ", result.stdout, re.M)
    assert int(late.group(1)) >= 500, "the late population starts from weights that balance for 500 steps"
    assert re.search(r"^\s+15\s+351 \|", result.stdout, re.M), "the CMA-ES table reaches 15 nodes"


def test_cold_episode_prints_a_ratio_per_gap():
    result = subprocess.run([sys.executable, str(BENCHMARKS / "cold_episode.py"), "--repeats", "1", "--evict-mb", "1"],
                            capture_output=True, text=True, timeout=600)
    assert result.returncode == 0, result.stderr
    for gap in ("none", "spin", "sleep", "evict"):
        assert re.search(rf"^  after {gap}\s+\d+\.\d\d$", result.stdout, re.M), result.stdout


def test_compare_runs_every_variant_on_every_seed_and_reads_finished_runs_back(tmp_path):
    out = tmp_path / "cmp0.2"  # a dot in the name: OUT.md is cmp0.2.md, not cmp0.md
    command = [sys.executable, str(BENCHMARKS / "compare.py"), "--question", "warm-vs-reset",
               "--config", "configs/cartpole_swingup.toml", "--seeds", "0", "1", "--evaluations", "650",
               "--set", "growth.stagnation_factor=0.2", "--set", "budget.target=30", "--out", str(out)]
    root = BENCHMARKS.parent
    first = subprocess.run(command, capture_output=True, text=True, timeout=600, cwd=root)
    assert first.returncode == 0, first.stderr
    for variant in ("reset", "warm"):
        for seed in (0, 1):
            assert (out / "runs" / f"{variant}-seed{seed}" / "checkpoint.pkl").exists()
    assert re.search(r"^\| warm / reset \| [\d.]+ \[[\d.]+, [\d.]+\] \| 2 \| [\d.]+ \|$", first.stdout, re.M), first.stdout
    assert re.search(r"^\| reset \| growth.cma=reset \| \d/2 \|", first.stdout, re.M)
    # each run names the treevo that made it, and the table counts them: a re-run on other code is told apart
    made = {r["made_by"] for r in json.loads((tmp_path / "cmp0.2.json").read_text())["runs"]}
    assert made == {made_by(out / "runs" / "warm-seed0")} and None not in made
    assert f"Runs made by {made.pop()} (4 runs)." in first.stdout
    checkpoints = sorted(out.glob("runs/*/checkpoint.pkl"))
    written = [p.stat().st_mtime_ns for p in checkpoints]
    summary = (tmp_path / "cmp0.2.md").read_text()
    again = subprocess.run(command, capture_output=True, text=True, timeout=600, cwd=root)
    assert again.returncode == 0, again.stderr
    assert [p.stat().st_mtime_ns for p in checkpoints] == written  # read back, not run again
    undated = lambda text: [line for line in text.splitlines() if "seeds 0-1;" not in line]  # the dated line
    assert undated((tmp_path / "cmp0.2.md").read_text()) == undated(summary)
    other = subprocess.run([*command, "--set", "optimizer.sigma0=0.5"], capture_output=True, text=True, timeout=600,
                           cwd=root)
    assert other.returncode != 0 and "holds a finished run of another config" in other.stderr
    assert [p.stat().st_mtime_ns for p in checkpoints] == written


def test_compare_resumes_an_interrupted_run_to_the_result_of_one_never_stopped(tmp_path):
    def command(out):
        return [sys.executable, str(BENCHMARKS / "compare.py"), "--variant", "a", "--variant", "b", "optimizer.sigma0=0.5",
                "--config", "configs/cartpole_swingup.toml", "--seeds", "0", "--evaluations", "20000",
                "--set", "budget.target=1e9", "--set", "evaluation.workers=1", "--out", str(out)]
    root = BENCHMARKS.parent
    whole = subprocess.run(command(tmp_path / "whole"), capture_output=True, text=True, timeout=600, cwd=root)
    assert whole.returncode == 0, whole.stderr
    stopped = subprocess.Popen(command(tmp_path / "cut"), stdout=subprocess.DEVNULL, stderr=subprocess.PIPE,
                               text=True, cwd=root)
    metrics = tmp_path / "cut" / "runs" / "a-seed0" / "metrics.jsonl"
    deadline = time.monotonic() + 300
    while stopped.poll() is None and (not metrics.exists() or len(metrics.read_text().splitlines()) < 10):
        assert time.monotonic() < deadline, "no ten generations in 300 s"
        time.sleep(0.01)
    stopped.send_signal(signal.SIGTERM)  # the trainer checkpoints and stops
    _, said = stopped.communicate(timeout=60)
    assert stopped.returncode == 128 + signal.SIGTERM, said  # stopped part-way, as a signal ends a program
    assert "Traceback" not in said and "compare.py: stopped by SIGTERM" in said and "same command resumes" in said
    assert not (tmp_path / "cut.json").exists()
    resumed = subprocess.run(command(tmp_path / "cut"), capture_output=True, text=True, timeout=600, cwd=root)
    assert resumed.returncode == 0, resumed.stderr
    assert f"resuming {tmp_path / 'cut' / 'runs' / 'a-seed0'}" in resumed.stderr
    untimed = lambda out: [{k: v for k, v in run.items() if k != "seconds"}
                           for run in json.loads(out.read_text())["runs"]]
    assert untimed(tmp_path / "cut.json") == untimed(tmp_path / "whole.json")
    generations = lambda out: [json.loads(line)["generation"] for line in
                               (out / "runs" / "a-seed0" / "metrics.jsonl").read_text().splitlines()]
    assert generations(tmp_path / "cut") == generations(tmp_path / "whole")  # one run's rows, each once


def test_compare_runs_a_race_of_sizes_reads_it_back_and_refuses_one_of_another_config(tmp_path):
    command = [sys.executable, str(BENCHMARKS / "compare.py"), "--variant", "fixed", "growth.strategy=none",
               "tree.nodes=3", "--variant", "race", "growth.strategy=none", "race.sizes=[1, 3]",
               "race.first_env_steps=10000", "--config", "configs/pendulum.toml", "--seeds", "0", "--evaluations", "0",
               "--set", "budget.env_steps=60000", "--set", "budget.target=none", "--set", "evaluation.workers=1",
               "--out", str(tmp_path / "cmp")]
    first = subprocess.run(command, capture_output=True, text=True, timeout=600, cwd=BENCHMARKS.parent)
    assert first.returncode == 0, first.stderr
    race = json.loads((tmp_path / "cmp.json").read_text())["runs"][1]
    plays = json.loads((tmp_path / "cmp" / "runs" / "race-seed0" / "race.json").read_text())["plays"]
    own = {p["nodes"]: p["summary"]["env_steps"] for p in plays}  # each contestant's steps after its last play
    assert race["variant"] == "race" and race["env_steps"] == sum(own.values()) >= 60000 and len(own) == 2
    checkpoints = sorted((tmp_path / "cmp" / "runs" / "race-seed0").glob("sizes/*/checkpoint.pkl"))
    written = [p.stat().st_mtime_ns for p in checkpoints]
    again = subprocess.run(command, capture_output=True, text=True, timeout=600, cwd=BENCHMARKS.parent)
    assert again.returncode == 0, again.stderr
    assert len(checkpoints) == 2 and [p.stat().st_mtime_ns for p in checkpoints] == written  # replayed, not run
    assert json.loads((tmp_path / "cmp.json").read_text())["runs"][1] == race
    other = subprocess.run([*command, "--set", "race.eta=3"], capture_output=True, text=True, timeout=600,
                           cwd=BENCHMARKS.parent)
    assert other.returncode != 0 and "holds a finished run of another config" in other.stderr


def test_a_race_in_a_folder_of_another_run_drops_that_run_s_held_out_scores(tmp_path, monkeypatch):
    monkeypatch.syspath_prepend(str(BENCHMARKS))
    compare = benchmark_module("compare")
    run_dir = tmp_path / "run"
    run_dir.mkdir()
    (run_dir / "config.toml").write_text('name = "another run"\n')
    stale = run_dir / f"{compare.HELD_OUT_CACHE}3.json"
    stale.write_text('{"mean": 1e9}')
    race = load_config("configs/pendulum.toml", ["growth.strategy=none", "race.sizes=[1, 3]", "budget.target=none",
                                                 "race.first_env_steps=5000", "budget.env_steps=20000",
                                                 "evaluation.backend=serial"])
    summary = compare.completed_race(run_dir, race, "refused: {run_dir}")
    assert summary.env_steps >= 20000 and (run_dir / "race.json").exists()
    assert not stale.exists()  # it scored the other run's policy, not the race's


def test_compare_refuses_a_run_folder_another_process_trains_in(tmp_path):
    held = tmp_path / "cmp" / "runs" / "a-seed0"
    held.mkdir(parents=True)
    command = [sys.executable, str(BENCHMARKS / "compare.py"), "--variant", "a", "--variant", "b", "optimizer.sigma0=0.5",
               "--config", "configs/cartpole_swingup.toml", "--seeds", "0", "--evaluations", "200",
               "--set", "evaluation.workers=1", "--out", str(tmp_path / "cmp")]
    with RunDir(held).locked():  # as a second suite over the same runs would hold it
        refused = subprocess.run(command, capture_output=True, text=True, timeout=600, cwd=BENCHMARKS.parent)
    assert refused.returncode != 0 and "expected a run folder no other process is training in" in refused.stderr
    assert list(held.iterdir()) == []  # nothing written into the held folder


def test_compare_refuses_a_single_variant_and_duplicate_names(tmp_path):
    base = [sys.executable, str(BENCHMARKS / "compare.py"), "--out", str(tmp_path / "x")]
    one = subprocess.run([*base, "--variant", "a", "seed=1"], capture_output=True, text=True, timeout=60)
    assert one.returncode == 2 and "at least two --variant" in one.stderr
    twice = subprocess.run([*base, "--variant", "a", "--variant", "a", "seed=1"], capture_output=True, text=True,
                           timeout=60)
    assert twice.returncode == 2 and "variant names must differ" in twice.stderr


@pytest.mark.parametrize("question", ["warm-vs-reset", "fixed-vs-growing"])
def test_compare_refuses_a_growth_question_on_a_config_that_does_not_grow(tmp_path, question):
    base = [sys.executable, str(BENCHMARKS / "compare.py"), "--out", str(tmp_path / "x"), "--question", question,
            "--config", "configs/lunar_lander.toml"]
    refused = subprocess.run(base, capture_output=True, text=True, timeout=60, cwd=BENCHMARKS.parent)
    assert refused.returncode == 2 and "does not grow" in refused.stderr and not (tmp_path / "x").exists()


def test_trajectories_prints_each_way_and_the_ratios():
    result = subprocess.run([sys.executable, str(BENCHMARKS / "trajectories.py"), "--episodes", "4", "--window", "5",
                             "--repeats", "1"],
                            capture_output=True, text=True, timeout=600)
    assert result.returncode == 0, result.stderr
    assert re.search(r"^LunarLander-v3, window3.json: 4 episodes, \d+ env steps, 2 workers", result.stdout, re.M)
    assert re.search(r"^replays: [1-9]\d* of the first episode, \d+ env steps$", result.stdout, re.M), result.stdout
    for way in ("serial", "pool", "evaluate", "replay-serial", "replay-pool"):
        assert re.search(rf"^  {way}\s+\d+\.\d{{3}} s\s+[\d,]+ steps/s$", result.stdout, re.M), result.stdout
    for ratio in ("serial / pool", "pool / evaluate", "replay-serial / replay-pool"):
        assert re.search(rf"^  {re.escape(ratio)}\s+\d+\.\d\d$", result.stdout, re.M), result.stdout


def test_structure_runs_every_method_on_a_native_task_and_reads_finished_runs_back(tmp_path):
    command = [sys.executable, str(BENCHMARKS / "structure.py"), "--tasks", "pendulum", "--seeds", "3",
               "--env-steps", "20000", "--held-out", "3", "--set", "evaluation.workers=1",
               "--runs", str(tmp_path / "runs"), "--out", str(tmp_path / "out")]
    first = subprocess.run(command, capture_output=True, text=True, timeout=600, cwd=BENCHMARKS.parent)
    assert first.returncode == 0, first.stderr
    table = (tmp_path / "out" / "pendulum_seeds3-3.md").read_text()  # seeds other than 0-9 name the file
    assert "| method | reached target | env steps to target: median [q1, q3] | wall s to target | held-out mean: " \
           "median [min] | nodes of the best policy: median [min, max] |" in table
    methods = ["leaf-cma", "leaf-ars", "fixed-3", "fixed-7", "fixed-15", "grow-warm", "grow-reset", "default"]  # box: ARS
    for method in methods:
        row = re.search(rf"^\| {method} \| [01]/1 \| [^|]+ \| [^|]+ \| -?[\d.]+ \[-?[\d.]+\] \| (\d+) \[\d+, \d+\] \|$",
                        table, re.M)
        assert row, f"no row for {method}:\n{table}"
        if method.startswith("fixed-"):
            assert row.group(1) == method.split("-")[1], "a fixed tree keeps its size"
    runs = json.loads((tmp_path / "out" / "pendulum_seeds3-3.json").read_text())["runs"]
    # every method on the same budget: a run that misses the target plays all of it
    assert [r["variant"] for r in runs] == methods and all(r["reached"] or r["env_steps"] >= 20000 for r in runs)
    checkpoints = sorted((tmp_path / "runs").glob("pendulum/**/checkpoint.pkl"))
    # every method's folder, the default's race in its contestants' folders (RUN/sizes/nodes-N)
    assert {p.relative_to(tmp_path / "runs" / "pendulum").parts[0] for p in checkpoints} == {f"{m}-seed3" for m in methods}
    written = [p.stat().st_mtime_ns for p in checkpoints]
    again = subprocess.run(command, capture_output=True, text=True, timeout=600, cwd=BENCHMARKS.parent)
    assert again.returncode == 0, again.stderr
    assert [p.stat().st_mtime_ns for p in checkpoints] == written  # read back, not run again
    # The same runs scored on Gymnasium's own Pendulum-v1: read back, not run again, and played there.
    gymnasium = subprocess.run([*command, "--methods", "fixed-3", "default", "--held-out-env", "Pendulum-v1"],
                               capture_output=True, text=True, timeout=600, cwd=BENCHMARKS.parent)
    assert gymnasium.returncode == 0, gymnasium.stderr
    assert [p.stat().st_mtime_ns for p in checkpoints] == written
    scored = json.loads((tmp_path / "out" / "pendulum_seeds3-3.json").read_text())
    assert scored["held_out_env"] == "Pendulum-v1"
    for run in scored["runs"]:
        policy = Policy.load(tmp_path / "runs" / "pendulum" / f"{run['variant']}-seed3" / "policies" / "best.json")
        assert run["held_out"] == evaluate_policy(policy, "Pendulum-v1", episodes=3).returns.mean()
        assert run["held_out"] != evaluate_policy(policy, episodes=3).returns.mean()  # the twin's starts are other
    assert "3 held-out episodes per run of Pendulum-v1;" in (tmp_path / "out" / "pendulum_seeds3-3.md").read_text()


@pytest.mark.parametrize("box", [False, True])
def test_structure_methods_each_train_one_tree_on_a_config_that_races_sizes(box, monkeypatch):
    monkeypatch.syspath_prepend(str(BENCHMARKS))  # structure.py imports compare.py beside it
    for name, overrides in benchmark_module("structure").methods(box):
        config = load_config("configs/pendulum.toml", ["race.sizes=[7, 15]", *overrides])
        assert bool(config.race.sizes) == (name == "default"), name  # only the config as it is races
    # a one-tree method's run is the same run whatever the config's inert race keys: read back, not refused
    one_tree = load_config("configs/pendulum.toml", ["race.sizes=[]"])
    assert one_tree == load_config("configs/pendulum.toml", ["race.sizes=[]", "race.eta=3", "race.factor=4"])
    assert one_tree != load_config("configs/pendulum.toml")  # the config as it is races


def test_structure_runs_only_the_methods_asked_for_and_pairs_them_with_the_first(tmp_path):
    command = [sys.executable, str(BENCHMARKS / "structure.py"), "--tasks", "acrobot", "--seeds", "4",
               "--methods", "leaf-cma", "fixed-3", "--env-steps", "5000", "--held-out", "2",
               "--set", "evaluation.workers=1", "--runs", str(tmp_path / "runs"), "--out", str(tmp_path / "out")]
    result = subprocess.run(command, capture_output=True, text=True, timeout=600, cwd=BENCHMARKS.parent)
    assert result.returncode == 0, result.stderr
    runs = json.loads((tmp_path / "out" / "acrobot_seeds4-4.json").read_text())["runs"]
    assert [r["variant"] for r in runs] == ["leaf-cma", "fixed-3"]
    table = (tmp_path / "out" / "acrobot_seeds4-4.md").read_text()
    assert "| fixed-3 / leaf-cma |" in table and "grow-" not in table
    ahead = runs[1]["held_out"] - runs[0]["held_out"]  # one seed: the difference is the median and its interval
    assert f"| fixed-3 - leaf-cma | {ahead:+.1f} [{ahead:+.1f}, {ahead:+.1f}] | {int(ahead > 0)}/1 |" in table
    wrong = subprocess.run([*command[:6], "--methods", "leaf"], capture_output=True, text=True, cwd=BENCHMARKS.parent)
    assert wrong.returncode == 2 and "invalid choice: 'leaf'" in wrong.stderr


def test_race_replay_keeps_the_size_ahead_at_each_rung_and_counts_every_size_s_steps(tmp_path):
    # Seed 0: fixed-7 leads at the first rung (500 k steps) and is kept, but never reaches the target: the race
    # misses. Seed 1: fixed-3 leads, is kept and reaches it at 3 M. A pause comes after the first generation past
    # the rung's budget, as a budget stops a run: here the one ending at 1 M, so fixed-7 spends 1 M beside it.
    scores = {0: {"fixed-3": (-500, -300), "fixed-7": (-400, -200)},
              1: {"fixed-3": (-400, -200), "fixed-7": (-500, -300)}}
    runs = []
    for seed, sizes in scores.items():
        for size, (early, late) in sizes.items():
            folder = tmp_path / "runs" / f"{size}-seed{seed}"
            folder.mkdir(parents=True)
            rows = [{"env_steps": 250_000, "overall_best": early}, {"env_steps": 1_000_000, "overall_best": late}]
            folder.joinpath("metrics.jsonl").write_text("".join(json.dumps(r) + "\n" for r in rows))
            runs.append({"variant": size, "seed": seed, "reached": size == "fixed-3", "env_steps": 3_000_000})
    (tmp_path / "t.json").write_text(json.dumps({"runs": runs}))
    result = subprocess.run([sys.executable, str(BENCHMARKS / "race_replay.py"), str(tmp_path / "runs"),
                             str(tmp_path / "t.json"), "--sizes", "fixed-3", "fixed-7", "--first", "500000", "--factor",
                             "2", "--eta", "2", "--key", "overall_best", "--out", str(tmp_path / "race")],
                            capture_output=True, text=True, timeout=120)
    assert result.returncode == 0, result.stderr
    saved = json.loads((tmp_path / "race.json").read_text())
    assert saved["rows"] == [{"key": "overall_best", "first": 500000.0, "factor": 2.0, "eta": 2, "reached": 1,
                              "median_env_steps": 4_000_000, "winners": [None, "fixed-3"]}]
    assert result.stdout in (tmp_path / "race.md").read_text()
    assert "the best fixed size in hindsight: fixed-3, 2/2 at a median of 3,000,000 env steps" in result.stdout
    assert "| overall_best | 500,000 | 2 | 2 | 1/2 | 4,000,000 | 1.33 | - fixed-3 |" in result.stdout, result.stdout
    missing = subprocess.run([sys.executable, str(BENCHMARKS / "race_replay.py"), str(tmp_path / "runs"),
                              str(tmp_path / "t.json"), "--sizes", "fixed-15"], capture_output=True, text=True)
    assert missing.returncode != 0 and "hold no runs of ['fixed-15']" in missing.stderr


def test_hindsight_counts_the_draws_where_a_method_is_within_the_factor_of_the_best_fixed_size(tmp_path):
    def table(path, runs):
        path.write_text(json.dumps({"runs": [{"variant": v, "seed": s, "reached": steps is not None,
                                               "env_steps": steps or 10**9} for v, s, steps in runs]}))
        return str(path)
    # fixed-3 is the best size on every seed; "close" stays within 1.25 x of it, "slow" never does;
    # "grown" (a compare.py name, read as "default") misses the target on one seed of two.
    first = table(tmp_path / "a.json", [(v, s, steps) for s in range(3) for v, steps in
                                        (("leaf-cma", 200), ("fixed-3", 100), ("close", 120), ("slow", 300))])
    second = table(tmp_path / "b.json", [(v, s, steps) for s in range(3, 6) for v, steps in
                                         (("leaf-cma", 200), ("fixed-3", 100), ("close", 110), ("slow", 250))]
                   + [("grown", s, 100 if s % 2 else None) for s in range(6)])
    script = [sys.executable, str(BENCHMARKS / "hindsight.py"), first, second]
    options = ["--resamples", "200", "--draw", "4", "--alias", "grown=default"]

    def rows(*extra):
        result = subprocess.run([*script, *options, *extra], capture_output=True, text=True, timeout=120)
        assert result.returncode == 0, result.stderr
        assert re.search(r"^6 seeds pooled \(0-5\) from 2 tables; fixed sizes [\w, -]+, the best over all seeds fixed-3;",
                         result.stdout, re.M), result.stdout
        found = re.findall(r"^\| ([\w-]+) \| (\d+)/6 \| [\d,]+ \| ([\d.]+) \| ([\d.]+) \|$", result.stdout, re.M)
        return {name: (int(reached), float(ratio), float(p)) for name, reached, ratio, p in found}, result.stdout

    table_rows, printed = rows()
    assert "fixed sizes leaf-cma, fixed-3," in printed
    assert table_rows["close"] == (6, 1.15, 1.0) and table_rows["slow"] == (6, 2.75, 0.0)
    assert table_rows["fixed-3"] == (6, 1.0, 1.0) and table_rows["leaf-cma"][2] == 0.0
    reached, ratio, p = table_rows["default"]
    assert (reached, ratio) == (3, 1.0) and p < 0.2  # a draw passes only if it holds no missed seed
    within = rows("--within", "1.1", "--methods", "fixed-3", "close", "--out", str(tmp_path / "h"))[0]
    assert within["close"][2] < 1.0  # 120 on seeds 0-2 is 1.2 x
    written = json.loads((tmp_path / "h.json").read_text())
    assert [(r["method"], r["p_within"]) for r in written["rows"]] == [("fixed-3", 1.0), ("close", within["close"][2])]
    assert "| close | 6/6 |" in (tmp_path / "h.md").read_text()
    twice = subprocess.run([*script, first], capture_output=True, text=True, timeout=120)
    assert twice.returncode != 0 and "leaf-cma seed 0 is in an earlier file too" in twice.stderr
    unknown = subprocess.run([*script, "--methods", "nope"], capture_output=True, text=True, timeout=120)
    assert unknown.returncode == 2 and "--methods nope: not in the tables" in unknown.stderr


@pytest.mark.skipif(shutil.which("cc") is None, reason="no C compiler (cc) on PATH")
def test_export_prints_sizes_and_both_times_for_a_policy(treevo_eval):
    if treevo_eval is None:
        pytest.skip("treevo-eval is not built")
    result = subprocess.run([sys.executable, str(BENCHMARKS / "export.py"), "--repeats", "1", "--seconds", "0.01",
                             "--policies", "results/lunar_lander/simplified/policy.json"],
                            capture_output=True, text=True, timeout=600,
                            env={**os.environ, "TREEVO_EVAL": str(treevo_eval)})
    assert result.returncode == 0, result.stderr
    assert re.search(r"^lunar_lander/simplified\s+3\s+\d+\s+(\d+|-) \|\s+[\d.]+\s+[\d.]+ \|\s+[\d.]+$",
                     result.stdout, re.M), result.stdout


@pytest.mark.parametrize("env_id", ["treevo/BipedalWalkerHardcore-v3", "treevo/BipedalWalkerHardcoreHalf-v3"])
def test_walker_falls_sorts_every_episode_into_one_end(env_id):
    from treevo import _core

    if "BipedalWalkerHardcore-v3" not in _core.native_env_ids():
        pytest.skip("built without the native walker")
    policy = BENCHMARKS.parent / "results/bipedal_walker/ars_linear_leaf/policy.json"
    result = subprocess.run([sys.executable, str(BENCHMARKS / "walker_falls.py"), str(policy), "--episodes", "4",
                             "--seed", "3", "--env", env_id], capture_output=True, text=True, timeout=600)
    assert result.returncode == 0, result.stderr
    assert re.search(rf"^{env_id}: -?\d+\.\d ± \d+\.\d over 4 held-out episodes", result.stdout, re.M), result.stdout
    ends = re.findall(r"^\| (?:fall: )?[a-z ]+ \| (\d+) \|", result.stdout, re.M)
    assert len(ends) == 7 and sum(map(int, ends)) == 4, result.stdout
    # the furthest episode's command replays it: its offset is one of the 4, and --seed adds the first's offset
    furthest = re.search(r"^furthest: episode (\d), x = [\d.]+ \(([a-z ]+);.* --seed (\d+) --episodes 1 --gif",
                         result.stdout, re.M)
    assert furthest and int(furthest[3]) == 3 + int(furthest[1]) and int(furthest[1]) < 4, result.stdout
    assert furthest[2] in {"stump", "pit", "stairs up", "stairs down", "grass", "time limit", "finish"}


def test_walker_falls_reads_the_course_of_the_env_it_plays(monkeypatch):
    import types

    from treevo import _core

    if "BipedalWalkerHardcoreHalf-v3" not in _core.native_env_ids():
        pytest.skip("built without the native walker")
    walker_falls = benchmark_module("walker_falls")
    asked = []

    def course(seed, env_id="BipedalWalkerHardcore-v3"):
        asked.append(env_id)
        return _core.bipedal_walker_course(seed, env_id)

    monkeypatch.setattr(walker_falls, "_core", types.SimpleNamespace(bipedal_walker_course=course))
    policy = Policy.load(BENCHMARKS.parent / "results/bipedal_walker/ars_linear_leaf/policy.json")
    walker_falls.play(policy, "treevo/BipedalWalkerHardcoreHalf-v3", 2, 3)
    assert asked == ["treevo/BipedalWalkerHardcoreHalf-v3"] * 2  # the half course's obstacles, not the hardcore's


@pytest.mark.parametrize("env_id", ["treevo/BipedalWalker-v3", "BipedalWalkerHardcoreHalf-v3"])
def test_walker_falls_refuses_a_course_whose_obstacles_it_cannot_read(env_id):
    policy = BENCHMARKS.parent / "results/bipedal_walker/ars_linear_leaf/policy.json"
    result = subprocess.run([sys.executable, str(BENCHMARKS / "walker_falls.py"), str(policy), "--episodes", "1",
                             "--env", env_id], capture_output=True, text=True, timeout=600)
    assert result.returncode == 2 and "--env: expected some of" in result.stderr and env_id in result.stderr
    assert result.stdout == ""  # nothing played


# Mania, Guy and Recht (2018), Table 3 (V2-t): directions N, best b, step alpha, noise nu, alive-bonus shift.
ARS_PAPER = {"swimmer": (1, 1, 0.02, 0.01, 0.0), "hopper": (8, 4, 0.01, 0.025, -1.0),
             "half_cheetah": (32, 4, 0.02, 0.03, 0.0), "walker2d": (40, 30, 0.03, 0.025, -1.0),
             "ant": (60, 20, 0.015, 0.025, -1.0)}


@pytest.mark.parametrize("name", sorted(ARS_PAPER))
def test_vs_ars_reference_is_the_papers_ars_on_a_linear_leaf(name):
    task = benchmark_module("vs_ars").TASKS[name]
    reference = load_config(BENCHMARKS.parent / "configs" / task.config, task.ars)
    n, b, alpha, nu, shift = ARS_PAPER[name]
    opt = reference.optimizer
    assert (opt.kind, opt.popsize, opt.top_directions, opt.step_size, opt.sigma0) == ("ars", 2 * n, b, alpha, nu)
    assert opt.restarts == 0 and opt.normalize_observations and opt.x0_range == (-1e-6, 1e-6)  # V2-t, from zero
    assert reference.env.reward_shift == shift and reference.env.episodes == 1
    assert reference.tree.leaf == "linear" and reference.growth.strategy == "none"
    # a config that is ARS is its reference (its "ars" mode adds nothing); the reference keeps its budget and env
    default = load_config(BENCHMARKS.parent / "configs" / task.config)
    assert (default == reference) == (default.optimizer.kind == "ars"), name
    assert (reference.budget, reference.env) == (default.budget, default.env)


def test_vs_ars_runs_a_mujoco_task_and_counts_its_training_episodes(tmp_path):
    from treevo import _core
    if not _core.mujoco_loaded():
        pytest.skip("MuJoCo is not installed (pip install .[mujoco])")
    command = [sys.executable, str(BENCHMARKS / "vs_ars.py"), "--task", "swimmer", "--seeds", "4", "--modes", "ars",
               "--set", "evaluation.workers=1", "--seconds", "1", "--episodes", "2", "--out", str(tmp_path / "sw")]
    result = subprocess.run(command, capture_output=True, text=True, timeout=600, cwd=BENCHMARKS.parent)
    assert result.returncode == 0, result.stderr
    [run] = json.loads((tmp_path / "sw.json").read_text())
    metrics = [json.loads(line) for line in (tmp_path / "sw" / "runs" / "ars-seed4" / "metrics.jsonl").open()]
    # ARS's count: its directions' episodes, without the optimiser's mean (one a generation), restarts or not
    assert run["episodes"] == metrics[-1]["evaluations"] - len(metrics) > 0 and not run["on_target"]
    assert load_config(tmp_path / "sw" / "runs" / "ars-seed4" / "config.toml").evaluation.workers == 1  # --set
    table = (tmp_path / "sw.md").read_text()
    assert "# Swimmer-v5: `configs/swimmer.toml` against ARS" in table and "| ars | 0/1 |" in table
    assert re.search(r"\| ars \| 0/1 \| -?[\d.]+ \| \d+ \| [\d,]+ \| [\d,]+ \| 427 \|", table), table
    # a finished run is read back, not run again; one of another budget is refused, not passed off as this one
    again = subprocess.run(command, capture_output=True, text=True, timeout=600, cwd=BENCHMARKS.parent)
    assert again.returncode == 0 and json.loads((tmp_path / "sw.json").read_text()) == [run], again.stderr
    other = subprocess.run([*command[:-4], "--seconds", "2", *command[-4:]], capture_output=True, text=True,
                           timeout=600, cwd=BENCHMARKS.parent)
    assert other.returncode != 0 and "holds a finished run of another config" in other.stderr


def test_native_envs_training_prints_each_mujoco_env_s_rates_and_their_ratio():
    from treevo import _core
    if not _core.mujoco_loaded():
        pytest.skip("MuJoCo is not installed (pip install .[mujoco])")
    result = subprocess.run([sys.executable, str(BENCHMARKS / "native_envs.py"), "--training", "--repeats", "1",
                             "--min-seconds", "0.01", "--envs", "Swimmer-v5", "Hopper-v5"], capture_output=True, text=True, timeout=600)
    assert result.returncode == 0, result.stderr
    assert "Ant-v5" not in result.stdout  # only the envs asked for (Ant's generation alone is seconds)
    for env_id in ("Swimmer-v5", "Hopper-v5"):
        row = re.search(rf"^{env_id}\s+([\d,]+)/s\s+([\d,]+)/s\s+([\d,]+)/s\s+(\d+\.\d\d)$", result.stdout, re.M)
        assert row, f"no row for {env_id}:\n{result.stdout}"
        one, apart, together = (float(x.replace(",", "")) for x in row.groups()[:3])
        assert min(one, apart, together) > 0 and float(row.group(4)) == pytest.approx(together / apart, abs=0.011)
