"""The thesis' two figures for a run, plus tree size over time, as PNG files."""

from __future__ import annotations

import io
import os
from pathlib import Path

import matplotlib

matplotlib.use("Agg")  # files only: no display needed
import matplotlib.pyplot as plt
import numpy as np

from .atomic import atomic_write_bytes
from .rundir import MEANS_PNG, METRICS, SCORE_PNG, SIZE_PNG, RunDir, read_metrics


_KEYS = ("generation", "generation_best", "best", "mean", "nodes", "env_steps")  # the keys every row is plotted by


def plot_run(run: str | os.PathLike[str], out: str | os.PathLike[str] | None = None) -> list[Path]:
    """Write score.png, population_means.png and tree_size.png (into RUN/plots by default); returns their paths."""
    run = Path(run)
    rows = read_metrics(run)
    if not rows:
        raise ValueError(f"{run}: no {METRICS} rows to plot (is this a run folder?)")
    for line, row in enumerate(rows, 1):  # one line naming the row, not a KeyError from deep in the plotting
        missing = [k for k in _KEYS if k not in row] if isinstance(row, dict) else ["a JSON object"]
        if missing:
            raise ValueError(f"{run / METRICS}: line {line}: expected a row with {', '.join(_KEYS)}, "
                             f"got no {missing[0]}")
    out_dir = Path(out) if out else RunDir(run).plots
    out_dir.mkdir(parents=True, exist_ok=True)
    gen = np.array([r["generation"] for r in rows])
    growth_at = [r["generation"] for r in rows if r.get("grew")]
    sizes_after = [r.get("nodes_after", r["nodes"]) for r in rows if r.get("grew")]
    written = []

    fig, ax = plt.subplots(figsize=(9, 4.5))
    ax.plot(gen, [r["generation_best"] for r in rows], lw=0.8, alpha=0.5, label="best of generation")
    ax.plot(gen, [np.nan if r["best"] is None else r["best"] for r in rows], lw=1.6,  # None: a search just began
            label="best so far (this search)")
    checked = [(r["generation"], r["confirmed"]) for r in rows if "confirmed" in r]
    if checked:
        ax.scatter(*zip(*checked), marker="x", color="tab:red", zorder=3,
                   label="best re-scored on fresh episodes (target check)")
    for g, n in zip(growth_at, sizes_after):
        ax.axvline(g, color="grey", ls=":", lw=1)
        ax.annotate(f"{n} nodes", (g, 1.0), xycoords=("data", "axes fraction"), ha="left", va="top", fontsize=8,
                    color="grey")
    plays = _plays(rows)
    for k, (first, last, nodes) in enumerate(plays):  # a race of sizes: which size each stretch of rows trained
        ax.axvspan(first, last + 1, color="tab:green" if k % 2 else "tab:purple", alpha=0.07, lw=0)
        ax.annotate(f"{nodes}", (first, 0.0), xycoords=("data", "axes fraction"), ha="left", va="bottom",
                    fontsize=7, color="grey")
    what = "shaded: a race's plays, labelled with their tree size" if plays else \
        "dotted: growth, labelled with the new node count"
    ax.set(xlabel="generation", ylabel="fitness (summed reward)", title=f"{run.name}: score over generations ({what})")
    ax.legend(loc="lower right")
    ax.grid(alpha=0.3)
    written.append(_save(fig, out_dir / SCORE_PNG))

    fig, ax = plt.subplots(figsize=(7, 4.5))
    means = np.array([r["mean"] for r in rows])
    ax.hist(means, bins=40, orientation="horizontal", log=True, color="tab:blue", alpha=0.8)
    ax.set(xlabel="populations (log scale)", ylabel="population mean fitness",
           title=f"{run.name}: histogram of population means")
    ax.grid(alpha=0.3)
    written.append(_save(fig, out_dir / MEANS_PNG))

    fig, ax = plt.subplots(figsize=(9, 3.5))
    ax.step(gen, [r["nodes"] for r in rows], where="post", label="nodes")
    ax.set(xlabel="generation", ylabel="nodes", title=f"{run.name}: tree size")
    steps_ax = ax.secondary_xaxis("top", functions=_interp(gen, np.array([r["env_steps"] for r in rows])))
    steps_ax.set_xlabel("env steps")
    ax.grid(alpha=0.3)
    written.append(_save(fig, out_dir / SIZE_PNG))
    return written


def _plays(rows: list[dict]) -> list[tuple[int, int, int]]:
    """A race's metrics (rows with "contestant", treevo.race) as (first, last generation, tree size) per play."""
    plays: list[tuple[int, int, int]] = []
    for r in rows:
        if "contestant" not in r:
            return []
        if plays and plays[-1][2] == r["contestant"]:
            plays[-1] = (plays[-1][0], r["generation"], r["contestant"])
        else:
            plays.append((r["generation"], r["generation"], r["contestant"]))
    return plays


def _interp(x: np.ndarray, y: np.ndarray):
    y = y.astype(float)
    if len(x) < 2:
        return (lambda v: v, lambda v: v)
    return (lambda v: np.interp(v, x, y), lambda v: np.interp(v, y, x))


def _save(fig, path: Path) -> Path:
    fig.tight_layout()
    png = io.BytesIO()
    fig.savefig(png, format="png", dpi=110)
    plt.close(fig)
    atomic_write_bytes(path, png.getvalue())
    return path
