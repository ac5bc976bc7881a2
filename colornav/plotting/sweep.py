"""`colornav plot-sweep DIR`: learning curves over seeds and a table of final metrics per setting.

A *setting* is one scenario with one value for every `--set` parameter; its seeds are the
replicates. For every setting the curves show, at each metrics window of training, the median
over seeds of collisions (and captures) per 1000 iterations, with a 95% band:

- `bootstrap` (default): a percentile bootstrap interval of the median (resample the seeds with
  replacement, take the median, 2.5th-97.5th percentile of those medians): how well the median
  is known. It narrows as seeds are added.
- `percentile`: the 2.5th-97.5th percentile of the seeds themselves: how much seeds differ.

The table gives the same median and bootstrap interval for each final metric of summary.csv.
Only jobs with status `ok` count; the table says how many seeds each setting has and how many
failed. The bootstrap uses a fixed seed, so the same sweep always gives the same pictures.
"""

from __future__ import annotations

import csv
import io
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from matplotlib.figure import Figure
from numpy.typing import NDArray

from colornav.plotting.runs import merge_short_windows
from colornav.run import rundir
from colornav.store import atomic
from colornav.sweep import METRIC_COLUMNS, SUMMARY
from colornav.sweep.naming import short_names

BANDS = ("bootstrap", "percentile")
N_BOOT = 2000
LEVEL = 0.95
CURVES = (("collisions", "collisions / 1000 it."), ("captures", "captures / 1000 it."))
# The table in markdown (the CSV has every metric of summary.csv).
TABLE_METRICS = (
    "train_first_collisions_per_1000",
    "train_last_collisions_per_1000",
    "train_first_captures_per_1000",
    "train_last_captures_per_1000",
    "eval_trained_collisions_per_1000",
    "eval_control_collisions_per_1000",
    "eval_trained_captures_per_1000",
    "eval_control_captures_per_1000",
)


class SweepPlotError(Exception):
    """The folder is not a sweep folder, or holds nothing to plot; one line."""


@dataclass
class Setting:
    scenario: str
    values: tuple[str, ...]
    rows: list[dict[str, str]] = field(default_factory=list)  # status ok
    failed: int = 0

    def label(self, params: Sequence[str]) -> str:
        names = short_names(params)
        parts = [f"{p}={v}" for p, v in zip(names, self.values, strict=True)]
        return ", ".join([self.scenario, *parts])


def median_ci(
    values: NDArray[np.float64], band: str = "bootstrap", level: float = LEVEL, seed: int = 0
) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
    """(median, low, high) over axis 0 (the seeds) of a (seeds, points) array; see the module."""
    if band not in BANDS:
        raise ValueError(f"band must be one of {', '.join(BANDS)} (got {band!r})")
    v = np.asarray(values, dtype=np.float64)
    med = np.median(v, axis=0)
    q = 100 * np.array([(1 - level) / 2, (1 + level) / 2])
    if band == "percentile" or v.shape[0] < 2:
        lo, hi = np.percentile(v, q, axis=0)
        return med, lo, hi
    rng = np.random.default_rng(seed)
    idx = rng.integers(0, v.shape[0], size=(N_BOOT, v.shape[0]))
    lo, hi = np.empty(v.shape[1:]), np.empty(v.shape[1:])
    step = max(1, 4_000_000 // (N_BOOT * v.shape[0]))  # bound the resample array's memory
    for a in range(0, v.shape[1], step):
        boot = np.median(v[idx, a : a + step], axis=1)
        lo[a : a + step], hi[a : a + step] = np.percentile(boot, q, axis=0)
    return med, lo, hi


def read_summary(out_dir: Path) -> tuple[list[str], list[Setting]]:
    """(the --set parameters, the settings in order of first appearance) of a sweep folder."""
    path = Path(out_dir) / SUMMARY
    try:
        with open(path, encoding="utf-8", newline="") as f:
            reader = csv.DictReader(f)
            cols = list(reader.fieldnames or [])
            rows = list(reader)
    except FileNotFoundError:
        raise SweepPlotError(
            f"{path}: missing (run `colornav sweep ... --out {out_dir}`)"
        ) from None
    if "seed" not in cols or METRIC_COLUMNS[0] not in cols:
        raise SweepPlotError(f"{path}: not a colornav sweep summary (unexpected columns)")
    params = cols[cols.index("seed") + 1 : cols.index(METRIC_COLUMNS[0])]
    settings: dict[tuple[str, ...], Setting] = {}
    for r in rows:
        values = tuple(r[p] for p in params)
        s = settings.setdefault((r["scenario"], *values), Setting(r["scenario"], values))
        if r["status"] == "ok":
            s.rows.append(r)
        else:
            s.failed += 1
    return params, list(settings.values())


def curves(out_dir: Path, setting: Setting, what: str) -> tuple[NDArray[np.float64], NDArray]:
    """(global iteration at each window end, (seeds, windows) rates per 1000) of one setting."""
    xs, ys = [], []
    for r in setting.rows:
        try:
            rows = rundir.read_csv(Path(out_dir) / r["run_dir"] / rundir.METRICS)
        except rundir.RunDirError as exc:
            raise SweepPlotError(str(exc)) from None
        size = int(rundir.read_meta(Path(out_dir) / r["run_dir"]).get("window", 0))
        # As in `colornav plot`: a pass's short last window joins the one before it, so a
        # 600-iteration pass in windows of 500 is one point, not a 500 + 100 zigzag.
        windows = merge_short_windows([w for w in rows if w["kind"] == "window"], size)
        xs.append(np.array([int(w["global_iteration"]) for w in windows]))
        ys.append(np.array([1000 * int(w[what]) / int(w["iterations"]) for w in windows]))
    if not xs:
        return np.zeros(0), np.zeros((0, 0))
    n = min(len(x) for x in xs)  # same curriculum: same windows; guard against a short one
    if any(not np.array_equal(x[:n], xs[0][:n]) for x in xs):
        raise SweepPlotError(f"{setting.scenario}: seeds of one setting have different windows")
    return xs[0][:n].astype(np.float64), np.stack([y[:n] for y in ys])


def control_level(setting: Setting, what: str) -> float | None:
    """The median over a setting's seeds of its untrained control's eval rate of `what`
    (collisions or captures per 1000, summary.csv's eval_control_* column); None without one."""
    column = f"eval_control_{what}_per_1000"
    values = [float(r[column]) for r in setting.rows if r.get(column) not in (None, "")]
    return float(np.median(values)) if values else None


def stage_starts(run_dir: Path) -> list[tuple[int, str]]:
    """(global iteration where the stage's first pass begins, stage name) of a run."""
    try:
        rows = [r for r in rundir.read_csv(run_dir / rundir.METRICS) if r["kind"] == "pass"]
    except rundir.RunDirError as exc:
        raise SweepPlotError(str(exc)) from None
    out, seen = [], set()
    for r in rows:
        if r["stage_index"] not in seen:
            seen.add(r["stage_index"])
            out.append((int(r["global_iteration"]) - int(r["iterations"]), r["stage"]))
    return out


def plot_curves(
    out_dir: Path, dest: Path, params: list[str], settings: list[Setting], band: str
) -> Path:
    fig = Figure(figsize=(9, 7), layout="constrained")
    axes = fig.subplots(len(CURVES), 1, sharex=True)
    drew_control = False
    for ax, (what, ylabel) in zip(axes, CURVES, strict=True):
        for k, s in enumerate(settings):
            x, y = curves(out_dir, s, what)
            if not len(x):
                continue
            med, lo, hi = median_ci(y, band)
            color = f"C{k % 10}"
            label = f"{s.label(params)} (n={y.shape[0]})"
            if len(x) == 1:  # one window: a point with its interval, a band would not show
                err = [med - lo, hi - med]
                ax.errorbar(x, med, yerr=err, color=color, marker="o", capsize=4, label=label)
                continue
            marker = "o" if len(x) <= 20 else None
            ax.plot(x, med, color=color, lw=1.5, marker=marker, ms=3, label=label)
            ax.fill_between(x, lo, hi, color=color, alpha=0.2, lw=0)
            level = control_level(s, what)
            if level is not None:  # the untrained control's eval, learning off: a flat line
                ax.axhline(level, color=color, ls="--", lw=1.0)
                drew_control = True
        ax.set_ylabel(ylabel)
        ax.grid(alpha=0.3)
    scenarios = {s.scenario for s in settings if s.rows}
    if len(scenarios) == 1:  # one curriculum: mark where each stage begins
        first = next(s for s in settings if s.rows).rows[0]
        for x0, name in stage_starts(out_dir / first["run_dir"]):
            for ax in axes:
                ax.axvline(x0, color="0.6", lw=0.8, ls=":")
            axes[0].annotate(
                name,
                (x0, 1),
                xycoords=("data", "axes fraction"),
                fontsize="x-small",
                rotation=90,
                va="top",
                ha="right",
                color="0.4",
            )
    title = f"median over seeds, 95% {band} band"
    if drew_control:
        title += "; dashed: the untrained control's eval (learning off), median over seeds"
    axes[0].set_title(title, fontsize="medium")
    axes[-1].set_xlabel("training iteration")
    axes[0].legend(fontsize="small", loc="upper right")
    path = dest / "curves.png"
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=120)
    atomic.atomic_write_bytes(path, buf.getvalue())
    return path


def final_table(params: list[str], settings: list[Setting]) -> tuple[str, str]:
    """(markdown, CSV) of median [95% bootstrap interval] of every final metric per setting."""
    head = ["scenario", *params, "seeds", "failed"]
    csv_lines = [
        rundir.csv_line(
            head + [f"{m}_{k}" for m in METRIC_COLUMNS for k in ("median", "ci_low", "ci_high")]
        )
    ]
    md = [
        "| " + " | ".join(head + list(TABLE_METRICS)) + " |",
        "|" + "---|" * (len(head) + len(TABLE_METRICS)),
    ]
    for s in settings:
        stats: dict[str, tuple[float, float, float] | None] = {}
        for m in METRIC_COLUMNS:
            vals = [float(r[m]) for r in s.rows if r.get(m, "") != ""]
            if vals:
                med, lo, hi = median_ci(np.array(vals)[:, None])
                stats[m] = (float(med[0]), float(lo[0]), float(hi[0]))
            else:
                stats[m] = None
        first = [s.scenario, *s.values, len(s.rows), s.failed]
        cells: list[object] = list(first)
        for m in METRIC_COLUMNS:
            st = stats[m]
            cells += list(st) if st else ["", "", ""]
        csv_lines.append(rundir.csv_line(cells))
        shown = [
            f"{st[0]:.3g} [{st[1]:.3g}, {st[2]:.3g}]" if (st := stats[m]) else "n/a"
            for m in TABLE_METRICS
        ]
        md.append("| " + " | ".join([*map(str, first), *shown]) + " |")
    note = (
        "Median over seeds [95% percentile-bootstrap interval of the median]; rates per 1000 "
        "iterations. `train_first`/`train_last`: first and last training pass of the curriculum; "
        "`eval_trained`: the final brain with learning off; `eval_control`: the untrained brain."
    )
    return "\n".join(["# Final metrics per setting", "", note, "", *md, ""]), "".join(csv_lines)


def plot_sweep(
    out_dir: Path | str, dest: Path | str | None = None, band: str = "bootstrap"
) -> list[Path]:
    """Write curves.png, final_metrics.md and final_metrics.csv (into DIR/plots by default)."""
    out_dir = Path(out_dir)
    if band not in BANDS:
        raise SweepPlotError(f"--band {band}: expected one of {', '.join(BANDS)}")
    params, settings = read_summary(out_dir)
    if not any(s.rows for s in settings):
        raise SweepPlotError(f"{out_dir / SUMMARY}: no finished job (status ok) to plot")
    target = Path(dest) if dest is not None else out_dir / "plots"
    target.mkdir(parents=True, exist_ok=True)
    png = plot_curves(out_dir, target, params, settings, band)
    md, table = final_table(params, settings)
    atomic.atomic_write_text(target / "final_metrics.md", md)
    atomic.atomic_write_text(target / "final_metrics.csv", table)
    return [png, target / "final_metrics.md", target / "final_metrics.csv"]
