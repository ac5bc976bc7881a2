"""Figures of the reproduction report: trajectories like the paper's Fig. 6/7, and per-claim plots.

Trajectories are those of the main variant's *median seed* (`rank_seeds`: seeds ordered by
the last corridor pass's collisions per 1000 iterations, then by the targets test's captures),
drawn with `colornav.plotting.runs.draw_pass` (objects in their class hues, the trajectory as a
black line, collisions as open circles, captures as black dots, the robot as a semicircle); a
gallery shows six seeds spread over that order, best to worst, so that no single seed stands for
the run. Learning curves show the training passes' collisions and captures per 1000 iterations:
the median over seeds with the interquartile band and the 5-95% band. Per-claim plots show every
seed's value (dots), the median with its 95% bootstrap interval (bar) and the threshold (dashed
line) for the trained brain (in the attractive class's hue) and beside it each null (grey).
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


def _per_1000(count: float, iterations: float) -> float:
    return 1000.0 * count / iterations if iterations else float("nan")


def _corridor_passes(record: dict[str, Any]) -> list[dict[str, Any]]:
    passes = record["train"]
    return [p for p in passes if p["scenario"] == passes[0]["scenario"]]


def rank_seeds(records: list[dict[str, Any]]) -> list[dict[str, Any]]:
    """The records best first: fewest collisions per 1000 in the last corridor pass, then most
    captures (trained) in the targets test; ties by seed (so the order is reproducible)."""

    def key(r: dict[str, Any]) -> tuple[float, float, int]:
        last = _corridor_passes(r)[-1]
        coll = _per_1000(last["collisions"], last["iterations"])
        caps = sum(e["trained"]["captures"] for e in r.get("tests", {}).get("targets", []))
        return (coll if np.isfinite(coll) else np.inf, -float(caps), int(r["seed"]))

    return sorted(records, key=key)


def gallery_seeds(records: list[dict[str, Any]], n: int = 6) -> list[dict[str, Any]]:
    """`n` records spread evenly over `rank_seeds`'s order, best and worst included."""
    ranked = rank_seeds(records)
    if len(ranked) <= n:
        return ranked
    picks = np.unique(np.round(np.linspace(0, len(ranked) - 1, n)).astype(int))
    return [ranked[i] for i in picks]


def gallery_figures(
    out: Path, records: list[dict[str, Any]], spec: dict[str, Any]
) -> dict[str, str]:
    """Six seeds side by side: their last corridor pass, and their targets test (trained)."""
    figs: dict[str, str] = {}
    picked = [r for r in gallery_seeds(records) if (out / RUNS / r["job_id"] / "traj").is_dir()]
    if len(picked) < 2:
        return figs
    train = {s.name: s for s in (parse_scenario(t, "train") for t in spec["train"])}
    order = ", ".join(str(r["seed"]) for r in picked)
    corridors = []
    for r in picked:
        p = _corridor_passes(r)[-1]
        sc = train[p["scenario"]]
        tr = _traj(out, r["job_id"], f"train_{sc.name}_{p['stage']}_p{p['pass']}")
        if tr is not None:
            corridors.append((sc, sc.stage(p["stage"]), tr, f"seed {r['seed']}, {p['stage']}"))
    targets = []
    if "targets" in spec["tests"]:
        sc = parse_scenario(spec["tests"]["targets"], "targets")
        for r in picked:
            for st in sc.curriculum:
                tr = _traj(out, r["job_id"], f"targets_trained_{st.name}")
                if tr is not None:
                    targets.append((sc, st, tr, f"seed {r['seed']}, {st.name}"))
    for key, items, what in (
        ("corridors", corridors, f"Last corridor pass of {len(picked)} seeds, best to worst"),
        ("targets", targets, f"Targets test (learning off) of the same {len(picked)} seeds"),
    ):
        if items:
            title = f"{what} (seeds {order})"
            path = _panels(out, items, title, out / FIGURES / f"gallery_{key}.png", 3)
            figs[f"gallery-{key}"] = str(path.relative_to(out))
    return figs


def _pass_rates(records: list[dict[str, Any]], key: str) -> tuple[list[str], np.ndarray]:
    """Pass labels and a (seeds x passes) array of `key` per 1000 iterations (NaN if missing)."""
    labels = [f"{p['stage']}:{p['pass']}" for p in records[0]["train"]]
    rows = []
    for r in records:
        v = [_per_1000(p[key], p["iterations"]) for p in r["train"]]
        rows.append(v[: len(labels)] + [np.nan] * (len(labels) - len(v)))
    return labels, np.asarray(rows, dtype=float)


def learning_curves(
    out: Path, records: dict[str, list[dict[str, Any]]], colour: tuple[float, float, float]
) -> str | None:
    """Training passes of the main variant: median and seed bands; the literal preset's median."""
    main = records.get("main", [])
    if not main:
        return None
    fig = Figure(figsize=(9.0, 5.2), layout="constrained")
    axes = fig.subplots(2, 1, sharex=True)
    for ax, key, what in (
        (axes[0], "collisions", "collisions / 1000 it."),
        (axes[1], "captures", "captures / 1000 it."),
    ):
        labels, v = _pass_rates(main, key)
        x = np.arange(len(labels))
        with np.errstate(all="ignore"):
            q = np.nanpercentile(v, [5, 25, 50, 75, 95], axis=0)
        ax.fill_between(x, q[0], q[4], color=colour, alpha=0.15, lw=0, label="5-95% of seeds")
        ax.fill_between(x, q[1], q[3], color=colour, alpha=0.35, lw=0, label="interquartile")
        ax.plot(x, q[2], color=colour, marker="o", ms=3, label=f"median (n = {len(main)} seeds)")
        lit = records.get("literal", [])
        if lit and len(lit[0]["train"]) == len(labels):
            _, lv = _pass_rates(lit, key)
            with np.errstate(all="ignore"):
                ax.plot(
                    x,
                    np.nanmedian(lv, axis=0),
                    color=CONTROL_GREY,
                    ls="--",
                    label=f"literal preset, median (n = {len(lit)})",
                )
        ax.set_ylabel(what, fontsize=8)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7, frameon=False, loc="upper right")
    axes[1].set_xticks(np.arange(len(labels)), labels, rotation=60, ha="right", fontsize=7)
    axes[1].set_xlabel("training pass (stage:pass), learning on", fontsize=8)
    fig.suptitle("Learning curves over the training curriculum (main variant)", fontsize=10)
    path = save_figure(fig, out / FIGURES / "learning_curves.png")
    return str(path.relative_to(out))


LIFELONG_REFS = (
    ("control", "untrained control (learning off)", (0.55, 0.55, 0.55), ":"),
    ("frozen", "after the protocol's training, learning off", (0.2, 0.3, 0.8), "--"),
    ("random", "random walk", (0.8, 0.3, 0.1), "-."),
    ("braitenberg", "Braitenberg (hue meanings given)", (0.5, 0.2, 0.6), (0, (1, 1))),
)


def lifelong_figure(
    out: Path, records: list[dict[str, Any]], colour: tuple[float, float, float]
) -> str | None:
    """Collisions and captures per 1000 iterations in each bin of the lifelong test: the learner's
    median with seed bands, and the references' medians."""
    entries = [r["tests"]["lifelong"][0] for r in records if "lifelong" in r.get("tests", {})]
    if not entries:
        return None
    first = entries[0]["trained"]
    n_bins, total = first["bins"], first["iterations"]
    width = total / n_bins
    x = (np.arange(n_bins) + 1) * width
    fig = Figure(figsize=(9.0, 5.6), layout="constrained")
    axes = fig.subplots(2, 1, sharex=True)
    for ax, key in ((axes[0], "collisions"), (axes[1], "captures")):
        v = np.asarray([e["trained"][key] for e in entries], dtype=float) * 1000.0 / width
        q = np.percentile(v, [5, 25, 50, 75, 95], axis=0)
        ax.fill_between(x, q[0], q[4], color=colour, alpha=0.15, lw=0, label="5-95% of seeds")
        ax.fill_between(x, q[1], q[3], color=colour, alpha=0.35, lw=0, label="interquartile")
        ax.plot(x, q[2], color=colour, marker="o", ms=3, label="learning on, median")
        for who, label, col, ls in LIFELONG_REFS:
            if all(who in e for e in entries):
                r = np.asarray([e[who][key] for e in entries], dtype=float) * 1000.0 / width
                ax.plot(x, np.median(r, axis=0), color=col, ls=ls, lw=1.2, label=label)
        ax.set_ylabel(f"{key} / 1000 it.", fontsize=8)
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=7, frameon=False, ncol=2, loc="upper right")
    axes[1].set_xlabel(
        f"iterations (end of each of {n_bins} bins of {width:,.0f}; n = {len(entries)} seeds)",
        fontsize=8,
    )
    fig.suptitle("Lifelong learning: paper.yaml walked again and again", fontsize=10)
    path = save_figure(fig, out / FIGURES / "lifelong.png")
    return str(path.relative_to(out))


def trajectory_figures(out: Path, record: dict[str, Any], spec: dict[str, Any]) -> dict[str, str]:
    """Fig. 6 a-c (corridors), Fig. 6 d (targets) and Fig. 7 (spatial) of one seed."""
    job = record["job_id"]
    seed = record["seed"]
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
            f"Obstacle avoidance learning (cf. paper Fig. 6 a-c), median seed {seed}",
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
            f"Target seeking learning (cf. paper Fig. 6 d), median seed {seed}",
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
                    f"Spatial discrimination (cf. paper Fig. 7), {who}, median seed {seed}",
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
    beside = [(n.name, n) for n in claim.nulls if n.per_seed]
    for key in ("first", "last", "trained", "control", "random"):
        v = claim.extra.get(key)
        if isinstance(v, list) and v:
            grey = key in ("control", "first", "random")
            series.append((key, v, CONTROL_GREY if grey else colour))
    first = series[:1] + [(f"null: {name}", n.per_seed, CONTROL_GREY) for name, n in beside]
    fig = Figure(figsize=(2.4 + 0.9 * len(first) + 1.1 * len(series), 3.4), layout="constrained")
    axes = fig.subplots(1, 2, width_ratios=[len(first), max(len(series) - 1, 1)], squeeze=False)[0]
    rng = np.random.default_rng(0)  # jitter only
    nulls = dict(beside)
    for ax, group in ((axes[0], first), (axes[1], series[1:])):
        if not group:
            ax.set_visible(False)
            continue
        for i, (label, vals, col) in enumerate(group):
            v = np.asarray(vals, dtype=float)
            finite = np.where(np.isfinite(v), v, np.nan)
            ax.scatter(i + rng.uniform(-0.15, 0.15, v.size), finite, s=12, color=col, alpha=0.7)
            off = int(
                (~np.isfinite(v)).sum()
            )  # inf / nan seeds have no place on the axis: count them
            if off:
                ax.annotate(
                    f"{off}/{v.size} off\nscale (inf)" if off < v.size else f"all {off}\ninf / n/a",
                    (i, 1.0),
                    xycoords=("data", "axes fraction"),
                    xytext=(0, 2),
                    textcoords="offset points",
                    ha="center",
                    va="bottom",
                    fontsize=6,
                    color="0.3",
                )
            if ax is axes[0] and i == 0:
                med, lo, hi = claim.value, claim.ci_low, claim.ci_high
            elif ax is axes[0]:
                n = nulls[label[len("null: ") :]]
                med, lo, hi = n.value, n.ci_low, n.ci_high
            else:
                med, lo, hi = bootstrap(list(v))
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
        ax.set_xticks(
            range(len(group)),
            [textwrap.fill(g[0], 12) for g in group],
            fontsize=7,
            rotation=0 if len(group) < 4 else 45,
            ha="center" if len(group) < 4 else "right",
        )
        ax.set_xlim(-0.6, len(group) - 0.4)
        if ax is axes[0]:
            ax.axhline(claim.threshold, ls="--", color="k", lw=0.8)
            # the metric's description can run to a paragraph: its first clause names it
            ax.set_ylabel(textwrap.fill(textwrap.shorten(claim.metric, 110), 40), fontsize=6)
            ax.set_title(f"{claim.id}: {claim.verdict.upper()}", fontsize=9, pad=18)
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
        ranked = [r for r in rank_seeds(main) if (out / RUNS / r["job_id"] / "traj").is_dir()]
        if ranked:
            figs["median_seed"] = ranked[(len(ranked) - 1) // 2]["seed"]
            figs["trajectories"] = trajectory_figures(
                out, ranked[(len(ranked) - 1) // 2], specs["main"]
            )
            figs["gallery"] = gallery_figures(out, main, specs["main"])
        curves = learning_curves(out, records, colour)
        if curves:
            figs["learning_curves"] = curves
    life = lifelong_figure(out, records.get("lifelong", []), colour)
    if life:
        figs["lifelong"] = life
    for c in claims["main"]:
        figs[c.id] = claim_figure(out, c, colour)
    return figs
