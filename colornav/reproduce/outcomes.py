"""Per-seed outcomes and paired effect sizes shared by `colornav audit` and `colornav sensitivity`.

Both tools run brains that differ from the reproduction's `main` variant in a few fields, as
ordinary reproduce jobs (`colornav.reproduce.study.run_reproduce_job`, through the sweep engine),
and compare them seed by seed on a small, fixed set of outcomes read from the raw job records
(not from the claims, whose metrics change independently):

- `corridor_collisions`: collisions per 1000 iterations in the last pass of the first training
  scenario (the corridors);
- `transfer_ratio`: collisions of the trained brain / of its untrained control, summed over the
  transfer test's stages (NaN when the control never collides);
- `target_captures`: captures per 1000 iterations of the trained brain in the targets test;
- `nearest_first`: the share of the spatial test's arrangements with two or more targets in
  which the trained brain's first capture is the target nearest its start (no capture counts as
  not nearest-first).

A paired comparison (`paired`) takes two per-seed series: the Wilcoxon signed-rank test of the
per-seed differences (`scipy.stats.wilcoxon`, two-sided, exact for small samples) and the median
difference with its percentile bootstrap interval (`scipy.stats.bootstrap`, seeded).
"""

from __future__ import annotations

import hashlib
import json
import math
import os
import warnings
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any, NamedTuple

import numpy as np
from scipy import stats

from colornav import __version__
from colornav.reproduce.study import Variant, make_jobs, read_records, run_reproduce_job
from colornav.run import rundir
from colornav.store import atomic
from colornav.sweep import run_jobs

RESAMPLES = 4000
BOOT_SEED = 20240605  # the protocol's bootstrap seed: same values, same interval
CONFIDENCE = 0.95
MIN_SEEDS = 3  # pairs needed before an interval can call an effect


@dataclass(frozen=True)
class Outcome:
    name: str
    label: str
    better: str  # "lower" or "higher": which direction is the learned ability


OUTCOMES: tuple[Outcome, ...] = (
    Outcome("corridor_collisions", "collisions/1000, last corridor pass", "lower"),
    Outcome("transfer_ratio", "transfer collisions, trained/control", "lower"),
    Outcome("target_captures", "captures/1000, targets test (trained)", "higher"),
    Outcome("nearest_first", "nearest-first share, spatial test", "higher"),
)
NAMES = tuple(o.name for o in OUTCOMES)


def _sum(entries: Sequence[dict[str, Any]], who: str, key: str) -> float:
    return float(sum(e[who][key] for e in entries))


def outcomes(record: dict[str, Any]) -> dict[str, float]:
    """The outcomes (`OUTCOMES`) of one reproduce job record; NaN where a test is missing."""
    out = dict.fromkeys(NAMES, math.nan)
    train = record["train"]
    if train:
        corridor = [p for p in train if p["scenario"] == train[0]["scenario"]]
        last = corridor[-1]
        out["corridor_collisions"] = 1000.0 * last["collisions"] / max(last["iterations"], 1)
    tests = record["tests"]
    if tests.get("transfer"):
        control = _sum(tests["transfer"], "control", "collisions")
        if control > 0:
            out["transfer_ratio"] = _sum(tests["transfer"], "trained", "collisions") / control
    if tests.get("targets"):
        t = tests["targets"]
        out["target_captures"] = (
            1000.0 * _sum(t, "trained", "captures") / max(_sum(t, "trained", "iterations"), 1.0)
        )
    several = [e for e in tests.get("spatial", []) if e["targets"] >= 2]
    if several:
        hits = [
            bool(e["trained"]["capture_order"]) and e["trained"]["capture_order"][0] == e["nearest"]
            for e in several
        ]
        out["nearest_first"] = float(np.mean(hits))
    return out


DIGEST = "behaviour_sha256"  # per seed beside the outcomes: see behaviour_digest


def behaviour_digest(record: dict[str, Any]) -> str:
    """SHA-256 of everything a job measured (every pass's counts, captures and test rows; not
    its timing or name): two brains with the same digest behaved identically in every pass."""
    text = json.dumps({"train": record["train"], "tests": record["tests"]}, sort_keys=True)
    return hashlib.sha256(text.encode("utf-8")).hexdigest()


class Paired(NamedTuple):
    """Other minus base, seed by seed (seeds where either is NaN left out)."""

    n: int
    base: float  # median of the base series
    other: float  # median of the other series
    diff: float  # median of the per-seed differences
    ci_low: float
    ci_high: float
    p: float  # Wilcoxon signed-rank, two-sided (1.0 when every difference is 0)
    identical: bool  # every per-seed value the same (not merely the medians)


def paired(base: Sequence[float], other: Sequence[float]) -> Paired:
    """The paired effect of `other` against `base` (same seeds, same order)."""
    b, o = np.asarray(base, dtype=np.float64), np.asarray(other, dtype=np.float64)
    if b.shape != o.shape:
        raise ValueError(f"paired series differ in length: {b.size} and {o.size}")
    ok = np.isfinite(b) & np.isfinite(o)
    b, o = b[ok], o[ok]
    d = o - b
    nan = math.nan
    if d.size == 0:
        return Paired(0, nan, nan, nan, nan, nan, nan, False)
    med = float(np.median(d))
    if d.size == 1 or np.all(d == d[0]):
        low = high = med  # every resample has this median
    else:
        res = stats.bootstrap(
            (d,),
            np.median,
            n_resamples=RESAMPLES,
            confidence_level=CONFIDENCE,
            method="percentile",
            rng=np.random.default_rng(BOOT_SEED),
        )
        low, high = float(res.confidence_interval.low), float(res.confidence_interval.high)
    if np.count_nonzero(d) == 0:
        p = 1.0
    else:
        with warnings.catch_warnings():  # ties or zeros: scipy notes it switches method
            warnings.simplefilter("ignore")
            p = float(stats.wilcoxon(d, alternative="two-sided").pvalue)
    same = bool(np.count_nonzero(d) == 0 and ok.all())
    return Paired(int(d.size), float(np.median(b)), float(np.median(o)), med, low, high, p, same)


def detected(p: Paired) -> bool:
    """An effect: the 95% interval of the median difference excludes 0.

    By the interval, as the reproduction's verdicts. The signed-rank p is reported beside it
    and not required: with n seeds its smallest two-sided value is 2 / 2^n (0.125 at 4 seeds,
    0.031 at 6), so below 6 seeds no p could reach 0.05 whatever the effect. Fewer than
    `MIN_SEEDS` pairs decide nothing (the interval of one or two values is no interval).
    """
    return p.n >= MIN_SEEDS and (p.ci_low > 0 or p.ci_high < 0)


# --------------------------------------------------------------------------- running variants


class Sweep(NamedTuple):
    """How to run the jobs: the sweep engine's options."""

    workers: int | None = None
    scheduler: str | None = None
    progress: bool = True


def run_variants(
    vs: Sequence[Variant], seeds: list[int], out: Path, quick: bool, how: Sweep
) -> tuple[dict[str, dict[int, dict[str, Any]]], dict[str, Any]]:
    """Run (or reuse) every (variant, seed) as a reproduce job in `out/runs/`; return
    ({variant: {seed: outcomes}}, {"jobs", "computed_jobs", "failed"})."""
    jobs = make_jobs(list(vs), seeds, out, quick)
    results = run_jobs(
        jobs,
        workers=how.workers,
        scheduler=how.scheduler,
        progress=how.progress,
        fn=run_reproduce_job,
    )
    records = read_records(jobs)
    table = {
        name: {int(r["seed"]): {**outcomes(r), DIGEST: behaviour_digest(r)} for r in recs}
        for name, recs in records.items()
    }
    failed = [f"{r['job']['job_id']}: {r.get('error')}" for r in results if r["status"] != "ok"]
    # the jobs' own CPU seconds (records since cpu_s was added): what sizes a full run
    cpu = [float(r["cpu_s"]) for recs in records.values() for r in recs if "cpu_s" in r]
    info = {
        "jobs": len(jobs),
        "computed_jobs": sum(1 for r in results if not r.get("reused")),
        "failed": failed,
        "cpu_s_measured_jobs": len(cpu),
        "cpu_s_per_job_median": float(np.median(cpu)) if cpu else math.nan,
        # every job's CPU, reused ones included: the cost of the whole folder from scratch
        "cpu_s_total": float(sum(cpu)),
    }
    return table, info


def series(table: dict[int, dict[str, Any]], seeds: list[int], name: str) -> list[float]:
    """One outcome over `seeds` (NaN for a seed whose job did not finish)."""
    return [float(table.get(s, {}).get(name, math.nan)) for s in seeds]


def same_behaviour(
    a: dict[int, dict[str, Any]], b: dict[int, dict[str, Any]], seeds: list[int]
) -> bool:
    """Every seed finished in both and behaved identically (`behaviour_digest`)."""
    return all(s in a and s in b and a[s][DIGEST] == b[s][DIGEST] for s in seeds)


def write_run_files(out: Path, command: str, config: dict[str, Any]) -> None:
    """command.txt and config.json: what traces the folder's numbers back to how they were made."""
    atomic.atomic_write_text(out / "command.txt", command + "\n")
    meta = {
        **config,
        "git": rundir.git_revision(),
        "colornav_version": __version__,
        "written": rundir.timestamp(),
        "cpus": len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else None,
    }
    atomic.atomic_write_json(out / "config.json", meta)


def json_safe(obj: Any) -> Any:
    """`obj` with every NaN or infinite float as None (JSON has neither)."""
    if isinstance(obj, float):
        return obj if math.isfinite(obj) else None
    if isinstance(obj, dict):
        return {k: json_safe(v) for k, v in obj.items()}
    if isinstance(obj, list | tuple):
        return [json_safe(v) for v in obj]
    return obj


def fmt(x: float) -> str:
    return "n/a" if not math.isfinite(x) else f"{x:.3g}"
