"""Sweeps: the grid of scenarios x seeds x `--set` values, one job per point, run on Dask.

This module is the public face (docs/sweeps.md): parsing of `--seeds` / `--set`, the grid
(`build_jobs`), the engine's entry point (`run_jobs`, implemented in `colornav.sweep.engine`, which
imports Dask lazily: Dask is an optional extra) and `summary.csv`. One job, its id and the job
function `run_job` are in `colornav.sweep.job` and re-exported here.

The job id is a stable hash of (scenario hash, seed, overrides): editing the scenario file, a
seed or a value gives a new run folder; rerunning the same command finds the old ones.
"""

from __future__ import annotations

import itertools
import json
import math
from collections import Counter
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from colornav.brain.params import switch_preset
from colornav.run import rundir
from colornav.scenario import ScenarioError, apply_overrides, load_scenario, parse_override
from colornav.store import atomic
from colornav.sweep.engine import run_jobs  # Dask is imported when it runs
from colornav.sweep.job import (
    AGENT_PREFIXES,
    FAULT_ENV,
    JOB_JSON,
    METRIC_COLUMNS,
    RUNS,
    Job,
    Value,
    completed_record,
    make_job,
    make_job_id,
    read_attempts,
    read_record,
    record_failure,
    run_job,
)

__all__ = [
    "FAULT_ENV",
    "JOB_JSON",
    "METRIC_COLUMNS",
    "RUNS",
    "SUMMARY",
    "Job",
    "SeedsError",
    "SweepError",
    "build_jobs",
    "completed_record",
    "make_job",
    "make_job_id",
    "parameters",
    "parse_seeds",
    "parse_set",
    "record_failure",
    "run_job",
    "run_jobs",
    "summary_columns",
    "write_summary",
]

SUMMARY = "summary.csv"
SWEEP_JSON = "sweep.json"


class SweepError(Exception):
    """Bad sweep input (seeds, --set, scenario); the message is one line naming the culprit."""


class SeedsError(SweepError, ValueError):
    """A bad `--seeds` value (a SweepError for the sweep, a ValueError for the studies)."""


# --------------------------------------------------------------------------- parsing


MAX_SEED = 2**64 - 1  # the scenario's bound on a seed
MAX_SEEDS = 100_000  # seeds in one sweep: each is a training; more is a typo, not a plan


def parse_seeds(text: str, option: str = "--seeds") -> list[int]:
    """`N` -> 0..N-1; `A:B` -> A..B-1; `3,8,11` or `0:5,10` -> that list (no duplicates).

    The one reader of seed lists: every command's --seeds goes through it (the studies first
    take their set names and their own N, `colornav.reproduce.plan.resolve_seeds`). Raises
    SeedsError, one line `OPTION TEXT: problem` (`option` names the option, e.g. --oat-seeds).
    """
    text = text.strip()
    shown = f"{option} {text if len(text) <= 40 else text[:37] + '...'}"
    items = [t.strip() for t in text.split(",")]
    try:
        if len(items) == 1 and ":" not in items[0]:
            n = int(items[0])
            if n < 1:
                raise SeedsError(f"{shown}: a seed count must be at least 1")
            if n > MAX_SEEDS:
                raise SeedsError(f"{shown}: more than {MAX_SEEDS:,} seeds")
            return list(range(n))
        seeds: list[int] = []
        for item in items:
            if ":" in item:
                a, b = (int(x) for x in item.split(":"))
                if b <= a:
                    raise SeedsError(f"{shown}: empty range {item} (A:B means A..B-1)")
                if b - a + len(seeds) > MAX_SEEDS:
                    raise SeedsError(f"{shown}: more than {MAX_SEEDS:,} seeds")
                seeds.extend(range(a, b))
            else:
                seeds.append(int(item))
            if len(seeds) > MAX_SEEDS:
                raise SeedsError(f"{shown}: more than {MAX_SEEDS:,} seeds")
    except SeedsError:
        raise  # itself a ValueError: its own message, not the generic one below
    except ValueError:  # also int() of a 5,000-digit number
        raise SeedsError(f"{shown}: expected N, A:B or a comma list like 0:5,9") from None
    if min(seeds) < 0:
        raise SeedsError(f"{shown}: seeds must be >= 0")
    if max(seeds) > MAX_SEED:
        raise SeedsError(f"{shown}: seeds must be <= {MAX_SEED} (2**64 - 1)")
    dup = sorted(k for k, c in Counter(seeds).items() if c > 1)
    if dup:
        raise SeedsError(f"{shown}: seed {dup[0]} listed twice")
    return seeds


def split_values(text: str) -> list[str]:
    """Split `0.2,0.4` or `[40, 30],[20, 20]` at the commas outside brackets and quotes."""
    items, depth, quote, start = [], 0, "", 0
    for i, ch in enumerate(text):
        if quote:
            quote = "" if ch == quote else quote
        elif ch in "'\"":
            quote = ch
        elif ch in "[{":
            depth += 1
        elif ch in "]}":
            depth -= 1
        elif ch == "," and depth == 0:
            items.append(text[start:i])
            start = i + 1
    items.append(text[start:])
    return [t.strip() for t in items]


def parse_set(text: str) -> tuple[str, list[Value]]:
    """`brain.eta=0.2,0.4` -> ("brain.eta", [0.2, 0.4]).

    Each value is read as YAML by the scenario module (as `colornav train --set` reads it), so
    `12` is an int, `0.2` a float, `true`, `null`, `[40, 30]` what they say.
    """

    path, eq, values = text.partition("=")
    path = path.strip()
    if not eq or not path or not values.strip():
        raise SweepError(f"--set {text}: expected PATH=V1[,V2...], e.g. brain.eta=0.2,0.4")
    parsed: list[Value] = []
    for raw in split_values(values):
        try:
            _, v = parse_override(f"{path}={raw}")
            json.dumps(v, allow_nan=False)  # the job id hashes it: it must be plain data
        except ScenarioError as exc:
            raise SweepError(_first_problem(exc)) from None
        except ValueError:
            raise SweepError(f"--set {path}={raw}: not a finite value") from None
        if any(json.dumps(v) == json.dumps(p) for p in parsed):
            raise SweepError(f"--set {text}: value {raw} listed twice")
        parsed.append(v)
    return path, parsed


# --------------------------------------------------------------------------- grid


def _first_problem(exc: Exception) -> str:
    problems = getattr(exc, "problems", None)
    return problems[0] if problems else str(exc)


def _read_scenario(path: Path | str) -> Any:
    try:
        return load_scenario(path)
    except ScenarioError as exc:
        raise SweepError(_first_problem(exc)) from None


def _check_setting(s: Any, setting: tuple[tuple[str, Value], ...], where: str) -> None:
    """Refuse (SweepError) a setting that scenario `s` (read from `where`) cannot take."""
    for path, value in setting:  # one by one first, so the message names the culprit
        try:
            changed = apply_overrides(s, {path: value})
        except ScenarioError as exc:
            raise SweepError(f"{_first_problem(exc)} ({where})") from None
        if path == "brain.preset" and changed.brain != switch_preset(s.brain, value):
            # A resolved brain block lists every field, so an override of the preset name
            # alone would relabel the runs without changing a parameter.
            raise SweepError(
                f"--set brain.preset={value}: the override would rename the preset without "
                f"changing its parameters ({where}); sweep the parameters themselves, or "
                "give one scenario file per preset"
            )
    try:
        apply_overrides(s, dict(setting))
    except ScenarioError as exc:
        combo = " ".join(f"{p}={v}" for p, v in setting)
        raise SweepError(f"{_first_problem(exc)} ({where}, with {combo})") from None


def build_jobs(
    scenarios: Sequence[Path | str],
    seeds: Sequence[int],
    sets: Sequence[tuple[str, Sequence[Value]]],
    out_dir: Path | str,
    eval_scenario: Path | str | None = None,
    iterations_scale: float = 1.0,
) -> list[Job]:
    """The grid, scenario-major then setting then seed; every combination validated first.

    `iterations_scale` multiplies every stage's iterations of the training and the evaluation
    (as `colornav train --iterations-scale`); it is part of each job's identity and folder name.
    Raises SweepError (one line) for an unreadable scenario, a duplicate --set path, a value
    that `apply_overrides` rejects or a scale that is not a finite number > 0, before any job
    runs.
    """
    if not (iterations_scale > 0 and math.isfinite(iterations_scale)):
        raise SweepError(
            f"--iterations-scale: must be a finite number > 0 (got {iterations_scale})"
        )

    paths = [p for p, _ in sets]
    dup = sorted({p for p in paths if paths.count(p) > 1})
    if dup:
        raise SweepError(f"--set {dup[0]}: given twice (put all values in one --set)")
    if not seeds:
        raise SweepError("--seeds: no seeds")
    settings = [
        tuple(zip(paths, combo, strict=True)) for combo in itertools.product(*(v for _, v in sets))
    ]

    ev = None
    if eval_scenario is not None:
        ev = _read_scenario(eval_scenario)
        for setting in settings:
            agent = tuple(o for o in setting if o[0].startswith(AGENT_PREFIXES))
            _check_setting(ev, agent, str(eval_scenario))

    jobs = []
    for src in scenarios:
        s = _read_scenario(src)
        for setting in settings:
            _check_setting(s, setting, str(src))
            for seed in seeds:
                ev_src = None if eval_scenario is None else str(eval_scenario)
                job = make_job(s, seed, out_dir, setting, str(src), ev, ev_src, iterations_scale)
                jobs.append(job)
    ids = [j.job_id for j in jobs]
    if len(set(ids)) != len(ids):
        raise SweepError("the same scenario is listed twice (two jobs would share a run folder)")
    return jobs


# --------------------------------------------------------------------------- summary


TAIL_COLUMNS = ("status", "attempts", "error", "run_dir")


def parameters(jobs: Sequence[Job]) -> list[str]:
    """The --set paths of a sweep, in the order given."""
    return list(dict.fromkeys(k for j in jobs for k, _ in j.overrides))


def summary_columns(jobs: Sequence[Job]) -> list[str]:
    return ["job_id", "scenario", "seed", *parameters(jobs), *METRIC_COLUMNS, *TAIL_COLUMNS]


def _cell(value: Value) -> Any:
    if value is None:
        return ""
    return json.dumps(value) if isinstance(value, list | dict) else value


def write_summary(
    out_dir: Path | str, jobs: Sequence[Job], records: Sequence[dict[str, Any] | None] | None = None
) -> Path:
    """Write DIR/summary.csv atomically: one row per job, in job order.

    Without `records` (or where one is None) the job's job.json is read; a job with none yet is
    listed as `pending`.
    """
    cols = summary_columns(jobs)
    lines = [rundir.csv_line(cols)]
    for n, job in enumerate(jobs):
        rec = records[n] if records is not None else None
        rec = rec if rec is not None else read_record(job)
        row: dict[str, Any] = {c: "" for c in cols}
        row.update(job_id=job.job_id, scenario=job.scenario_name, seed=job.seed)
        row.update({k: _cell(v) for k, v in job.overrides})
        if rec is None:
            row.update(
                status="pending", attempts=read_attempts(job), run_dir=f"{RUNS}/{job.job_id}"
            )
        else:
            row.update(rec.get("metrics") or {})
            row.update(
                status=rec["status"],
                attempts=rec["attempts"],
                error=rec.get("error") or "",
                run_dir=rec["run_dir"],
            )
        lines.append(rundir.csv_line([row[c] for c in cols]))
    path = Path(out_dir) / SUMMARY
    path.parent.mkdir(parents=True, exist_ok=True)
    atomic.atomic_write_text(path, "".join(lines))
    return path
