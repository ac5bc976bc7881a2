"""The tornado figure of `colornav sensitivity` (one-at-a-time +-50%), from its plain data.

One panel per outcome; one row per factor, the factor with the largest effect on top. Each row
has two bars from 0: the median per-seed difference from the default brain with the factor at
its low end (-50%) and at its high end (+50%), each with its 95% bootstrap interval as an error
bar. A bar drawn solid has an interval that excludes 0 (over 3 or more seeds, as
`colornav.reproduce.outcomes.detected`); hatched: not.
"""

from __future__ import annotations

import io
import math
from pathlib import Path
from typing import Any

from matplotlib.figure import Figure

from colornav.store import atomic

LEVELS = {"low": ("-50%", "#3b6fb6"), "high": ("+50%", "#d9822b")}


def _finite(x: float) -> float:
    return x if math.isfinite(x) else 0.0


def draw_tornado(data: dict[str, Any], stem: Path) -> list[Path]:
    """Draw `data` (sensitivity.json's content) to `stem`.png and `stem`.pdf; return the paths."""
    outs = data["outcomes"]
    factors = data["factors"]
    rows = {(r["factor"], r["level"], r["outcome"]): r for r in data["oat"]}
    cols = 2
    nrows = max(1, math.ceil(len(outs) / cols))
    fig = Figure(figsize=(7.2, 2.2 + 0.32 * len(factors) * nrows), layout="constrained")
    axes = fig.subplots(nrows, cols, squeeze=False)
    for k, ax in enumerate(axes.flat):
        if k >= len(outs):
            ax.set_visible(False)
            continue
        o = outs[k]["name"]

        def span(name: str, o: str = o) -> float:
            return max(
                abs(_finite(rows[(name, lv, o)]["diff"])) if (name, lv, o) in rows else 0.0
                for lv in LEVELS
            )

        order = sorted(factors, key=span)  # largest effect on top
        for y, name in enumerate(order):
            for j, (lv, (text, colour)) in enumerate(LEVELS.items()):
                r = rows.get((name, lv, o))
                if r is None or not math.isfinite(r["diff"]):
                    continue
                hit = r["n"] >= 3 and (r["ci_low"] > 0 or r["ci_high"] < 0)
                yy = y + (0.2 if j == 0 else -0.2)
                ax.barh(
                    yy,
                    r["diff"],
                    height=0.38,
                    color=colour if hit else "white",
                    edgecolor=colour,
                    hatch=None if hit else "////",
                    linewidth=0.8,
                    label=text if y == 0 else None,
                )
                if math.isfinite(r["ci_low"]) and math.isfinite(r["ci_high"]):
                    ax.errorbar(
                        r["diff"],
                        yy,
                        xerr=[[r["diff"] - r["ci_low"]], [r["ci_high"] - r["diff"]]],
                        fmt="none",
                        ecolor="black",
                        elinewidth=0.7,
                        capsize=2,
                    )
        # bars stick to their base, so an effect that ends at the data limit would touch the
        # frame: let the margins apply on both sides
        ax.use_sticky_edges = False
        ax.margins(x=0.06)
        ax.axvline(0.0, color="black", linewidth=0.8)
        ax.set_yticks(range(len(order)), [factors[n]["label"] for n in order], fontsize=7)
        better = outs[k]["better"]
        ax.set_xlabel(f"difference from default ({better} is better)", fontsize=7)
        ax.set_title(outs[k]["label"], fontsize=8)
        ax.tick_params(axis="x", labelsize=7)
        ax.grid(axis="x", linewidth=0.3, alpha=0.5)
    handles, labels = axes.flat[0].get_legend_handles_labels()
    n = len(data["oat_seeds"])
    fig.suptitle(
        f"One at a time, {n} seeds: median per-seed difference, 95% bootstrap CI "
        "(solid: the CI excludes 0, >= 3 seeds)",
        fontsize=8,
    )
    if handles:
        fig.legend(handles, labels, loc="outside lower center", ncols=2, fontsize=7)
    paths = []
    for fmt, dpi in (("png", 200), ("pdf", None)):
        buf = io.BytesIO()
        # no creation date: the same data give the same bytes
        meta = {"CreationDate": None} if fmt == "pdf" else {}
        fig.savefig(buf, format=fmt, dpi=dpi, metadata=meta)
        path = stem.with_suffix(f".{fmt}")
        path.parent.mkdir(parents=True, exist_ok=True)
        atomic.atomic_write_bytes(path, buf.getvalue())
        paths.append(path)
    return paths
