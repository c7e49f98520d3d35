"""Shared by the pytest suite: helpers several test files use, and a checkpoint key of the
session's own, so that the tests never write into the user's ~/.config."""

import os
import shutil
from pathlib import Path

import numpy as np
import pytest

REPO = Path(__file__).resolve().parents[2]


@pytest.fixture(scope="session", autouse=True)
def checkpoint_key(tmp_path_factory):
    """Set before any test runs, so training subprocesses sign and read with the same key."""
    if "TREEVO_CHECKPOINT_KEY" not in os.environ:
        os.environ["TREEVO_CHECKPOINT_KEY"] = str(tmp_path_factory.mktemp("key") / "checkpoint.key")
    return os.environ["TREEVO_CHECKPOINT_KEY"]


@pytest.fixture(scope="session")
def treevo_eval() -> Path | None:
    """The treevo-eval binary: $TREEVO_EVAL (ctest sets it), else the newest build under build/*/cpp/tools/,
    else treevo-eval on PATH; None when there is none (the tests that need it skip)."""
    if os.environ.get("TREEVO_EVAL"):
        path = Path(os.environ["TREEVO_EVAL"])
        assert path.is_file(), f"TREEVO_EVAL={path} does not exist"  # asked for explicitly: no skipping
        return path
    built = [p for p in REPO.glob("build/*/cpp/tools/treevo-eval") if os.access(p, os.X_OK)]
    if built:
        return max(built, key=lambda p: p.stat().st_mtime)
    on_path = shutil.which("treevo-eval")
    return Path(on_path) if on_path else None


@pytest.fixture
def population():
    """population(tree, n=5, seed=0, spread=1.0): n random weight vectors for tree, uniform in [-spread, spread]."""
    def draw(tree, n=5, seed=0, spread=1.0):
        return np.random.default_rng(seed).uniform(-spread, spread, (n, tree.num_weights))
    return draw
