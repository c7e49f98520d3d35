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
