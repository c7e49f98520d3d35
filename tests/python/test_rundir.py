"""The run folder, defined once in rundir.py: what --overwrite clears, where plots go, the
provenance line of config.toml, the lock on a folder in use, and signed checkpoints."""

import os
import pickle
import re
import stat
import subprocess
import sys
from pathlib import Path

import pytest

from treevo import __version__, rundir
from treevo.cli import main
from treevo.config import load_config
from treevo.rundir import PLOT_FILES, RunDir, made_by, provenance

ARGS = ["--quiet", "--set", "budget.generations=2", "--set", "budget.target=none",
        "--set", "evaluation.backend=serial"]


def train(out, *extra):
    return main(["train", "configs/cartpole.toml", "--out", str(out), *ARGS, *extra])


def test_overwrite_removes_everything_a_run_and_its_plots_wrote(tmp_path):
    out = tmp_path / "run"
    assert train(out) == 0 and main(["plot", str(out)]) == 0
    run = RunDir(out)
    assert {p.name for p in run.plots.iterdir()} >= set(PLOT_FILES) - {"tree.png"}
    (out / "notes.txt").write_text("mine")
    run.clear()
    assert sorted(p.name for p in out.iterdir()) == ["notes.txt"]  # every run file gone, the user's kept


def test_clear_keeps_a_users_file_in_the_run_folders(tmp_path):
    run = RunDir(tmp_path)
    run.plots.mkdir()
    (run.plots / "tree.png").write_bytes(b"png")
    (run.plots / "my-figure.png").write_bytes(b"png")
    run.clear()
    assert [p.name for p in run.plots.iterdir()] == ["my-figure.png"]


def test_clear_never_follows_a_symlink_out_of_the_folder(tmp_path):
    outside = tmp_path / "elsewhere"
    outside.mkdir()
    (outside / "best.json").write_text("someone else's")
    run = RunDir(tmp_path / "run")
    run.path.mkdir()
    (run.path / "config.toml").write_text("")
    run.policies.symlink_to(outside, target_is_directory=True)
    run.clear()
    assert (outside / "best.json").read_text() == "someone else's"


def test_plot_writes_its_files_where_the_layout_says(tmp_path):
    out = tmp_path / "run"
    assert train(out) == 0
    assert main(["plot", str(out), "--out", str(tmp_path / "figs")]) == 0
    assert {"score.png", "population_means.png", "tree_size.png"} <= {p.name for p in (tmp_path / "figs").iterdir()}
    assert not RunDir(out).plots.exists()


def test_config_toml_names_the_treevo_that_ran_it_and_still_loads(tmp_path):
    out = tmp_path / "run"
    assert train(out) == 0
    first = (out / "config.toml").read_text().splitlines()[0]
    assert first == f"# written by {provenance()}"
    assert re.fullmatch(rf"# written by treevo {re.escape(__version__)}(, commit \S+)?", first)
    assert load_config(out / "config.toml").env.id == "CartPole-v1"
    assert made_by(out) == provenance()


def test_made_by_is_none_for_a_folder_without_a_provenance_line(tmp_path):
    assert made_by(tmp_path) is None  # no config.toml
    (tmp_path / "config.toml").write_text('name = "hand-written"\n')
    assert made_by(tmp_path) is None


def test_a_second_train_into_a_folder_in_use_is_refused_and_writes_nothing(tmp_path, capsys):
    out = tmp_path / "run"
    out.mkdir()
    with RunDir(out).locked():  # as a treevo train in another process holds it
        assert (out / "train.pid").read_text() == f"{os.getpid()} treevo train\n"
        assert train(out) == 2
        assert [p.name for p in out.iterdir()] == ["train.pid"]
    assert list(out.iterdir()) == []  # the holder's pid goes with it
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and f"{out}: expected a run folder no other process is training in" in err
    assert f"(pid {os.getpid()})" in err


def test_a_refusal_names_what_holds_the_folder(tmp_path, capsys):
    out = tmp_path / "run"
    out.mkdir()
    with RunDir(out).locked("vs_nn.py's network run"):  # a benchmark's run, not a treevo train
        assert train(out) == 2
    assert f"that vs_nn.py's network run (pid {os.getpid()}) holds" in capsys.readouterr().err


def test_the_lock_of_a_run_killed_outright_never_blocks(tmp_path):
    out = tmp_path / "run"
    out.mkdir()
    holder = subprocess.Popen([sys.executable, "-c", "import sys, time; from treevo.rundir import RunDir\n"
                               "with RunDir(sys.argv[1]).locked():\n    print(flush=True); time.sleep(60)", str(out)],
                              stdout=subprocess.PIPE, text=True)
    holder.stdout.readline()  # it holds the folder now
    with pytest.raises(ValueError, match=rf"pid {holder.pid}"):
        with RunDir(out).locked():
            pass
    holder.kill()
    holder.wait()
    assert (out / "train.pid").exists()  # left behind by kill -9, and harmless:
    assert train(out) == 0 and not (out / "train.pid").exists()


def test_a_resume_of_a_run_still_going_is_refused(tmp_path, capsys):
    out = tmp_path / "run"
    assert train(out) == 0
    rows = (out / "metrics.jsonl").read_text()
    with RunDir(out).locked():
        assert main(["train", "--resume", str(out), "--quiet", "--set", "budget.generations=4"]) == 2
    assert f"that treevo train (pid {os.getpid()}) holds" in capsys.readouterr().err
    assert (out / "metrics.jsonl").read_text() == rows
    assert main(["train", "--resume", str(out), "--quiet", "--set", "budget.generations=4"]) == 0  # once it is free


def test_a_failed_run_keeps_the_empty_folder_the_user_made(tmp_path, capsys):
    out = tmp_path / "mine"
    out.mkdir()
    assert train(out, "--set", f"tree.init={tmp_path / 'missing.json'}") == 2
    assert out.is_dir() and list(out.iterdir()) == []
    assert "missing.json" in capsys.readouterr().err


class _Touches:
    """A pickle that creates a file when it is read: what a crafted checkpoint could do."""

    def __init__(self, path):
        self.path = path

    def __reduce__(self):
        return (Path.touch, (self.path,))


def test_a_checkpoint_this_user_did_not_sign_is_refused_unread(tmp_path):
    run = RunDir(tmp_path)
    marker = tmp_path / "payload-ran"
    crafted = pickle.dumps(_Touches(marker))
    for content in (crafted, rundir._SIGNED + bytes(rundir._SIGNATURE_BYTES) + crafted):
        (tmp_path / "checkpoint.pkl").write_bytes(content)
        with pytest.raises(ValueError, match="checkpoint"):
            run.load_checkpoint()
        assert not marker.exists()


def test_a_checkpoint_signed_with_another_key_names_the_key_it_expected(tmp_path, monkeypatch):
    run = RunDir(tmp_path)
    run.save_checkpoint({"generation": 3})
    assert run.load_checkpoint() == {"generation": 3}
    other = tmp_path / "other.key"
    monkeypatch.setenv("TREEVO_CHECKPOINT_KEY", str(other))
    with pytest.raises(ValueError, match=re.escape(f"signed with this user's key ({other})")):
        run.load_checkpoint()
    assert stat.S_IMODE(other.stat().st_mode) == 0o600  # made on first use, for this user alone


def test_a_changed_checkpoint_is_refused(tmp_path):
    run = RunDir(tmp_path)
    run.save_checkpoint({"generation": 3})
    data = bytearray((tmp_path / "checkpoint.pkl").read_bytes())
    data[-2] ^= 1
    (tmp_path / "checkpoint.pkl").write_bytes(bytes(data))
    with pytest.raises(ValueError, match="or that was changed since"):
        run.load_checkpoint()
