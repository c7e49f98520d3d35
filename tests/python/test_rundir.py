"""The run folder's layout, defined once in rundir.py: what --overwrite clears, where plots go,
and the provenance line of config.toml."""

import re

from treevo import __version__
from treevo.cli import main
from treevo.config import load_config
from treevo.rundir import PLOT_FILES, RunDir, provenance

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
    assert re.fullmatch(rf"# written by treevo {re.escape(__version__)}(, commit [0-9a-f]+(-dirty)?)?", first)
    assert load_config(out / "config.toml").env.id == "CartPole-v1"


def test_a_second_train_into_a_folder_in_use_is_refused_and_writes_nothing(tmp_path, capsys):
    out = tmp_path / "run"
    out.mkdir()
    with RunDir(out).locked():  # as a treevo train in another process holds it
        assert train(out) == 2
        assert list(out.iterdir()) == []
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and f"{out}: expected a run folder no other process is training in" in err


def test_a_resume_of_a_run_still_going_is_refused(tmp_path, capsys):
    out = tmp_path / "run"
    assert train(out) == 0
    rows = (out / "metrics.jsonl").read_text()
    with RunDir(out).locked():
        assert main(["train", "--resume", str(out), "--quiet", "--set", "budget.generations=4"]) == 2
    assert "another treevo train holds" in capsys.readouterr().err
    assert (out / "metrics.jsonl").read_text() == rows
    assert main(["train", "--resume", str(out), "--quiet", "--set", "budget.generations=4"]) == 0  # once it is free


def test_a_failed_run_keeps_the_empty_folder_the_user_made(tmp_path, capsys):
    out = tmp_path / "mine"
    out.mkdir()
    assert train(out, "--set", f"tree.init={tmp_path / 'missing.json'}") == 2
    assert out.is_dir() and list(out.iterdir()) == []
    assert "missing.json" in capsys.readouterr().err
