"""The body of the processes of the claim_next test (spawned processes import
it by name); not a test module itself."""

import numpy as np

from treevo._core import claim_next


def claim_until(counter, hits, start) -> None:
    """Claims numbers until the counter passes len(hits), marking each one claimed in `hits`."""
    view, marks = np.frombuffer(counter, dtype=np.int64), np.frombuffer(hits, dtype=np.int8)
    start.wait()  # both processes claim at once
    while (number := claim_next(view)) < len(marks):
        marks[number] += 1
