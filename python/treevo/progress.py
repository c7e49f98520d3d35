"""Progress of a training run: a live line on a terminal, plain log lines otherwise."""

from __future__ import annotations

import sys
import time
from typing import Any, TextIO


class Progress:
    def __init__(self, quiet: bool = False, stream: TextIO | None = None, every_s: float = 10.0) -> None:
        self.quiet = quiet
        self.stream = stream or sys.stderr
        self.live = self.stream.isatty()
        self.every_s = every_s  # how often a log line is written when not on a terminal
        self._last_log = -float("inf")
        self._last = None  # (elapsed_s, env_steps) of the previous update
        self._rate = 0.0
        self._width = 0

    def update(self, row: dict[str, Any]) -> None:
        if self.quiet:
            return
        if self._last is not None and row["elapsed_s"] > self._last[0]:
            self._rate = (row["env_steps"] - self._last[1]) / (row["elapsed_s"] - self._last[0])
        self._last = (row["elapsed_s"], row["env_steps"])
        line = (f"gen {row['generation']:>5}  best {row['best']:>9.2f}  mean {row['mean']:>9.2f}  "
                f"nodes {row['nodes']:>3}  steps {row['env_steps']:>11,}  {self._rate:>8,.0f} steps/s  "
                f"{row['elapsed_s']:>7.0f}s")
        if self.live:
            self.stream.write("\r" + line.ljust(self._width))
            self._width = len(line)
            self.stream.flush()
        elif time.monotonic() - self._last_log >= self.every_s:
            self._last_log = time.monotonic()
            self.stream.write(line + "\n")
            self.stream.flush()

    def note(self, message: str) -> None:
        if self.quiet:
            return
        if self.live:
            self.stream.write("\r" + " " * self._width + "\r")
            self._width = 0
        self.stream.write(message + "\n")
        self.stream.flush()

    def close(self) -> None:
        if self.live and not self.quiet and self._width:
            self.stream.write("\n")
            self.stream.flush()
