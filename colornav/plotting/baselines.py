"""`colornav plot-baselines DIR`: the agents' learning curves from a `colornav baseline` folder.

One panel per measure (collisions, and captures when the episodes had attractive objects) per
1000 iterations against iterations of experience. Each agent is one colour: its median over
seeds as a line, and the band between the lowest and highest seed (with the few seeds a
baseline run uses, the full range says more than an interval estimate would). Dashed lines mark
the target rates of the summary's "experience to reach" columns.
"""

from __future__ import annotations

import io
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np
from matplotlib.figure import Figure
from numpy.typing import NDArray

from colornav.run import rundir
from colornav.store import atomic

FIGURE = "baselines.png"
COLOURS = {
    "paper": "tab:blue",
    "random": "0.45",
    "braitenberg": "tab:orange",
    "ppo": "tab:green",
    "ppo-tuned": "tab:red",
    "trained": "tab:purple",
}
# Agents often sit on the same line (0 collisions): distinct dashes keep each one visible.
STYLES = {
    "paper": "-",
    "random": "-",
    "braitenberg": (0, (5, 2)),
    "ppo": (0, (1, 1.5)),
    "ppo-tuned": (0, (4, 1.5)),
    "trained": (0, (3, 1, 1, 1)),
}
DPI = 150


class BaselinePlotError(Exception):
    """Not a (complete) baseline folder, or nothing to draw; one line."""


def read_curves(run_dir: Path) -> tuple[dict[str, Any], list[dict[str, str]]]:
    """(summary.json, rows of curves.csv) of a complete baseline folder."""
    run_dir = Path(run_dir)
    if not run_dir.is_dir():
        raise BaselinePlotError(f"{run_dir}: no such folder")
    if not rundir.is_complete(run_dir):
        raise BaselinePlotError(f"{run_dir}: not a complete baseline folder (no {rundir.DONE})")
    try:
        meta = rundir.read_json(run_dir / rundir.META)
        summary = rundir.read_json(run_dir / "summary.json")
        rows = rundir.read_csv(run_dir / "curves.csv")
    except rundir.RunDirError as exc:
        raise BaselinePlotError(str(exc)) from None
    if meta.get("kind") != "baseline":
        raise BaselinePlotError(
            f"{run_dir}: not a baseline folder (use `colornav plot` for a training run)"
        )
    if not rows:
        raise BaselinePlotError(f"{run_dir / 'curves.csv'}: no rows")
    return summary, rows


def agent_curves(
    rows: Sequence[dict[str, str]], agent: str, what: str
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """(experience at each window end, (seeds, windows) rates per 1000) of one agent."""
    by_seed: dict[str, list[tuple[int, float]]] = {}
    for r in rows:
        if r["agent"] == agent:
            by_seed.setdefault(r["seed"], []).append((int(r["step"]), float(r[f"{what}_per_1000"])))
    if not by_seed:
        raise BaselinePlotError(f"curves.csv: no rows for agent '{agent}'")
    lengths = {len(v) for v in by_seed.values()}
    n = min(lengths)  # every seed has the same windows; guard against a hand-edited file
    steps = np.array([s for s, _ in next(iter(by_seed.values()))[:n]], dtype=np.float64)
    rates = np.array([[v for _, v in pts[:n]] for pts in by_seed.values()], dtype=np.float64)
    return steps, rates


def plot_baselines(run_dir: Path, out_dir: Path | None = None) -> Path:
    """Draw the comparison figure; write it atomically to OUT (default RUN_DIR/plots)."""
    run_dir = Path(run_dir)
    summary, rows = read_curves(run_dir)
    agents = [str(a) for a in summary.get("agents", [])]
    measures = [("collisions", "collisions / 1000 it.")]
    if summary.get("has_targets"):
        measures.append(("captures", "captures / 1000 it."))
    targets = summary.get("targets", {})
    fig = Figure(figsize=(6.0 * len(measures), 4.2), layout="constrained")
    axes = fig.subplots(1, len(measures), squeeze=False)[0]
    for ax, (what, label) in zip(axes, measures, strict=True):
        for agent in agents:
            steps, rates = agent_curves(rows, agent, what)
            colour = COLOURS.get(agent)
            n = rates.shape[0]
            ax.plot(
                steps,
                np.median(rates, axis=0),
                color=colour,
                ls=STYLES.get(agent, "-"),
                lw=1.8,
                label=f"{agent} ({n})",
            )
            if n > 1:
                lo, hi = rates.min(axis=0), rates.max(axis=0)
                ax.fill_between(steps, lo, hi, color=colour, alpha=0.18, lw=0)
        target = targets.get(f"{what}_per_1000") if isinstance(targets, dict) else None
        if target is not None:
            ax.axhline(float(target), color="k", ls=":", lw=0.8, label=f"target {target:g}")
        ax.set_xlabel("iterations of experience")
        ax.set_ylabel(label)
        # A little below 0, so that a curve lying at 0 (no collisions) is not hidden by the axis.
        ax.set_ylim(bottom=-0.025 * ax.get_ylim()[1])
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8, title="agent (seeds)", title_fontsize=8)
    scenario = str(summary.get("scenario") or run_dir.name)
    window = summary.get("window")
    fig.suptitle(
        f"{scenario}: median over seeds, band = lowest to highest seed (windows of {window} it.)",
        fontsize=10,
    )
    out = Path(out_dir) if out_dir is not None else run_dir / "plots"
    out.mkdir(parents=True, exist_ok=True)
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=DPI)
    path = out / FIGURE
    atomic.atomic_write_bytes(path, buf.getvalue())
    return path
