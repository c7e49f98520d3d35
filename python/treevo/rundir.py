"""A run's folder, defined here once: every name a run writes, and the code that writes them.

    runs/<name>-<time>/
      config.toml          the resolved config (re-runnable with `treevo train`), headed by the
                           treevo version and commit that ran it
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

import contextlib
import fcntl
import functools
import hashlib
import hmac
import json
import math
import os
import pickle
import re
import secrets
import subprocess
import tempfile
import time
from collections.abc import Iterator
from pathlib import Path
from typing import Any

from .atomic import atomic_write_bytes, atomic_write_text

METRICS = "metrics.jsonl"
CHECKPOINT = "checkpoint.pkl"
CONFIG = "config.toml"
ACTIVATIONS = "activations.json"
POLICIES = "policies"
PLOTS = "plots"
BEST = "best.json"
HOLDER = "train.pid"  # the pid and name of what holds the folder (a treevo train, a benchmark), while it runs
RACE, SIZES = "race.json", "sizes"  # a race of tree sizes (treevo.race): its plays, and its contestants' run folders
RUN_MARKERS = (CONFIG, METRICS, CHECKPOINT)  # any of these marks a folder as holding a run
SCORE_PNG, MEANS_PNG, SIZE_PNG, TREE_PNG = "score.png", "population_means.png", "tree_size.png", "tree.png"
PLOT_FILES = (SCORE_PNG, MEANS_PNG, SIZE_PNG, TREE_PNG)
_SIZE_POLICY = re.compile(r"nodes-\d+\.json")


@functools.cache  # the code a process loaded: a checkout edited while a long benchmark runs must not relabel its runs
def provenance() -> str:
    """Which treevo made a run: its version, and the commit of the checkout it runs from (a source tree,
    or a virtual environment inside one, as the README installs it), when there is one."""
    from . import __version__

    try:
        commit = subprocess.run(["git", "-C", str(Path(__file__).parent), "describe", "--always", "--dirty"],
                                capture_output=True, text=True, timeout=5, check=True).stdout.strip()
    except (OSError, subprocess.SubprocessError):  # no git, or not in a checkout
        commit = ""
    return f"treevo {__version__}" + (f", commit {commit}" if commit else "")


_MADE_BY = "# written by "


def made_by(path: str | Path) -> str | None:
    """The provenance a run folder's config.toml records (`provenance()` of the treevo that wrote it), or None
    for a folder without one: a benchmark row then says which code made its run, and a re-run on other code
    that plays other runs can be told apart from the committed table."""
    try:
        with open(Path(path) / CONFIG, encoding="utf-8") as f:
            first = f.readline().rstrip("\n")
    except FileNotFoundError:
        return None
    return first[len(_MADE_BY):] if first.startswith(_MADE_BY) else None


_SIGNED = b"treevo checkpoint, HMAC-SHA256 signed\n"
_SIGNATURE_BYTES = hashlib.sha256().digest_size


def _key_file() -> Path:
    """This user's checkpoint key: $TREEVO_CHECKPOINT_KEY, else ~/.config/treevo/checkpoint.key."""
    return Path(os.environ.get("TREEVO_CHECKPOINT_KEY") or Path.home() / ".config" / "treevo" / "checkpoint.key")


def _signature(payload: bytes) -> bytes:
    path = _key_file()
    if not path.exists():  # made once, readable by this user alone; a rival run's key wins the race
        path.parent.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.")  # mode 0600
        try:
            with os.fdopen(fd, "wb") as f:
                f.write(secrets.token_bytes(32))
            os.link(tmp, path)
        except FileExistsError:
            pass
        finally:
            os.unlink(tmp)
    return hmac.new(path.read_bytes(), payload, hashlib.sha256).digest()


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
        self.policies = self.path / POLICIES
        self.plots = self.path / PLOTS
        self.best_policy = self.policies / BEST
        self._metrics = None

    @contextlib.contextmanager
    def locked(self, holder_name: str = "treevo train") -> Iterator[None]:
        """Hold the folder for one run: a second `treevo train` into it, or a `--resume` of a run
        still going, is refused, naming the holder (`holder_name`, what trains there) and its pid,
        rather than interleaving two runs' files. The lock (flock on the folder itself) goes with the
        process, however it ends, so a dead run's never blocks; its pid file only names it."""
        fd = os.open(self.path, os.O_RDONLY | os.O_DIRECTORY)  # not inherited by workers
        holder = self.path / HOLDER
        try:
            try:
                fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
            except BlockingIOError:
                pid, _, name = (holder.read_text().strip() if holder.exists() else "?").partition(" ")
                raise ValueError(f"{self.path}: expected a run folder no other process is training in, got one "
                                 f"that {name or 'a run'} (pid {pid}) holds; wait for it to stop, or use another folder"
                                 ) from None
            atomic_write_text(holder, f"{os.getpid()} {holder_name}\n")
            try:
                yield
            finally:
                holder.unlink(missing_ok=True)
        finally:
            os.close(fd)

    def size_policy(self, nodes: int) -> Path:
        """The best policy of a tree with `nodes` nodes."""
        return self.policies / f"nodes-{nodes:02d}.json"

    def holds_run(self) -> list[str]:
        """The run files the folder holds (empty: no run here)."""
        return [name for name in RUN_MARKERS if (self.path / name).exists()]

    def clear(self) -> None:
        """Delete every file a run and `treevo plot` write, and nothing else the folder holds.
        A symlink is removed as a link, never followed out of the folder."""
        for name in (*RUN_MARKERS, ACTIVATIONS, HOLDER, RACE):
            (self.path / name).unlink(missing_ok=True)
        sizes = self.path / SIZES
        if sizes.is_dir() and not sizes.is_symlink():  # a race's contestants: run folders of its own making
            for contestant in sizes.glob("nodes-*"):
                if contestant.is_dir() and not contestant.is_symlink():
                    RunDir(contestant).clear()
                    if not any(contestant.iterdir()):
                        contestant.rmdir()
            if not any(sizes.iterdir()):
                sizes.rmdir()
        written = {self.policies: lambda name: name == BEST or _SIZE_POLICY.fullmatch(name),
                   self.plots: lambda name: name in PLOT_FILES}
        for folder, is_written in written.items():
            if folder.is_symlink() or not folder.is_dir():
                continue
            for file in folder.iterdir():
                if is_written(file.name) and (file.is_symlink() or file.is_file()):
                    file.unlink()
            if not any(folder.iterdir()):
                folder.rmdir()

    def write_config(self, text: str) -> None:
        atomic_write_text(self.path / CONFIG, f"{_MADE_BY}{provenance()}\n{text}")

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
        payload = pickle.dumps(state, protocol=pickle.HIGHEST_PROTOCOL)
        atomic_write_bytes(self.path / CHECKPOINT, _SIGNED + _signature(payload) + payload)

    def load_checkpoint(self) -> Any:
        """The state a checkpoint holds. Unpickling runs code, so only a checkpoint signed with this
        user's key (one this user's runs wrote) is unpickled; any other is refused unread."""
        path = self.path / CHECKPOINT
        if not path.exists():
            raise ValueError(f"{self.path}: no {CHECKPOINT} to resume from")
        data = path.read_bytes()
        head, payload = data[:len(_SIGNED) + _SIGNATURE_BYTES], data[len(_SIGNED) + _SIGNATURE_BYTES:]
        unreadable = f"{path}: not a readable checkpoint"
        if not head.startswith(_SIGNED) or len(head) < len(_SIGNED) + _SIGNATURE_BYTES:
            raise ValueError(f"{unreadable}; it is truncated or from another treevo version")
        if not hmac.compare_digest(head[len(_SIGNED):], _signature(payload)):
            raise ValueError(f"{path}: expected a checkpoint signed with this user's key ({_key_file()}), got one "
                             "another key signed or that was changed since; reading a checkpoint runs code, so "
                             "treevo resumes only its own (to resume a run made elsewhere, copy that key here)")
        try:
            return pickle.loads(payload)
        except (pickle.UnpicklingError, EOFError, AttributeError, ImportError, IndexError, TypeError) as e:
            raise ValueError(f"{unreadable} ({type(e).__name__}: {e}); "
                             "it is truncated or from another treevo version") from None

    def write_activations(self, data: Any) -> None:
        atomic_write_text(self.path / ACTIVATIONS, json.dumps(data, indent=1) + "\n")

    def close(self) -> None:
        if self._metrics is not None:
            self._metrics.close()
            self._metrics = None
