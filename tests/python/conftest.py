"""Shared by the pytest suite: helpers several test files use, and a checkpoint key of the
session's own, so that the tests never write into the user's ~/.config."""

import os

import numpy as np
import pytest


@pytest.fixture(scope="session", autouse=True)
def checkpoint_key(tmp_path_factory):
    """Set before any test runs, so training subprocesses sign and read with the same key."""
    if "TREEVO_CHECKPOINT_KEY" not in os.environ:
        os.environ["TREEVO_CHECKPOINT_KEY"] = str(tmp_path_factory.mktemp("key") / "checkpoint.key")
    return os.environ["TREEVO_CHECKPOINT_KEY"]


@pytest.fixture
def population():
    """population(tree, n=5, seed=0, spread=1.0): n random weight vectors for tree, uniform in [-spread, spread]."""
    def draw(tree, n=5, seed=0, spread=1.0):
        return np.random.default_rng(seed).uniform(-spread, spread, (n, tree.num_weights))
    return draw
