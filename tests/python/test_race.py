"""A race of tree sizes by successive halving (treevo.race, config [race]): who plays each rung, the race's
totals, a paused contestant's run continuing as the unpaused run, resume by replay, and bad [race] tables."""

import json
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from treevo.cli import main
from treevo.config import ConfigError, load_config
from treevo.plots import _plays
from treevo.policy import Policy
from treevo.race import run_race
from treevo.rundir import RunDir, read_metrics
from treevo.train import train

REPO = Path(__file__).resolve().parents[2]
# Swinging the native pendulum up: fast, and the sizes differ. No target, so every rung is played out.
SMALL = ["growth.strategy=none", "optimizer.popsize=8", "budget.target=none", "evaluation.backend=serial",
         "budget.seconds=0", "seed=3"]
RACE = ["race.sizes=[1, 3, 7]", "race.first_env_steps=20000", "race.factor=2", "race.eta=2", "budget.env_steps=150000"]


def config(*overrides):
    return load_config("configs/pendulum.toml", [*SMALL, *overrides])


def plays(run_dir):
    return [(p["nodes"], p["rung"]) for p in json.loads((run_dir / "race.json").read_text())["plays"]]


def test_each_rung_keeps_the_best_half_and_the_last_one_left_spends_the_rest(tmp_path):
    race = config(*RACE)
    summary = run_race(race, tmp_path / "race")
    played = plays(tmp_path / "race")
    assert sorted(played[:3]) == [(1, 20000), (3, 20000), (7, 20000)]  # the first rung: every size
    assert [rung for _, rung in played[3:5]] == [40000, 40000]  # then the best ceil(3 / 2) = 2
    first = {p["nodes"]: p["summary"]["best"] for p in json.loads((tmp_path / "race" / "race.json").read_text())["plays"][:3]}
    assert {n for n, _ in played[3:5]} == set(sorted(first, key=first.get, reverse=True)[:2])
    assert played[5][1] is None and len(played) == 6  # the last one left: to the end of the budget
    folders = [RunDir(tmp_path / "race" / "sizes" / f"nodes-{n}") for n in (1, 3, 7)]
    own = [read_metrics(f.path)[-1]["env_steps"] for f in folders]
    assert summary.env_steps == sum(own) and 150000 <= summary.env_steps  # the budget is the race's total
    # Counted as one run is: its search's steps (its checkpoint's), the profiles after each pause beside them.
    assert own == [f.load_checkpoint().env_steps for f in folders]
    assert all(p["summary"]["profile_steps"] > 0 for p in json.loads((tmp_path / "race" / "race.json").read_text())["plays"])
    assert summary.stop_reason == "env_steps"
    rows = read_metrics(tmp_path / "race")
    assert [r["env_steps"] for r in rows] == sorted(r["env_steps"] for r in rows)  # the race's totals, in play order
    assert [r["generation"] for r in rows] == list(range(len(rows)))
    assert rows[-1]["env_steps"] == summary.env_steps
    last = {p["nodes"]: p["summary"]["best"] for p in json.loads((tmp_path / "race" / "race.json").read_text())["plays"]}
    winner = max(last, key=last.get)  # no target: the race's policy is its best contestant's
    assert (summary.nodes, summary.best) == (winner, last[winner])
    assert (tmp_path / "race" / "policies" / "best.json").read_bytes() == folders[(1, 3, 7).index(winner)].best_policy.read_bytes()
    assert Policy.load(tmp_path / "race" / "policies" / "best.json").tree.num_nodes == winner


def test_with_eta_1_every_size_plays_every_rung(tmp_path):
    summary = run_race(config(*RACE, "race.sizes=[1, 3]", "race.eta=1"), tmp_path / "race")
    played = plays(tmp_path / "race")
    rungs = [played[k:k + 2] for k in range(0, len(played) - 1, 2)]  # the last play may end the budget alone
    assert len(rungs) >= 2 and summary.env_steps >= 150000 and summary.stop_reason == "env_steps"
    for k, rung in enumerate(rungs):  # both sizes, to the same budget, doubled each rung
        assert {n for n, _ in rung} == {1, 3} and {budget for _, budget in rung} == {20000 * 2**k}


def test_a_paused_contestant_searches_as_the_same_size_run_unpaused(tmp_path):
    race = config(*RACE)
    run_race(race, tmp_path / "race")
    nodes = plays(tmp_path / "race")[-1][0]  # paused at two rungs, then played to the end
    raced = read_metrics(tmp_path / "race" / "sizes" / f"nodes-{nodes}")
    train(config(f"tree.nodes={nodes}", "budget.env_steps=150000"), tmp_path / "alone")
    unpaused = read_metrics(tmp_path / "alone")
    n = min(len(raced), len(unpaused))
    assert n > 10 and [r["generation_best"] for r in raced[:n]] == [r["generation_best"] for r in unpaused[:n]]


def test_a_race_run_again_replays_its_plays_and_trains_nothing(tmp_path):
    race = config(*RACE)
    first = run_race(race, tmp_path / "race")
    checkpoints = sorted((tmp_path / "race" / "sizes").glob("*/checkpoint.pkl"))
    written = [p.stat().st_mtime_ns for p in [*checkpoints, tmp_path / "race" / "config.toml"]]
    again = run_race(race, tmp_path / "race")
    assert [p.stat().st_mtime_ns for p in [*checkpoints, tmp_path / "race" / "config.toml"]] == written  # who made it stays
    assert (again.env_steps, again.best, again.nodes, again.stop_reason) == \
           (first.env_steps, first.best, first.nodes, first.stop_reason)
    other = config(*RACE, "race.first_env_steps=30000")  # its first play differs from the one race.json holds
    with pytest.raises(ValueError, match="race.json: play 0 was 1 nodes to 20000, expected 1 nodes to 30000"):
        run_race(other, tmp_path / "race")


def test_a_race_stops_at_the_first_contestant_to_reach_the_target(tmp_path):
    race = config(*RACE, "budget.target=-1000", "budget.confirm_episodes=0")  # any swing reaches it
    summary = run_race(race, tmp_path / "race")
    played = json.loads((tmp_path / "race" / "race.json").read_text())["plays"]
    assert [p["summary"]["stop_reason"] for p in played] == ["env_steps"] * (len(played) - 1) + ["target"]
    assert len(played) < 3 and summary.stop_reason == "target" and summary.nodes == played[-1]["nodes"]
    assert summary.env_steps == sum(p["summary"]["env_steps"] for p in played)  # the rest never played


def test_treevo_train_runs_a_race_and_overwrite_clears_it(tmp_path):
    out = tmp_path / "run"
    overrides = [a for o in [*SMALL, *RACE] for a in ("--set", o)]
    assert main(["train", "configs/pendulum.toml", *overrides, "--out", str(out), "--quiet"]) == 0
    assert (out / "race.json").exists() and (out / "sizes" / "nodes-7" / "checkpoint.pkl").exists()
    assert main(["plot", str(out)]) == 0
    sizes = [n for n, _ in plays(out)]
    shaded = [nodes for _, _, nodes in _plays(read_metrics(out))]  # the score plot's spans, one per stretch of a size
    assert shaded == [n for k, n in enumerate(sizes) if k == 0 or sizes[k - 1] != n]
    played = (out / "race.json").read_text()
    assert main(["train", "--resume", str(out), "--quiet"]) == 0  # a finished race: replayed, nothing more played
    assert (out / "race.json").read_text() == played
    (out / "sizes" / "mine.txt").write_text("not the race's")
    RunDir(out).clear()
    assert sorted(p.name for p in out.rglob("*")) == ["mine.txt", "sizes"]  # only what the race wrote is gone


def test_a_race_stopped_by_a_signal_resumes_to_the_race_never_stopped(tmp_path):
    # Gymnasium's own Pendulum-v1 (a Python env: slow enough to stop part-way), one process.
    overrides = [a for o in [*SMALL, *RACE, "env.id=Pendulum-v1", "budget.env_steps=120000"] for a in ("--set", o)]
    command = [sys.executable, "-m", "treevo", "train", "configs/pendulum.toml", *overrides, "--quiet", "--out"]
    whole = subprocess.run([*command, str(tmp_path / "whole")], capture_output=True, text=True, timeout=600, cwd=REPO)
    assert whole.returncode == 0, whole.stderr
    cut = tmp_path / "cut"
    stopped = subprocess.Popen([*command, str(cut)], stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True,
                               cwd=REPO)
    deadline = time.monotonic() + 300
    while stopped.poll() is None and len(json.loads((cut / "race.json").read_text())["plays"]
                                         if (cut / "race.json").exists() else []) < 4:  # in the second rung
        assert time.monotonic() < deadline, "no four plays in 300 s"
        time.sleep(0.01)
    stopped.send_signal(signal.SIGTERM)
    _, said = stopped.communicate(timeout=60)
    assert stopped.returncode == 128 + signal.SIGTERM, said
    resumed = subprocess.run([sys.executable, "-m", "treevo", "train", "--resume", str(cut), "--quiet"],
                             capture_output=True, text=True, timeout=600, cwd=REPO)
    assert resumed.returncode == 0, resumed.stderr
    untimed = lambda run: [p | {"summary": {k: v for k, v in p["summary"].items() if k != "elapsed_s"}}
                           for p in json.loads((run / "race.json").read_text())["plays"]]
    assert untimed(cut) == untimed(tmp_path / "whole")
    generations = lambda run: [r["generation_best"] for r in read_metrics(run)]
    assert generations(cut) == generations(tmp_path / "whole")  # each contestant's rows once, in play order


@pytest.mark.parametrize("sizes, message", [
    ("[7]", "at least two different tree sizes"),
    ("[7, 7]", "at least two different tree sizes"),
    ("[3, 31]", "with growth.max_nodes = 15"),
    ("[-1, 3]", "from 1 to growth.max_nodes"),
    ("[2, 3]", "expected a list of odd integers >= 1 (tree sizes), got [2, 3]"),
])
def test_a_bad_race_names_the_key_and_what_it_expected(sizes, message):
    with pytest.raises(ConfigError, match="race.sizes") as error:
        config(f"race.sizes={sizes}")
    assert message in str(error.value)
