"""A training run killed (SIGKILL) or stopped (Ctrl-C, SIGTERM, SIGHUP) mid-way, then resumed,
ends exactly as an uninterrupted one: the same metrics rows and policies."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from treevo.rundir import RunDir, read_metrics

CONFIGS = Path(__file__).resolve().parents[2] / "configs"
TIMEOUT_S = 300

# Native CartPole, long enough (a few seconds) that a kill after row 12 lands
# mid-run, with no target and no time limit, so only the generation count stops it.
NATIVE = [str(CONFIGS / "cartpole_native.toml"), "--set", "budget.generations=150", "--set", "budget.target=none",
          "--set", "budget.seconds=3600", "--set", "env.episodes=4"]
# Gymnasium's Python CartPole on two pool workers, to see that they stay quiet
# on Ctrl-C; short episodes keep it quick.
POOLED = [str(CONFIGS / "cartpole_native.toml"), "--set", "env.id=CartPole-v1", "--set", "env.max_steps=100",
          "--set", "budget.generations=60", "--set", "budget.target=none", "--set", "budget.seconds=3600",
          "--set", "evaluation.backend=process", "--set", "evaluation.workers=2"]


def _treevo(*args: str, **kwargs) -> subprocess.Popen:
    return subprocess.Popen([sys.executable, "-m", "treevo", "train", *args, "--quiet"], stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True, **kwargs)


def _finish(process: subprocess.Popen) -> tuple[int, str]:
    _, err = process.communicate(timeout=TIMEOUT_S)
    return process.returncode, err


def _train(*args: str) -> None:
    code, err = _finish(_treevo(*args))
    assert code == 0, err


def _wait_for_rows(process: subprocess.Popen, run: Path, rows: int) -> None:
    deadline = time.monotonic() + TIMEOUT_S
    while len(read_metrics(run)) < rows:
        assert process.poll() is None, f"the run ended before {rows} rows: {process.stderr.read()}"
        assert time.monotonic() < deadline, f"no {rows} rows in {TIMEOUT_S} s"
        time.sleep(0.002)


def _rows(run: Path) -> list[dict]:
    return [{k: v for k, v in row.items() if k != "elapsed_s"} for row in read_metrics(run)]


def _policies(run: Path) -> dict[str, str]:
    return {p.name: p.read_text() for p in sorted((run / "policies").glob("*.json"))}


@pytest.fixture(scope="module")
def uninterrupted(tmp_path_factory):
    """The reference runs, each made once for the module."""
    runs = {}

    def run(name: str, args: list[str]) -> Path:
        if name not in runs:
            runs[name] = tmp_path_factory.mktemp(name)
            _train(*args, "--out", str(runs[name]), "--overwrite")
        return runs[name]

    return run


def test_a_run_killed_mid_way_resumes_to_the_uninterrupted_result(tmp_path, uninterrupted):
    run = tmp_path / "killed"
    process = _treevo(*NATIVE, "--out", str(run))
    _wait_for_rows(process, run, 12)
    os.kill(process.pid, signal.SIGKILL)
    code, _ = _finish(process)
    assert code == -signal.SIGKILL
    rows_at_kill = len(read_metrics(run))
    assert 12 <= rows_at_kill < 150, "the kill must land mid-run"
    assert RunDir(run).load_checkpoint().generation < 150

    _train("--resume", str(run))
    reference = uninterrupted("native", NATIVE)
    # A killed run never reached its stop, so nothing differs: every row, even
    # env_steps, and the policies.
    assert _rows(run) == _rows(reference)
    assert len(_rows(run)) == 150
    assert _policies(run) == _policies(reference)
    assert "best.json" in _policies(run)


def test_ctrl_c_checkpoints_the_last_generation_and_resume_continues_it(tmp_path, uninterrupted):
    run = tmp_path / "interrupted"
    # Its own process group, which gets the SIGINT as a terminal's Ctrl-C would:
    # the parent and its pool workers alike.
    process = _treevo(*POOLED, "--out", str(run), start_new_session=True)
    _wait_for_rows(process, run, 5)
    os.killpg(process.pid, signal.SIGINT)
    code, err = _finish(process)
    assert code == 130, err
    assert err.strip().splitlines() == ["treevo train: interrupted"]  # no worker tracebacks
    rows = read_metrics(run)
    assert 5 <= len(rows) < 60, "the interrupt must land mid-run"
    # The checkpoint is of the last generation whose row was written, not the
    # last multiple of 10.
    assert RunDir(run).load_checkpoint().generation == len(rows)

    _train("--resume", str(run))
    reference = uninterrupted("pooled", POOLED)
    assert _rows(run) == _rows(reference)
    assert _policies(run) == _policies(reference)


@pytest.mark.parametrize("stop", [signal.SIGTERM, signal.SIGHUP])
def test_sigterm_and_sighup_checkpoint_the_last_generation_like_ctrl_c(tmp_path, uninterrupted, stop):
    # What a batch scheduler, `timeout` or a closed terminal sends: to the trainer alone.
    run = tmp_path / "stopped"
    process = _treevo(*POOLED, "--out", str(run))
    _wait_for_rows(process, run, 5)
    process.send_signal(stop)
    code, err = _finish(process)
    assert code == 128 + stop, err
    assert err.strip().splitlines() == [f"treevo train: stopped by {signal.Signals(stop).name}"]
    rows = read_metrics(run)
    assert 5 <= len(rows) < 60 and RunDir(run).load_checkpoint().generation == len(rows)

    _train("--resume", str(run))
    reference = uninterrupted("pooled", POOLED)
    assert _rows(run) == _rows(reference) and _policies(run) == _policies(reference)


def test_sigterm_checkpoints_a_ray_run_as_it_does_the_others(tmp_path):
    # ray.init gives the driver its own SIGTERM handler (sys.exit); a batch scheduler's SIGTERM must still
    # end a Ray run as any other: its last generation checkpointed, exit status 143.
    pytest.importorskip("ray")
    run = tmp_path / "stopped"
    process = _treevo(*POOLED, "--set", "evaluation.backend=ray", "--out", str(run))
    _wait_for_rows(process, run, 5)
    process.send_signal(signal.SIGTERM)
    code, err = _finish(process)
    assert code == 128 + signal.SIGTERM, err
    assert err.strip().splitlines()[-1] == "treevo train: stopped by SIGTERM"
    rows = read_metrics(run)
    assert 5 <= len(rows) < 60 and RunDir(run).load_checkpoint().generation == len(rows)


def _children(pid: int) -> list[int]:
    """The processes whose parent is `pid` (Linux's /proc)."""
    found = []
    for status in Path("/proc").glob("[0-9]*/status"):
        try:
            fields = dict(line.split(":\t", 1) for line in status.read_text().splitlines() if ":\t" in line)
        except OSError:  # it ended meanwhile
            continue
        if int(fields.get("PPid", "0")) == pid:
            found.append(int(status.parent.name))
    return found


def _alive(pid: int) -> bool:
    try:
        state = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0]
    except OSError:
        return False
    return state != "Z"  # a zombie has ended; it waits only for its reaper


@pytest.mark.skipif(not Path("/proc/self/status").exists(), reason="reads Linux's /proc")
def test_no_worker_outlives_a_trainer_killed_outright(tmp_path):
    process = _treevo(*POOLED, "--out", str(tmp_path / "killed"))
    _wait_for_rows(process, tmp_path / "killed", 3)
    children = _children(process.pid)
    assert len(children) >= 2, children  # the two pool workers (and the resource tracker)
    process.kill()
    process.wait()
    deadline = time.monotonic() + 5
    while any(_alive(c) for c in children) and time.monotonic() < deadline:
        time.sleep(0.05)
    assert [c for c in children if _alive(c)] == [], "processes of the run outlived its trainer by 5 s"
