"""A tree drawn as a PNG by Graphviz's `dot`: each split and leaf with its rule and share of the steps."""

from __future__ import annotations

import os
import shutil
import subprocess
from pathlib import Path
from typing import Any

from ._core import Tree
from .atomic import atomic_write_bytes


def draw_png(tree: Tree, path: str | os.PathLike[str], names: list[str] | None = None, precision: int = 3,
             **labels: Any) -> Path:
    """Writes `path` (atomically); ValueError with what to install when `dot` is missing.
    ``labels`` (``actions``, ``action_names``) go to ``Tree.to_dot``."""
    dot = shutil.which("dot")
    if dot is None:
        raise ValueError("drawing a tree needs Graphviz's `dot` on PATH (Debian: apt-get install graphviz)")
    done = subprocess.run([dot, "-Tpng"], input=tree.to_dot(names=names, precision=precision, **labels).encode(),
                          capture_output=True, check=False)
    if done.returncode != 0:
        raise ValueError(f"dot failed ({done.returncode}): {done.stderr.decode(errors='replace').strip()}")
    atomic_write_bytes(path, done.stdout)
    return Path(path)
