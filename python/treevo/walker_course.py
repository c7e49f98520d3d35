"""The obstacles of a BipedalWalker hardcore course, and which one an episode ended at.

A course is read as boxes (x_left, y_bottom, x_right, y_top), in Gymnasium's units: the native
port's from ``_core.bipedal_walker_course(seed, env_id)``, Gymnasium's from its env's static polygons
(``gymnasium_boxes``). One reading of both lets the tests compare the two generators and
``benchmarks/walker_falls.py`` count falls per obstacle kind.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

STEP = 14 / 30  # Gymnasium's TERRAIN_STEP: obstacle sizes are whole numbers of it
INIT_X = STEP * 20 / 2  # where the hull starts (TERRAIN_STARTPAD / 2 steps)
# An obstacle counts as where a walker fell while its hull is at most this far before it or past it
# (in steps): the hull is about 4 steps long and its legs reach about 2 steps ahead of its centre.
BEFORE, PAST = 5, 2


@dataclass(frozen=True)
class Obstacle:
    kind: str  # "stump", "pit", "stairs up" or "stairs down"
    start: float  # x of its left and right edges
    end: float
    size: int  # steps: a stump's side, a pit's width between its walls' left edges, a staircase's stairs


def gymnasium_boxes(core) -> np.ndarray:
    """The obstacles of the course Gymnasium's walker (``env.unwrapped``) is on, as an (n, 4) array of boxes."""
    from Box2D import b2PolygonShape

    boxes = []
    for body in core.terrain:
        shape = body.fixtures[0].shape
        if isinstance(shape, b2PolygonShape):
            v = np.array(shape.vertices)
            boxes.append([*v.min(axis=0), *v.max(axis=0)])
    return np.array(boxes, dtype=np.float64).reshape(-1, 4)


def obstacles(boxes: np.ndarray) -> list[Obstacle]:
    """The obstacles that boxes make, left to right. ValueError for a box of no known obstacle's shape."""
    boxes = np.asarray(boxes, dtype=np.float64).reshape(-1, 4)
    boxes = boxes[np.argsort(boxes[:, 0], kind="stable")]
    found: list[Obstacle] = []
    i = 0
    while i < len(boxes):
        x0, y0, x1, y1 = boxes[i]
        w, h = round((x1 - x0) / STEP), round((y1 - y0) / STEP)
        if (w, h) == (1, 4):  # a pit: two walls as deep as four steps
            other = boxes[i + 1]
            found.append(Obstacle("pit", x0, other[2], round((other[0] - x0) / STEP)))
            i += 2
        elif w == h:  # a stump: a square
            found.append(Obstacle("stump", x0, x1, w))
            i += 1
        elif (w, h) == (4, 1):  # a staircase: stairs four steps wide, each one step up or down from the last
            j = i + 1
            while j < len(boxes) and abs(boxes[j, 0] - boxes[j - 1, 2]) < 1e-4:
                j += 1
            up = j > i + 1 and boxes[i + 1, 1] > y0
            found.append(Obstacle("stairs up" if up else "stairs down", x0, boxes[j - 1, 2], j - i))
            i = j
        else:
            raise ValueError(f"a box {w} x {h} steps at x = {x0:.2f} is no obstacle of Gymnasium's course")
    return found


def hull_x(observations: np.ndarray) -> float:
    """Where the hull is after the steps whose observations (the reset's first) are given: the start
    plus the horizontal speed observed after each step (obs[2] = 0.3 vx 20 / 50) times 1/50 s."""
    return INIT_X + float(np.sum(np.asarray(observations)[:, 2])) / 6.0


def obstacle_at(course: list[Obstacle], x: float) -> Obstacle | None:
    """The obstacle a hull at `x` is over or just before (see BEFORE and PAST), or None (grass)."""
    for o in course:
        if o.start - BEFORE * STEP <= x <= o.end + PAST * STEP:
            return o
    return None
