"""One sweep job: its description (`Job`), its id, and the job function `run_job`.

`run_job(job)` is a plain top-level function of the description alone: the description carries
the resolved scenario's YAML text (includes inlined), so a Dask worker on another host needs
nothing but colornav and the shared sweep folder. The job owns `DIR/runs/<job_id>/`, which appears
only when its training is complete (trained in `DIR/runs/.tmp/`, moved into place with
os.replace); `job.json` in it, status `ok`, marks the whole job (training + evaluation) finished.
See docs/sweeps.md.
"""

from __future__ import annotations

import hashlib
import json
import os
import shlex
import shutil
import signal
import uuid
from collections.abc import Sequence
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

from colornav.brain.checkpoint import load_checkpoint
from colornav.run import rundir
from colornav.run.context import scale_iterations
from colornav.run.evaluate import evaluate
from colornav.run.lock import FolderLock
from colornav.run.training import train, untrained_brain
from colornav.scenario import apply_overrides, dump_scenario_yaml, parse_scenario, scenario_hash
from colornav.store import atomic
from colornav.sweep.naming import setting_parts

Value = Any  # a --set value: plain YAML data (number, text, bool, null, list, mapping)
RUNS = "runs"
TMP = ".tmp"
ATTEMPTS = ".attempts"
JOB_JSON = "job.json"
# Test-only failure injection, read by run_job (see docs/sweeps.md): "ACTION[:SEED],...".
FAULT_ENV = "COLORNAV_SWEEP_FAULT"
# Only these parts of a training override carry over to a named eval scenario: they define the
# agent that was trained (its body and its brain); the rest describes the training environment.
AGENT_PREFIXES = ("robot.", "brain.")


@dataclass(frozen=True)
class Job:
    """Everything one job needs: plain data, picklable; `describe()` is its JSON form."""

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
    iterations_scale: float = 1.0  # every stage's iterations times this, in training and eval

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


def make_job_id(
    name: str,
    scenario_hash: str,
    seed: int,
    overrides: Sequence[tuple[str, Any]],
    iterations_scale: float = 1.0,
) -> str:
    """`<scenario>-<setting>...-s<seed>-<hash>`, e.g. `room-eta=0.2-s3-1f0c2a9b8e7d`: the
    readable part tells a person the settings apart (colornav.sweep.naming), the hash decides
    identity (and so the name is unique and the same on every resume)."""
    identity: dict[str, Any] = {
        "scenario": scenario_hash,
        "seed": seed,
        "overrides": sorted(map(list, overrides)),
    }
    if iterations_scale != 1.0:  # only then: the ids of unscaled jobs stay as they were
        identity["iterations_scale"] = iterations_scale
    key = json.dumps(identity, sort_keys=True, allow_nan=False)
    digest = hashlib.sha256(key.encode("utf-8")).hexdigest()[:12]
    settings = setting_parts(overrides, iterations_scale)
    return "-".join([rundir.safe_name(name), *settings, f"s{seed}", digest])


def make_job(
    scenario: Any,
    seed: int,
    out_dir: Path | str,
    overrides: Sequence[tuple[str, Value]] = (),
    source: str = "<scenario>",
    eval_scenario: Any | None = None,
    eval_source: str | None = None,
    iterations_scale: float = 1.0,
) -> Job:
    """The job training `scenario` (a Scenario, overrides not yet applied) with `seed`.

    For callers that hold Scenario objects; `build_jobs` does the same from files after
    validating the grid. `overrides` are not validated here: train applies them.
    """

    base_hash = scenario_hash(scenario)
    job_id = make_job_id(scenario.name, base_hash, int(seed), tuple(overrides), iterations_scale)
    return Job(
        job_id=job_id,
        scenario_name=scenario.name,
        scenario_source=source,
        scenario_text=dump_scenario_yaml(scenario),
        scenario_hash=base_hash,
        seed=int(seed),
        overrides=tuple(overrides),
        out_dir=str(Path(out_dir).resolve()),
        eval_source=None if eval_scenario is None else (eval_source or eval_scenario.name),
        eval_text=None if eval_scenario is None else dump_scenario_yaml(eval_scenario),
        eval_hash=None if eval_scenario is None else scenario_hash(eval_scenario),
        iterations_scale=float(iterations_scale),
    )


def record_problem(rec: dict[str, Any]) -> str | None:
    """Why a job.json is not a record `write_summary` and `completed_record` can use, or None.

    The sweep owns these files, but a person or a full disk may have edited one: a record that is
    not well formed is treated as absent (the job runs again and rewrites it), never trusted.
    """
    job, metrics = rec.get("job"), rec.get("metrics")
    if not isinstance(job, dict) or not isinstance(job.get("job_id"), str):
        return "job: not a job description"
    if rec.get("status") not in ("ok", "failed"):
        return "status: not ok or failed"
    attempts = rec.get("attempts")
    if not isinstance(attempts, int) or isinstance(attempts, bool) or attempts < 0:
        return "attempts: not a count"
    if not isinstance(rec.get("run_dir"), str):
        return "run_dir: not a path"
    if not isinstance(rec.get("error"), str | None):
        return "error: not text"
    if metrics is None:
        return None  # a job whose results live elsewhere (reproduce keeps them in record.json)
    if not isinstance(metrics, dict) or not all(
        isinstance(v, int | float) and not isinstance(v, bool) for v in metrics.values()
    ):
        return "metrics: not a mapping of numbers"
    if not all(k in METRIC_COLUMNS for k in metrics):
        return "metrics: unknown column"
    return None


def read_record(job: Job) -> dict[str, Any] | None:
    """The job.json of this job's run folder, if there is one, readable and well formed."""
    try:
        rec = rundir.read_json(job.run_dir / JOB_JSON)
    except rundir.RunDirError:
        return None
    if record_problem(rec) is not None:
        return None
    return rec if rec["job"]["job_id"] == job.job_id else None


def completed_record(job: Job) -> dict[str, Any] | None:
    """The record of a finished job (trained, evaluated on the same eval scenario), else None."""
    rec = read_record(job)
    if rec is None or rec.get("status") != "ok" or not rundir.is_complete(job.run_dir):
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
    atomic.atomic_write_text(path, f"{n}\n")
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
        if rundir.is_complete(final):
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
    rows = [r for r in rundir.read_csv(run_dir / rundir.METRICS) if r["kind"] == "pass"]
    if not rows:
        raise rundir.RunDirError(f"{run_dir / rundir.METRICS}: no pass rows")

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
    args = ["colornav", "sweep", job.scenario_source, "--seeds", f"{job.seed}:{job.seed + 1}"]
    for k, v in job.overrides:  # JSON is YAML: the value reads back as the same value
        args += ["--set", f"{k}={json.dumps(v)}"]
    if job.iterations_scale != 1.0:
        args += ["--iterations-scale", repr(job.iterations_scale)]
    return shlex.join(args)


def _evaluate(job: Job, run_dir: Path) -> dict[str, Any]:
    """The final brain (learning off) and the untrained control on the eval stages."""

    config = run_dir / rundir.CONFIG
    trained_scenario = parse_scenario(config.read_text(encoding="utf-8"), str(config))
    target = trained_scenario
    if job.eval_text is not None:
        agent = {k: v for k, v in job.overrides if k.startswith(AGENT_PREFIXES)}
        target = apply_overrides(parse_scenario(job.eval_text, str(job.eval_source)), agent)
        target = scale_iterations(target, job.iterations_scale)  # as the training was scaled
    brain = load_checkpoint(run_dir / rundir.FINAL_CHECKPOINT)[0]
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
    # Duplicate attempts of one job (a retry while a worker thought dead still runs) take turns:
    # the second then finds the first one's record and reuses it.
    lock_file = Path(job.out_dir) / RUNS / ATTEMPTS / f"{job.job_id}.lock"
    lock_file.parent.mkdir(parents=True, exist_ok=True)
    with FolderLock(job.run_dir, lock_file).acquire(wait=True):
        return _run_job(job)


def _run_job(job: Job) -> dict[str, Any]:
    done = completed_record(job)
    if done is not None:
        return {**done, "reused": True}
    attempt = _bump_attempts(job)
    _inject_fault(job, attempt)

    base = parse_scenario(job.scenario_text, job.scenario_source)
    final = job.run_dir
    if not rundir.is_complete(final):
        tmp = Path(job.out_dir) / RUNS / TMP / f"{job.job_id}-{uuid.uuid4().hex[:8]}"
        tmp.mkdir(parents=True)
        try:
            trained = train(
                base,
                job.seed,
                tmp / "run",
                overrides=dict(job.overrides),  # applied and recorded in meta.json by train
                iterations_scale=job.iterations_scale,  # config.yaml: the scaled scenario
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
        "finished": rundir.timestamp(),
    }
    atomic.atomic_write_json(final / JOB_JSON, record)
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
        "finished": rundir.timestamp(),
    }
    job.run_dir.mkdir(parents=True, exist_ok=True)
    atomic.atomic_write_json(job.run_dir / JOB_JSON, record)
    return {**record, "reused": False}


def one_line(exc: BaseException) -> str:
    """An exception as one line: type and first line of the message."""
    msg = str(exc).strip().splitlines()
    return f"{type(exc).__name__}: {msg[0]}" if msg else type(exc).__name__


METRIC_COLUMNS = (
    "train_first_collisions_per_1000",
    "train_first_captures_per_1000",
    "train_last_collisions_per_1000",
    "train_last_captures_per_1000",
    *(f"eval_{who}_{k}" for k in (*EVAL_KEYS, "cells_visited") for who in ("trained", "control")),
)
