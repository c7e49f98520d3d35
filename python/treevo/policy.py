"""A tree with its action space: acting, saving and loading policy files.

Decoding and validation live in the C++ core (``treevo._core.Policy``); this
module adds what is Python's job: reading Gymnasium spaces and files.
"""

from __future__ import annotations

import json
import os
import stat
from pathlib import Path
from typing import Any

import numpy as np

from . import _core
from .atomic import atomic_write_text


def action_space_from_gym(space: Any) -> _core.ActionSpace:
    """The core action space for a Gymnasium ``Discrete`` or 1-D ``Box`` space."""
    if isinstance(space, _core.ActionSpace):
        return space
    from gymnasium import spaces

    if isinstance(space, spaces.Discrete):
        return _core.ActionSpace.discrete(int(space.n), int(space.start))
    if isinstance(space, spaces.Box):
        if len(space.shape) != 1:
            raise ValueError(f"only 1-D Box action spaces are supported, got shape {space.shape}")
        return _core.ActionSpace.box(np.asarray(space.low, dtype=np.float64), np.asarray(space.high, dtype=np.float64))
    raise TypeError(f"unsupported action space {space!r}: expected gymnasium Discrete or 1-D Box, or treevo.ActionSpace")


class Policy(_core.Policy):
    """``Policy(tree, action_space, env_id=None)``: ``act(obs)`` gives the action.

    ``action_space`` is a Gymnasium ``Discrete``/``Box`` or a ``treevo.ActionSpace``.
    The tree is shared: changing its weights changes the policy.
    """

    def __new__(cls, tree: _core.Tree, action_space: Any, env_id: str | None = None) -> Policy:
        # Validated before this object exists: had __init__ raised, the traceback's frame would
        # keep a half-built policy (shown by debuggers and pytest) whose accessors crash the
        # interpreter, since pybind11 does not check that its C++ object was ever made.
        _core.Policy(tree, action_space_from_gym(action_space), env_id)
        return super().__new__(cls)

    def __init__(self, tree: _core.Tree, action_space: Any, env_id: str | None = None) -> None:
        super().__init__(tree, action_space_from_gym(action_space), env_id)

    @classmethod
    def from_dict(cls, spec: dict[str, Any]) -> Policy:
        core = _core.Policy.from_dict(spec)
        return cls(core.tree, core.action_space, core.env_id)

    def save(self, path: str | os.PathLike[str]) -> None:
        """Write the policy file (JSON) atomically."""
        atomic_write_text(path, json.dumps(self.to_dict(), indent=1) + "\n")

    @classmethod
    def load(cls, path: str | os.PathLike[str]) -> Policy:
        """Read a policy file; ValueError names the file and the offending field.

        The bytes get the checks treevo-eval makes too (size, BOM, UTF-8,
        nesting: ``_core.check_json_text``), so the two readers refuse the
        same files in the same words, and json never recurses through a
        nesting bomb.
        """
        path = Path(path)
        data = _read_bounded(path)
        try:
            _core.check_json_text(data)
            spec = json.loads(data.decode("utf-8"), parse_int=_parse_int)
        except json.JSONDecodeError as e:
            raise ValueError(f"{path}: not valid JSON: {e.msg} at line {e.lineno}, column {e.colno}") from None
        except ValueError as e:
            raise ValueError(f"{path}: {e}") from None
        try:
            return cls.from_dict(spec)
        except ValueError as e:
            raise ValueError(f"{path}: {e}") from None

    def __repr__(self) -> str:
        return f"Policy({self.tree!r}, {self.action_space!r}, env_id={self.env_id!r})"


def _read_bounded(path: Path) -> bytes:
    """The file's bytes, refused by size beyond MAX_POLICY_FILE_BYTES (also for /dev/zero or a pipe)."""
    limit = _core.MAX_POLICY_FILE_BYTES
    try:
        with open(path, "rb") as f:
            size = os.fstat(f.fileno())
            if stat.S_ISREG(size.st_mode) and size.st_size > limit:
                raise ValueError(f"{path}: expected a policy file of at most {limit} bytes, got {size.st_size}")
            data = f.read(limit + 1)
    except OSError as e:
        raise ValueError(f"{path}: cannot read the policy file: {e.strerror}") from None
    if len(data) > limit:
        raise ValueError(f"{path}: expected a policy file of at most {limit} bytes, got more")
    return data


def _parse_int(digits: str) -> int | float:
    # Python refuses int() of more than 4300 digits (a ValueError without the
    # field); such a number is far beyond a double, so it reads as the
    # infinity float() gives and the core rejects it by field, as it does
    # 1e400.
    return int(digits) if len(digits) <= 4000 else float(digits)
