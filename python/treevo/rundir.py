"""A run's folder: resolved config, per-generation metrics, policies, checkpoints.

    runs/<name>-<time>/
      config.toml          the resolved config (re-runnable with `treevo train`)
      metrics.jsonl        one JSON object per generation
      policies/best.json   the best policy so far; policies/nodes-NN.json per tree size
      checkpoint.pkl       everything `treevo train --resume` needs
      activations.json     the best tree's activation counts (pre-order)
      plots/               written by `treevo plot`

Every file but metrics.jsonl is replaced atomically; metrics.jsonl is appended
line by line and cut back to the checkpoint on resume, so a crash can leave at
most one partial last line, which readers skip. metrics.jsonl is strict JSON: a value
that is not a finite number (the best of a search that has just restarted, -inf in
the trainer) is written as null.
"""

from __future__ import annotations

import json
import math
import os
import pickle
import time
from pathlib import Path
from typing import Any

from .atomic import atomic_write_bytes, atomic_write_text

METRICS = "metrics.jsonl"
CHECKPOINT = "checkpoint.pkl"
CONFIG = "config.toml"


def new_run_dir(root: str | os.PathLike[str], name: str) -> Path:
    """A fresh runs/<name>-<YYYYmmdd-HHMMSS> folder (suffixed if taken)."""
    stamp = time.strftime("%Y%m%d-%H%M%S")
    base = Path(root) / f"{name}-{stamp}"
    path, k = base, 1
    while path.exists():
        k += 1
        path = base.with_name(f"{base.name}-{k}")
    path.mkdir(parents=True)
    return path


def _strict(row: dict[str, Any]) -> dict[str, Any]:
    """`row` with every non-finite float as None: JSON has no Infinity or NaN."""
    return {k: None if isinstance(v, float) and not math.isfinite(v) else v for k, v in row.items()}


def read_metrics(run: str | os.PathLike[str]) -> list[dict[str, Any]]:
    """The complete lines of metrics.jsonl (a partial last line is skipped)."""
    path = Path(run) / METRICS
    if not path.exists():
        return []
    rows = []
    for line in path.read_text(encoding="utf-8").splitlines():
        try:
            rows.append(json.loads(line))
        except json.JSONDecodeError:
            break
    return rows


class RunDir:
    def __init__(self, path: str | os.PathLike[str]) -> None:
        self.path = Path(path)
        self.policies = self.path / "policies"
        self._metrics = None

    def write_config(self, text: str) -> None:
        atomic_write_text(self.path / CONFIG, text)

    def append_metrics(self, row: dict[str, Any]) -> None:
        if self._metrics is None:
            self._metrics = open(self.path / METRICS, "a", encoding="utf-8")  # noqa: SIM115 - kept open for the run
        self._metrics.write(json.dumps(_strict(row), allow_nan=False) + "\n")
        self._metrics.flush()

    def truncate_metrics(self, generations: int) -> None:
        """Keep only the rows of generations before `generations` (for resume)."""
        rows = [r for r in read_metrics(self.path) if r["generation"] < generations]
        atomic_write_text(self.path / METRICS, "".join(json.dumps(r) + "\n" for r in rows))

    def save_checkpoint(self, state: Any) -> None:
        if self._metrics is not None:
            os.fsync(self._metrics.fileno())
        atomic_write_bytes(self.path / CHECKPOINT, pickle.dumps(state, protocol=pickle.HIGHEST_PROTOCOL))

    def load_checkpoint(self) -> Any:
        path = self.path / CHECKPOINT
        if not path.exists():
            raise ValueError(f"{self.path}: no {CHECKPOINT} to resume from")
        try:
            with open(path, "rb") as f:
                return pickle.load(f)
        except (pickle.UnpicklingError, EOFError, AttributeError, ImportError, IndexError, TypeError) as e:
            raise ValueError(f"{path}: not a readable checkpoint ({type(e).__name__}: {e}); "
                             "it is truncated or from another treevo version") from None

    def write_json(self, name: str, data: Any) -> None:
        atomic_write_text(self.path / name, json.dumps(data, indent=1) + "\n")

    def close(self) -> None:
        if self._metrics is not None:
            self._metrics.close()
            self._metrics = None
