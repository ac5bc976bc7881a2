"""Figures of the reproduction report: trajectories like the paper's Fig. 6/7, and per-claim plots.

Trajectories are those of the first seed (seed 0) of the main variant, drawn with
`colornav.plotting.runs.draw_pass` (objects in their class hues, the trajectory as a black line,
collisions as open circles, captures as black dots, the robot as a semicircle). Per-claim plots
show every seed's value (dots), the median with its 95% bootstrap interval (bar) and the
threshold (dashed line); the trained brain is drawn in the attractive class's hue, the control
in grey.
"""

from __future__ import annotations

import textwrap
from pathlib import Path
from typing import Any

import numpy as np
from matplotlib.figure import Figure

from colornav.plotting.runs import draw_pass, hue_of, legend_handles, plural, save_figure
from colornav.plotting.scene import edge_colour
from colornav.reproduce.claims import Claim, bootstrap
from colornav.run.rundir import safe_name
from colornav.scenario import Scenario, parse_scenario
from colornav.store.npz import load_npz
from colornav.sweep import RUNS

FIGURES = "figures"
CONTROL_GREY = (0.55, 0.55, 0.55)


def _traj(out: Path, job_id: str, name: str) -> dict[str, np.ndarray] | None:
    path = out / RUNS / job_id / "traj" / f"{safe_name(name)}.npz"
    return load_npz(path) if path.is_file() else None


def _panels(
    out: Path,
    items: list[tuple[Scenario, Any, dict[str, np.ndarray], str]],
    title: str,
    path: Path,
    ncols: int,
) -> Path:
    n = len(items)
    rows = (n + ncols - 1) // ncols
    w, h = items[0][1].world.size
    panel = 4.0
    fig = Figure(figsize=(panel * ncols, rows * panel * h / w + 1.4), layout="constrained")
    axes = fig.subplots(rows, ncols, squeeze=False).ravel()
    for ax, (sc, st, traj, label) in zip(axes, items, strict=False):
        draw_pass(ax, sc, st, traj)
        ax.set_title(
            f"{label}: {plural(len(traj['collision_iterations']), 'collision')}, "
            f"{plural(len(traj['capture_iterations']), 'capture')}",
            fontsize=8,
        )
    for ax in axes[n:]:
        ax.set_visible(False)
    fig.legend(
        handles=legend_handles(items[-1][0], items[-1][1]),
        loc="outside lower center",
        ncol=4,
        fontsize=7,
        frameon=False,
    )
    fig.suptitle(title, fontsize=10)
    return save_figure(fig, path)


def trajectory_figures(out: Path, record: dict[str, Any], spec: dict[str, Any]) -> dict[str, str]:
    """Fig. 6 a-c (corridors), Fig. 6 d (targets) and Fig. 7 (spatial) of one seed."""
    job = record["job_id"]
    figs: dict[str, str] = {}
    train = [parse_scenario(t, "train") for t in spec["train"]]
    passes = record["train"]
    first_sc = passes[0]["scenario"]
    corridor = [p for p in passes if p["scenario"] == first_sc]
    picks = sorted({0, len(corridor) // 2, len(corridor) - 1})
    by_name = {s.name: s for s in train}

    def item(p: dict[str, Any], label: str) -> tuple[Scenario, Any, dict, str] | None:
        sc = by_name[p["scenario"]]
        tr = _traj(out, job, f"train_{sc.name}_{p['stage']}_p{p['pass']}")
        return None if tr is None else (sc, sc.stage(p["stage"]), tr, label)

    names = "abc"
    items = [
        item(corridor[i], f"({names[k]}) {corridor[i]['stage']} pass {corridor[i]['pass']}")
        for k, i in enumerate(picks)
    ]
    got = [i for i in items if i is not None]
    if got:
        path = _panels(
            out,
            got,
            "Obstacle avoidance learning (cf. paper Fig. 6 a-c), seed 0",
            out / FIGURES / "fig6abc_corridors.png",
            len(got),
        )
        figs["corridors"] = str(path.relative_to(out))
    later = [p for p in passes if p["scenario"] != first_sc]
    got = [i for i in (item(p, f"(d) {p['stage']} pass {p['pass']}") for p in later) if i]
    if got:
        path = _panels(
            out,
            got,
            "Target seeking learning (cf. paper Fig. 6 d), seed 0",
            out / FIGURES / "fig6d_targets.png",
            len(got),
        )
        figs["targets"] = str(path.relative_to(out))
    if "spatial" in spec["tests"]:
        sc = parse_scenario(spec["tests"]["spatial"], "spatial")
        for who in ("trained", "control"):
            got = []
            for st in sc.curriculum:
                tr = _traj(out, job, f"spatial_{who}_{st.name}")
                if tr is not None:
                    got.append((sc, st, tr, f"{st.name} ({who})"))
            if got:
                path = _panels(
                    out,
                    got,
                    f"Spatial discrimination (cf. paper Fig. 7), {who}, seed 0",
                    out / FIGURES / f"fig7_spatial_{who}.png",
                    len(got),
                )
                figs["spatial" if who == "trained" else "spatial-control"] = str(
                    path.relative_to(out)
                )
    return figs


def claim_figure(out: Path, claim: Claim, colour: tuple[float, float, float]) -> str:
    """Per-seed values, median with 95% interval and threshold of one claim."""
    series: list[tuple[str, list[float], tuple[float, float, float]]] = [
        ("claim metric", claim.per_seed, colour)
    ]
    for key in ("first", "last", "trained", "control"):
        v = claim.extra.get(key)
        if isinstance(v, list) and v:
            series.append((key, v, CONTROL_GREY if key in ("control", "first") else colour))
    fig = Figure(figsize=(2.2 + 1.3 * len(series), 3.2), layout="constrained")
    axes = fig.subplots(1, 2, width_ratios=[1, max(len(series) - 1, 1)], squeeze=False)[0]
    rng = np.random.default_rng(0)  # jitter only
    for ax, group in ((axes[0], series[:1]), (axes[1], series[1:])):
        if not group:
            ax.set_visible(False)
            continue
        for i, (_label, vals, col) in enumerate(group):
            v = np.asarray(vals, dtype=float)
            finite = np.where(np.isfinite(v), v, np.nan)
            ax.scatter(i + rng.uniform(-0.15, 0.15, v.size), finite, s=12, color=col, alpha=0.7)
            med, lo, hi = (
                (claim.value, claim.ci_low, claim.ci_high) if ax is axes[0] else bootstrap(list(v))
            )
            if np.isfinite(med):
                ax.errorbar(
                    [i + 0.3],
                    [med],
                    yerr=[[max(med - lo, 0)], [max(hi - med, 0)]]
                    if np.isfinite(lo) and np.isfinite(hi)
                    else None,
                    fmt="s",
                    color="k",
                    ms=5,
                    capsize=3,
                )
        ax.set_xticks(range(len(group)), [g[0] for g in group], fontsize=8)
        ax.set_xlim(-0.6, len(group) - 0.4)
        if ax is axes[0]:
            ax.axhline(claim.threshold, ls="--", color="k", lw=0.8)
            ax.set_ylabel(textwrap.fill(claim.metric, 45), fontsize=6)
            ax.set_title(f"{claim.id}: {claim.verdict.upper()}", fontsize=9)
        else:
            ax.set_title("per seed (median, 95% CI)", fontsize=8)
    path = save_figure(fig, out / FIGURES / f"claim_{safe_name(claim.id)}.png")
    return str(path.relative_to(out))


def write_figures(
    out: Path,
    records: dict[str, list[dict[str, Any]]],
    specs: dict[str, Any],
    claims: dict[str, list[Claim]],
) -> dict[str, Any]:
    """Every figure of the report; {claim id: path, "trajectories": {name: path}} (relative)."""
    figs: dict[str, Any] = {}
    main = sorted(records.get("main", []), key=lambda r: r["seed"])
    colour = (0.1, 0.5, 0.1)
    if main:
        sc = parse_scenario(specs["main"]["train"][0], "main")
        colour = edge_colour(hue_of(sc, "attractive", 0.333))
        if main[0]["seed"] == 0:
            figs["trajectories"] = trajectory_figures(out, main[0], specs["main"])
    for c in claims["main"]:
        figs[c.id] = claim_figure(out, c, colour)
    return figs
