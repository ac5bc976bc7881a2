"""`colornav sensitivity`: one-at-a-time +-50% and a Latin hypercube over the model's numbers.

The factors (`FACTORS`) are the paper's section-IV numbers and the robot's geometry: eq. (3)'s
gain phi (the paper's varphi, listed with sigma) and loss sigma, e(0), eta, eq. (5)'s slope
alpha, eq. (6)'s tanh slope, l (neurons per column, also the width of eq. (9)'s neighbourhood),
the sensor window m, r (the first-layer actuator neurons of eqs. (6)-(7); the paper leaves its
value open, colornav's default is 11), and from the scenario's robot block the sensor range and
the disc radius. Each factor's range is [0.5, 1.5] x its nominal value (the `main` variant's
brain, the first training scenario's robot); integers are rounded half up; the radius cannot go
below the robot's speed (the scenario refuses a robot that moves further than its radius per
iteration), so its low end is the speed.

- **One at a time** (OAT): each factor at its low and its high end, the others nominal, against
  the `main` variant, paired by seed (`colornav.reproduce.outcomes.paired`); drawn as a tornado.
- **Latin hypercube**: `scipy.stats.qmc.LatinHypercube` (seeded) points over the ranges, each
  run on the LHS seeds; Spearman's rank correlation of each factor with each outcome's
  per-point median over seeds (`scipy.stats.spearmanr`).

Every brain is an ordinary reproduce job (`colornav.reproduce.study.run_reproduce_job`) of the
sweep engine, in OUT/runs/: a rerun reuses finished jobs, a cluster runs them unchanged. OUT also
holds sensitivity.json (every number), oat.csv, lhs.csv, tornado.png / .pdf, sensitivity.md,
command.txt and config.json.
"""

from __future__ import annotations

import csv
import dataclasses
import io
import math
import time
import warnings
from pathlib import Path
from typing import Any, NamedTuple

import numpy as np
from scipy import stats
from scipy.stats import qmc

from colornav.brain.params import preset_params
from colornav.plotting.sensitivity import draw_tornado
from colornav.reproduce.outcomes import (
    NAMES,
    OUTCOMES,
    Paired,
    Sweep,
    detected,
    fmt,
    json_safe,
    paired,
    run_variants,
    series,
    write_run_files,
)
from colornav.reproduce.plan import load_protocol, resolve_seeds
from colornav.reproduce.study import Variant, variants
from colornav.scenario import load_scenario
from colornav.store import atomic

LHS_SEED = 20261217
LOW, HIGH = 0.5, 1.5


class Factor(NamedTuple):
    name: str
    label: str
    where: str  # "brain" (a BrainParams field) or "robot" (a key of the robot block)
    key: str
    integer: bool = False


FACTORS: tuple[Factor, ...] = (
    Factor("phi", "phi (eq. 3 gain)", "brain", "gain"),
    Factor("sigma", "sigma (eq. 3 loss)", "brain", "loss"),
    Factor("e0", "e(0)", "brain", "e0"),
    Factor("eta", "eta (learning rate)", "brain", "eta"),
    Factor("alpha", "alpha (eq. 5 slope)", "brain", "alpha"),
    Factor("tanh_slope", "tanh slope (eq. 6)", "brain", "tanh_slope"),
    Factor("l", "l (neurons per column)", "brain", "neurons", True),
    Factor("window", "m (sensor window)", "brain", "window", True),
    Factor("range", "sensor range", "robot", "sensors.range"),
    Factor("radius", "robot radius", "robot", "radius"),
    Factor("r", "r (actuator neurons)", "brain", "actuators", True),
)


class Range(NamedTuple):
    nominal: float
    low: float
    high: float


def _round(f: Factor, x: float) -> float | int:
    return int(math.floor(x + 0.5)) if f.integer else float(x)


def ranges(main: Variant) -> dict[str, Range]:
    """Each factor's nominal value and [low, high] for the `main` variant."""
    block = dict(main.brain)
    brain = preset_params(str(block.pop("preset", "default")), **block)
    robot = load_scenario(main.train[0]).robot
    out = {}
    for f in FACTORS:
        if f.where == "brain":
            nominal = float(getattr(brain, f.key))
        else:
            obj: Any = robot
            for part in f.key.split("."):
                obj = getattr(obj, part)
            nominal = float(obj)
        low, high = _round(f, LOW * nominal), _round(f, HIGH * nominal)
        if f.key == "radius":
            low = max(low, float(robot.speed))  # speed <= radius (the schema's rule)
        out[f.name] = Range(nominal, float(low), float(high))
    return out


def _variant(main: Variant, name: str, values: dict[str, float]) -> Variant:
    by = {f.name: f for f in FACTORS}
    brain = dict(main.brain)
    robot = dict(main.robot)
    for k, x in values.items():
        f = by[k]
        (brain if f.where == "brain" else robot)[f.key] = _round(f, x)
    return dataclasses.replace(main, name=name, label=name, brain=brain, robot=robot)


def lhs_points(rs: dict[str, Range], points: int, seed: int = LHS_SEED) -> list[dict[str, float]]:
    """`points` Latin-hypercube points over the factors' ranges (integers rounded)."""
    names = [f.name for f in FACTORS]
    unit = qmc.LatinHypercube(d=len(names), rng=np.random.default_rng(seed)).random(points)
    lo = np.array([rs[n].low for n in names])
    hi = np.array([rs[n].high for n in names])
    scaled = qmc.scale(unit, lo, hi)
    by = {f.name: f for f in FACTORS}
    return [{n: float(_round(by[n], x)) for n, x in zip(names, row, strict=True)} for row in scaled]


class Size(NamedTuple):
    oat_seeds: str = "10"
    lhs_points: int = 50
    lhs_seeds: str = "10"


QUICK = Size("2", 8, "2")  # --quick: with stages at a tenth of their length


def sensitivity(
    size: Size = Size(),
    out: Path = Path("results/sensitivity"),
    quick: bool = False,
    how: Sweep = Sweep(),
    protocol: Path | None = None,
    command: str = "colornav sensitivity",
    factors: str | None = None,
) -> Path:
    """Run (or resume) the OAT analysis and the Latin hypercube; returns OUT/sensitivity.md."""
    plan = load_protocol(protocol) if protocol is not None else load_protocol()
    base = {v.name: v for v in variants("default", None, plan)}
    if "main" not in base:
        raise ValueError(f"{plan.path}: the sensitivity analysis needs the variant main")
    main = base["main"]
    chosen = _select(factors)
    oat_label, oat_seeds = resolve_seeds(size.oat_seeds, plan, "--oat-seeds")
    lhs_label, lhs_seeds = resolve_seeds(size.lhs_seeds, plan, "--lhs-seeds")
    rs = ranges(main)
    pts = lhs_points(rs, size.lhs_points) if size.lhs_points > 0 else []
    out.mkdir(parents=True, exist_ok=True)
    write_run_files(
        out,
        command,
        {
            "tool": "sensitivity",
            "oat_seeds": oat_seeds,
            "lhs_seeds": lhs_seeds,
            "lhs_points": size.lhs_points,
            "lhs_seed": LHS_SEED,
            "quick": quick,
            "factors": chosen,
            "protocol": {"path": plan.path, "sha256": plan.sha256},
        },
    )
    oat_vs = [main] + [
        _variant(main, f"sens-{n}-{level}", {n: getattr(rs[n], level)})
        for n in chosen
        for level in ("low", "high")
    ]
    lhs_vs = [_variant(main, f"lhs-{i:03d}", p) for i, p in enumerate(pts)]
    t0 = time.perf_counter()
    oat, info_oat = run_variants(oat_vs, oat_seeds, out, quick, how)
    t1 = time.perf_counter()
    lhs, info_lhs = run_variants(lhs_vs, lhs_seeds, out, quick, how) if lhs_vs else ({}, {})
    t2 = time.perf_counter()

    oat_rows = []
    for n in chosen:
        for level in ("low", "high"):
            mine = oat.get(f"sens-{n}-{level}", {})
            for o in NAMES:
                p = paired(series(oat.get("main", {}), oat_seeds, o), series(mine, oat_seeds, o))
                oat_rows.append(
                    {
                        "factor": n,
                        "level": level,
                        "value": getattr(rs[n], level),
                        "outcome": o,
                        **p._asdict(),
                    }
                )
    lhs_rows = [
        {"point": i, **pts[i], "seed": s, **lhs.get(f"lhs-{i:03d}", {}).get(s, {})}
        for i in range(len(pts))
        for s in lhs_seeds
    ]
    data = {
        "quick": quick,
        "oat_seeds": oat_seeds,
        "oat_seed_set": oat_label,
        "lhs_seeds": lhs_seeds,
        "lhs_seed_set": lhs_label,
        "lhs_seed": LHS_SEED,
        "factors": {
            f.name: {"label": f.label, "where": f.where, "key": f.key, **rs[f.name]._asdict()}
            for f in FACTORS
            if f.name in chosen
        },
        "outcomes": [dataclasses.asdict(o) for o in OUTCOMES],
        "oat": oat_rows,
        "lhs_points": pts,
        "lhs": lhs_rows,
        "spearman": _spearman(pts, lhs, lhs_seeds),
        "oat_per_seed": {k: {str(s): v for s, v in t.items()} for k, t in oat.items()},
        "wall_s": {"oat": t1 - t0, "lhs": t2 - t1},
        "jobs": info_oat.get("jobs", 0) + info_lhs.get("jobs", 0),
        "computed_jobs": info_oat.get("computed_jobs", 0) + info_lhs.get("computed_jobs", 0),
        "failed": info_oat.get("failed", []) + info_lhs.get("failed", []),
        "cpu_s_per_job_median": {
            "oat": info_oat.get("cpu_s_per_job_median", math.nan),
            "lhs": info_lhs.get("cpu_s_per_job_median", math.nan),
        },
        "cpu_s_total": {
            "oat": info_oat.get("cpu_s_total", 0.0),
            "lhs": info_lhs.get("cpu_s_total", 0.0),
        },
    }
    atomic.atomic_write_json(out / "sensitivity.json", json_safe(data))
    atomic.atomic_write_text(out / "oat.csv", _csv(oat_rows))
    atomic.atomic_write_text(out / "lhs.csv", _csv(lhs_rows))
    draw_tornado(data, out / "tornado")
    path = out / "sensitivity.md"
    atomic.atomic_write_text(path, sensitivity_markdown(data))
    return path


def _select(factors: str | None) -> list[str]:
    names = [f.name for f in FACTORS]
    if not factors:
        return names
    chosen = [s.strip() for s in factors.split(",") if s.strip()]
    bad = [c for c in chosen if c not in names]
    if bad:
        raise ValueError(f"--factors {factors}: unknown factor {bad[0]} ({', '.join(names)})")
    return [n for n in names if n in chosen]


def _spearman(
    pts: list[dict[str, float]], lhs: dict[str, dict[int, dict[str, Any]]], seeds: list[int]
) -> dict[str, dict[str, dict[str, float]]]:
    """{factor: {outcome: {rho, p}}} over the points' per-point median outcomes."""
    if len(pts) < 3:
        return {}
    med = {
        o: np.array(
            [
                np.nanmedian(series(lhs.get(f"lhs-{i:03d}", {}), seeds, o) or [math.nan])
                for i in range(len(pts))
            ]
        )
        for o in NAMES
    }
    out: dict[str, dict[str, dict[str, float]]] = {}
    for f in FACTORS:
        x = np.array([p[f.name] for p in pts])
        out[f.name] = {}
        for o in NAMES:
            y = med[o]
            ok = np.isfinite(y)
            rho = p = math.nan
            if ok.sum() >= 3 and np.ptp(x[ok]) > 0 and np.ptp(y[ok]) > 0:
                with warnings.catch_warnings():
                    warnings.simplefilter("ignore")
                    res = stats.spearmanr(x[ok], y[ok])
                rho, p = float(res.statistic), float(res.pvalue)
            out[f.name][o] = {"rho": rho, "p": p, "points": int(ok.sum())}
    return out


def _csv(rows: list[dict[str, Any]]) -> str:
    buf = io.StringIO()
    if rows:
        keys = list(dict.fromkeys(k for r in rows for k in r))
        w = csv.DictWriter(buf, keys, lineterminator="\n")
        w.writeheader()
        w.writerows(rows)
    return buf.getvalue()


def _cpu_line(data: dict[str, Any]) -> str:
    """The jobs' own CPU (median per job, total): what sizes the run on another machine."""
    med, tot = data["cpu_s_per_job_median"], data.get("cpu_s_total", {})
    return "; ".join(
        f"{part} median CPU per job {fmt(med.get(part, math.nan))} s, "
        f"{tot.get(part, math.nan):.0f} CPU s in all"
        for part in ("oat", "lhs")
    )


def sensitivity_markdown(data: dict[str, Any]) -> str:
    outs = data["outcomes"]
    seeds = data["oat_seeds"]
    lines = [
        "# Sensitivity",
        "",
        f"One at a time: seeds {data['oat_seed_set']} ({len(seeds)}: "
        f"{', '.join(map(str, seeds))}); Latin hypercube: {len(data['lhs_points'])} points x "
        f"seeds {data['lhs_seed_set']} ({len(data['lhs_seeds'])}), LHS seed {data['lhs_seed']}"
        + ("; **quick mode**" if data["quick"] else "")
        + f". {data['computed_jobs']} of {data['jobs']} jobs computed now, "
        f"{data['wall_s']['oat']:.0f} s (OAT) + {data['wall_s']['lhs']:.0f} s (LHS) wall; "
        + _cpu_line(data)
        + ".",
        "",
        "![tornado](tornado.png)",
        "",
        "One at a time: the median over seeds of the per-seed difference from the default "
        "brain, with its 95% bootstrap interval (**\\***: the interval excludes 0) and the "
        "Wilcoxon signed-rank p.",
        "",
        "| factor | nominal | level | value | " + " | ".join(o["label"] for o in outs) + " |",
        "|" + "---|" * (4 + len(outs)),
    ]
    by = {(r["factor"], r["level"], r["outcome"]): r for r in data["oat"]}
    for name, f in data["factors"].items():
        for level in ("low", "high"):
            cells = []
            for o in outs:
                r = by.get((name, level, o["name"]))
                if r is None:
                    cells.append("")
                    continue
                hit = detected(Paired(**{k: r[k] for k in Paired._fields}))
                cells.append(
                    f"{fmt(r['diff'])} [{fmt(r['ci_low'])}, {fmt(r['ci_high'])}] p={fmt(r['p'])}"
                    + (" **\\***" if hit else "")
                )
            lines.append(
                f"| {f['label']} | {fmt(f['nominal'])} | {level} | {fmt(f[level])} | "
                + " | ".join(cells)
                + " |"
            )
    if data["spearman"]:
        lines += [
            "",
            "Latin hypercube: Spearman's rho of each factor with each outcome's per-point "
            "median over seeds (p in brackets).",
            "",
            "| factor | " + " | ".join(o["label"] for o in outs) + " |",
            "|" + "---|" * (1 + len(outs)),
        ]
        for name, per in data["spearman"].items():
            cells = [f"{fmt(per[o['name']]['rho'])} ({fmt(per[o['name']]['p'])})" for o in outs]
            lines.append(f"| {name} | " + " | ".join(cells) + " |")
    if data["failed"]:
        lines += ["", "**Failed jobs:**", *[f"- {f}" for f in data["failed"]]]
    return "\n".join(lines) + "\n"
