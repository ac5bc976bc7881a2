"""Sweeps: the grid of scenarios x seeds x `--set` values, one job per point, run on Dask.

A job is one `train` plus the evaluation of its final brain (learning off) against the untrained
control. Its description (`Job`) carries everything it needs, the scenario's YAML text included,
so `run_job(job)` is a plain top-level function that a Dask worker on another host can run with
nothing shared but the output folder. Every job owns `DIR/runs/<job_id>/`; that folder appears
only when the job is complete (trained in `DIR/runs/.tmp/` and moved into place with os.replace),
so a rerun of the same sweep skips finished jobs and recomputes the rest.

The job id is a stable hash of (scenario hash, seed, overrides): editing the scenario file, a
seed or a value gives a new folder; rerunning the same command finds the old ones.

The Dask driver lives in `colornav.sweep_engine` (imported lazily: Dask is an optional extra).
"""

from __future__ import annotations

import hashlib
import itertools
import json
import os
import shutil
import signal
import uuid
from collections.abc import Callable, Sequence
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

from colornav import runio

Value = Any  # a --set value: plain YAML data (number, text, bool, null, list, mapping)
RUNS = "runs"
TMP = ".tmp"
ATTEMPTS = ".attempts"
JOB_JSON = "job.json"
SUMMARY = "summary.csv"
SWEEP_JSON = "sweep.json"
DEFAULT_SEEDS = "0:30"
# Test-only failure injection, read by run_job (see docs/sweeps.md): "ACTION[:SEED],...".
FAULT_ENV = "COLORNAV_SWEEP_FAULT"
# Only these parts of a training override carry over to a named eval scenario: they define the
# agent that was trained (its body and its brain); the rest describes the training environment.
AGENT_PREFIXES = ("robot.", "brain.")


class SweepError(Exception):
    """Bad sweep input (seeds, --set, scenario); the message is one line naming the culprit."""


@dataclass(frozen=True)
class Job:
    """Everything one job needs; plain data, picklable, JSON-able through `to_dict`."""

    job_id: str
    scenario_name: str
    scenario_source: str  # the path the user gave (for people; the text below is what runs)
    scenario_text: str
    scenario_hash: str
    seed: int
    overrides: tuple[tuple[str, Value], ...]  # in --set order
    out_dir: str  # the sweep folder DIR (absolute); the job writes DIR/runs/<job_id>/
    eval_source: str | None = None
    eval_text: str | None = None
    eval_hash: str | None = None

    @property
    def run_dir(self) -> Path:
        return Path(self.out_dir) / RUNS / self.job_id

    def describe(self) -> dict[str, Any]:
        """The description recorded in job.json (scenario text left out: config.yaml has it)."""
        d = asdict(self)
        for k in ("scenario_text", "eval_text"):
            d.pop(k)
        d["overrides"] = {k: v for k, v in self.overrides}
        return d


# --------------------------------------------------------------------------- parsing


def parse_seeds(text: str) -> list[int]:
    """`N` -> 0..N-1; `A:B` -> A..B-1; `3,8,11` or `0:5,10` -> that list (no duplicates)."""
    text = text.strip()
    items = [t.strip() for t in text.split(",")]
    try:
        if len(items) == 1 and ":" not in items[0]:
            n = int(items[0])
            if n < 1:
                raise SweepError(f"--seeds {text}: a seed count must be at least 1")
            return list(range(n))
        seeds: list[int] = []
        for item in items:
            if ":" in item:
                a, b = (int(x) for x in item.split(":"))
                if b <= a:
                    raise SweepError(f"--seeds {text}: empty range {item} (A:B means A..B-1)")
                seeds.extend(range(a, b))
            else:
                seeds.append(int(item))
    except ValueError:
        raise SweepError(f"--seeds {text}: expected N, A:B or a comma list like 0:5,9") from None
    if min(seeds) < 0:
        raise SweepError(f"--seeds {text}: seeds must be >= 0")
    dup = sorted({s for s in seeds if seeds.count(s) > 1})
    if dup:
        raise SweepError(f"--seeds {text}: seed {dup[0]} listed twice")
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
    from colornav.scenario import ScenarioError, parse_override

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


def make_job_id(
    name: str, scenario_hash: str, seed: int, overrides: Sequence[tuple[str, Any]]
) -> str:
    """`<scenario>-s<seed>-<hash>`: readable prefix, the hash decides identity."""
    key = json.dumps(
        {"scenario": scenario_hash, "seed": seed, "overrides": sorted(map(list, overrides))},
        sort_keys=True,
        allow_nan=False,
    )
    digest = hashlib.sha256(key.encode("utf-8")).hexdigest()[:12]
    return f"{runio.safe_name(name)}-s{seed}-{digest}"


def _first_problem(exc: Exception) -> str:
    problems = getattr(exc, "problems", None)
    return problems[0] if problems else str(exc)


def build_jobs(
    scenarios: Sequence[Path | str],
    seeds: Sequence[int],
    sets: Sequence[tuple[str, Sequence[Value]]],
    out_dir: Path | str,
    eval_scenario: Path | str | None = None,
) -> list[Job]:
    """The grid, scenario-major then setting then seed; every combination validated first.

    Raises SweepError (one line) for an unreadable scenario, a duplicate --set path, or a value
    that `apply_overrides` rejects, before any job runs.
    """
    from colornav.brain.params import switch_preset
    from colornav.scenario import (
        ScenarioError,
        apply_overrides,
        dump_scenario_yaml,
        load_scenario,
        scenario_hash,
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
    out = str(Path(out_dir).resolve())

    def read(path: Path | str) -> tuple[str, Any]:
        try:
            s = load_scenario(path)
        except ScenarioError as exc:
            raise SweepError(_first_problem(exc)) from None
        # The resolved scenario (includes inlined) travels with the job: a worker on another
        # host needs no scenario files.
        return dump_scenario_yaml(s), s

    def check(s: Any, setting: tuple[tuple[str, Value], ...], where: str) -> None:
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

    ev_text = ev_hash = None
    if eval_scenario is not None:
        ev_text, ev = read(eval_scenario)
        ev_hash = scenario_hash(ev)
        for setting in settings:
            check(
                ev, tuple(o for o in setting if o[0].startswith(AGENT_PREFIXES)), str(eval_scenario)
            )

    jobs = []
    for src in scenarios:
        text, s = read(src)
        base_hash = scenario_hash(s)
        for setting in settings:
            check(s, setting, str(src))
            for seed in seeds:
                jobs.append(
                    Job(
                        job_id=make_job_id(s.name, base_hash, seed, setting),
                        scenario_name=s.name,
                        scenario_source=str(src),
                        scenario_text=text,
                        scenario_hash=base_hash,
                        seed=int(seed),
                        overrides=setting,
                        out_dir=out,
                        eval_source=None if eval_scenario is None else str(eval_scenario),
                        eval_text=ev_text,
                        eval_hash=ev_hash,
                    )
                )
    ids = [j.job_id for j in jobs]
    if len(set(ids)) != len(ids):
        raise SweepError("the same scenario is listed twice (two jobs would share a run folder)")
    return jobs


# --------------------------------------------------------------------------- the job


def read_record(job: Job) -> dict[str, Any] | None:
    """The job.json of this job's run folder, if there is one and it is readable."""
    try:
        rec = runio.read_json(job.run_dir / JOB_JSON)
    except runio.RunDirError:
        return None
    return rec if rec.get("job", {}).get("job_id") == job.job_id else None


def completed_record(job: Job) -> dict[str, Any] | None:
    """The record of a finished job (trained, evaluated on the same eval scenario), else None."""
    rec = read_record(job)
    if rec is None or rec.get("status") != "ok" or not runio.is_complete(job.run_dir):
        return None
    return rec if rec["job"].get("eval_hash") == job.eval_hash else None


def _attempts_file(job: Job) -> Path:
    return Path(job.out_dir) / RUNS / ATTEMPTS / job.job_id


def read_attempts(job: Job) -> int:
    try:
        return int(_attempts_file(job).read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return 0


def reset_attempts(job: Job) -> None:
    """Start counting this job's attempts afresh (the driver does it before submitting)."""
    _attempts_file(job).unlink(missing_ok=True)
    for stale in (Path(job.out_dir) / RUNS / TMP).glob(f"{job.job_id}-*"):
        # Temp folders of attempts killed earlier; no live attempt of this sweep has one yet.
        shutil.rmtree(stale, ignore_errors=True)


def _bump_attempts(job: Job) -> int:
    path = _attempts_file(job)
    path.parent.mkdir(parents=True, exist_ok=True)
    n = read_attempts(job) + 1
    runio.atomic_write_text(path, f"{n}\n")
    return n


def _inject_fault(job: Job, attempt: int) -> None:
    """Test-only: COLORNAV_SWEEP_FAULT="ACTION[:SEED],..." with ACTION one of raise (every
    attempt), raise-once (first attempt), kill-worker-once (SIGKILL the worker process running the
    first attempt). Without :SEED the action applies to every job."""
    spec = os.environ.get(FAULT_ENV, "")
    for item in filter(None, (x.strip() for x in spec.split(","))):
        action, _, seed = item.partition(":")
        if action not in ("raise", "raise-once", "kill-worker-once"):
            raise ValueError(f"{FAULT_ENV}={spec}: unknown action {action!r}")
        if seed and int(seed) != job.seed:
            continue
        if action == "raise" or (action == "raise-once" and attempt == 1):
            raise RuntimeError(f"injected test fault ({FAULT_ENV}={item}, attempt {attempt})")
        if action == "kill-worker-once" and attempt == 1:
            os.kill(os.getpid(), signal.SIGKILL)


def _move_into_place(trained: Path, final: Path) -> None:
    """Publish a trained folder as the job's run folder, unless a duplicate attempt already did."""
    for _ in range(2):
        if runio.is_complete(final):
            shutil.rmtree(trained, ignore_errors=True)  # an earlier duplicate won; same result
            return
        if final.exists():
            shutil.rmtree(final)  # a failed record or a half-copied folder: never complete
        try:
            os.replace(trained, final)
            return
        except OSError:
            continue  # a concurrent duplicate put its folder there in between; look again
    raise OSError(f"{final}: cannot move the trained run into place")


def _rate(count: float, iterations: float) -> float:
    return 1000.0 * count / iterations if iterations > 0 else 0.0


def training_summary(run_dir: Path) -> dict[str, Any]:
    """First and last pass of the whole curriculum, from metrics.csv's pass rows."""
    rows = [r for r in runio.read_csv(run_dir / runio.METRICS) if r["kind"] == "pass"]
    if not rows:
        raise runio.RunDirError(f"{run_dir / runio.METRICS}: no pass rows")

    def one(r: dict[str, str]) -> dict[str, Any]:
        it = int(r["iterations"])
        return {
            "stage": r["stage"],
            "pass": int(r["pass"]),
            "iterations": it,
            "collisions_per_1000": _rate(int(r["collisions"]), it),
            "captures_per_1000": _rate(int(r["captures"]), it),
        }

    return {"first_pass": one(rows[0]), "last_pass": one(rows[-1]), "passes": len(rows)}


EVAL_KEYS = (
    "collisions_per_1000",
    "captures_per_1000",
    "attractive_contacts",
    "repulsive_contacts",
)


def flat_metrics(train: dict[str, Any], evals: dict[str, Any]) -> dict[str, float]:
    """The final metrics of one job as flat columns (summary.csv, plot-sweep's table)."""
    out: dict[str, float] = {}
    for which in ("first", "last"):
        p = train[f"{which}_pass"]
        out[f"train_{which}_collisions_per_1000"] = p["collisions_per_1000"]
        out[f"train_{which}_captures_per_1000"] = p["captures_per_1000"]
    for who in ("trained", "control"):
        total = evals[who]["total"]
        # Rates over the whole evaluation, not the sum of per-stage rates.
        out[f"eval_{who}_collisions_per_1000"] = _rate(total["collisions"], total["iterations"])
        out[f"eval_{who}_captures_per_1000"] = _rate(total["captures"], total["iterations"])
        out[f"eval_{who}_attractive_contacts"] = total["attractive_contacts"]
        out[f"eval_{who}_repulsive_contacts"] = total["repulsive_contacts"]
        out[f"eval_{who}_cells_visited"] = total["cells_visited"]
    return out


def job_command(job: Job) -> str:
    """What command.txt says created a sweep job's run (the equivalent single training)."""
    sets = "".join(f" --set {k}={v}" for k, v in job.overrides)
    return f"colornav sweep {job.scenario_source} --seeds {job.seed}:{job.seed + 1}{sets}"


def _evaluate(job: Job, run_dir: Path) -> dict[str, Any]:
    """The final brain (learning off) and the untrained control on the eval stages."""
    from colornav.checkpoint import load_brain
    from colornav.evaluate import evaluate
    from colornav.experiment import untrained_brain
    from colornav.scenario import apply_overrides, parse_scenario

    config = run_dir / runio.CONFIG
    trained_scenario = parse_scenario(config.read_text(encoding="utf-8"), str(config))
    target = trained_scenario
    if job.eval_text is not None:
        agent = {k: v for k, v in job.overrides if k.startswith(AGENT_PREFIXES)}
        target = apply_overrides(parse_scenario(job.eval_text, str(job.eval_source)), agent)
    brain = load_brain(run_dir / runio.FINAL_CHECKPOINT)
    # The control is the very brain this training started from, learning nothing.
    control = untrained_brain(trained_scenario, job.seed)
    return {
        "scenario": target.name,
        "trained": evaluate(target, brain, learn=False, seed=job.seed),
        "control": evaluate(target, control, learn=False, seed=job.seed),
    }


def run_job(job: Job) -> dict[str, Any]:
    """Train and evaluate one job into DIR/runs/<job_id>/; return its job.json record.

    Idempotent: a finished job returns its stored record (`"reused": true`) without computing;
    a trained job whose evaluation is missing is only evaluated. Raises on failure, so the
    engine can retry it; `record_failure` then writes the failed record.
    """
    done = completed_record(job)
    if done is not None:
        return {**done, "reused": True}
    attempt = _bump_attempts(job)
    _inject_fault(job, attempt)

    from colornav.experiment import train
    from colornav.scenario import parse_scenario

    base = parse_scenario(job.scenario_text, job.scenario_source)
    final = job.run_dir
    if not runio.is_complete(final):
        tmp = Path(job.out_dir) / RUNS / TMP / f"{job.job_id}-{uuid.uuid4().hex[:8]}"
        tmp.mkdir(parents=True)
        try:
            trained = train(
                base,
                job.seed,
                tmp / "run",
                overrides=dict(job.overrides),  # applied and recorded in meta.json by train
                progress=False,
                handle_signals=False,  # the sweep's client handles signals, not its jobs
                command=job_command(job),
            )
            _move_into_place(Path(trained), final)
        finally:
            shutil.rmtree(tmp, ignore_errors=True)
    train_summary = training_summary(final)
    evals = _evaluate(job, final)
    record = {
        "job": job.describe(),
        "status": "ok",
        "attempts": attempt,
        "error": None,
        "run_dir": f"{RUNS}/{job.job_id}",
        "train": train_summary,
        "eval": evals,
        "metrics": flat_metrics(train_summary, evals),
        "finished": runio.timestamp(),
    }
    runio.atomic_write_json(final / JOB_JSON, record)
    return {**record, "reused": False}


def record_failure(job: Job, error: str, attempts: int, traceback: str | None = None) -> dict:
    """Write (and return) the failed record of a job whose last attempt raised."""
    record = {
        "job": job.describe(),
        "status": "failed",
        "attempts": attempts,
        "error": error,
        "traceback": traceback,
        "run_dir": f"{RUNS}/{job.job_id}",
        "train": None,
        "eval": None,
        "metrics": {},
        "finished": runio.timestamp(),
    }
    job.run_dir.mkdir(parents=True, exist_ok=True)
    runio.atomic_write_json(job.run_dir / JOB_JSON, record)
    return {**record, "reused": False}


def one_line(exc: BaseException) -> str:
    """An exception as one line: type and first line of the message."""
    msg = str(exc).strip().splitlines()
    return f"{type(exc).__name__}: {msg[0]}" if msg else type(exc).__name__


# --------------------------------------------------------------------------- driver and summary


def run_jobs(
    jobs: Sequence[Job],
    workers: int | None = None,
    scheduler: str | None = None,
    retries: int = 2,
    progress: bool = True,
    quiet: bool = False,
    fn: Callable[[Job], dict[str, Any]] | None = None,
) -> list[dict[str, Any]]:
    """Run the jobs on Dask (see `colornav.sweep_engine.run_jobs`); records in job order."""
    from colornav.sweep_engine import run_jobs as engine_run_jobs

    return engine_run_jobs(jobs, workers, scheduler, retries, progress, quiet, fn)


METRIC_COLUMNS = (
    "train_first_collisions_per_1000",
    "train_first_captures_per_1000",
    "train_last_collisions_per_1000",
    "train_last_captures_per_1000",
    *(f"eval_{who}_{k}" for k in (*EVAL_KEYS, "cells_visited") for who in ("trained", "control")),
)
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
    lines = [runio.csv_line(cols)]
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
        lines.append(runio.csv_line([row[c] for c in cols]))
    path = Path(out_dir) / SUMMARY
    path.parent.mkdir(parents=True, exist_ok=True)
    runio.atomic_write_text(path, "".join(lines))
    return path
