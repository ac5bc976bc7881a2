"""`colornav reproduce`: every claim of the paper, over many seeds, against the control (issue 5).

The work is a grid of variants x seeds. A variant is a brain configuration with its training
curriculum and its tests (`VARIANTS`); each (variant, seed) is one job of the sweep engine
(`colornav.sweep.run_jobs`, Dask), run by `run_reproduce_job`, which writes its own folder
`OUT/runs/<job id>/` (record.json, trajectories, job.json) and marks it complete only at the end,
so a rerun skips finished jobs. The long jobs (the lifelong test) start first (`spec_cost`), and
the jobs of one invocation share the control passes they would run identically
(`colornav.reproduce.controls`). The claims are then computed from the records
(`colornav.reproduce.claims`), and `report.md`, `claims.json` and the figures are written into OUT.

The variants, their worlds, the stage repeats, the seed sets and the claims come from the
pre-registered protocol (`colornav.reproduce.plan`, scenarios/reproduce/protocol.yaml); the
repeats are the reproduction's stage lengths, chosen to fit a few minutes on two cores.
"""

from __future__ import annotations

import functools
import hashlib
import json
import math
import os
import shutil
import time
import uuid
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from colornav.brain.params import preset_params
from colornav.reproduce.claimset import evaluate_claims
from colornav.reproduce.controls import CONTROLS, ControlStore
from colornav.reproduce.figures import write_figures
from colornav.reproduce.hueworld import recolour
from colornav.reproduce.lifelong import LIFELONG
from colornav.reproduce.plan import LoadedProtocol, load_protocol, resolve_seeds
from colornav.reproduce.protocol import run_protocol
from colornav.reproduce.report import write_report
from colornav.run import rundir
from colornav.scenario import (
    Scenario,
    apply_overrides,
    dump_scenario_yaml,
    load_scenario,
    parse_scenario,
)
from colornav.store import atomic
from colornav.sweep import run_jobs
from colornav.sweep.job import JOB_JSON, RUNS, TMP, Job, make_job_id

RECORD = "record.json"
SCENARIOS = Path(__file__).resolve().parents[2] / "scenarios"
DEFAULT_SEEDS = "confirmation"  # the protocol's confirmation set (--seeds tuning, A:B, N)
QUICK_SCALE = 0.1  # --quick: every training and test stage at a tenth of its length


@dataclass(frozen=True)
class Variant:
    """A brain configuration, its training curriculum and its tests."""

    name: str
    label: str
    brain: dict[str, Any]
    train: tuple[str, ...] = ("corridors.yaml", "targets.yaml")
    tests: dict[str, str] = field(
        default_factory=lambda: {
            "transfer": "transfer.yaml",
            "targets": "targets.yaml",
            "spatial": "spatial.yaml",
        }
    )
    # stage name -> passes in the reproduction (stages not listed: as in the scenario file)
    repeats: dict[str, int] = field(
        default_factory=lambda: {
            "hexagon-ring": 1,
            "wide-ring": 2,
            "narrow-ring": 2,
            "blocks": 1,
            "hexagon-ring-final": 2,
            "targets": 2,
        }
    )
    # a test "role:stage" restricts that test to one stage of its scenario
    test_stage: dict[str, str] = field(default_factory=dict)
    # the lifelong test's {"iterations", "bins", "seeds"} (colornav.reproduce.lifelong)
    lifelong: dict[str, Any] | None = None
    # who drives: the brain, or a null agent (colornav.reproduce.null_agents: random, avoider)
    agent: str = "brain"
    # a test role -> (training scenario whose hues it takes, swapped?) (hueworld.recolour)
    recolour: dict[str, tuple[str, bool]] = field(default_factory=dict)
    # robot-block overrides ("radius", "sensors.range") applied to every training and test
    # scenario (the sensitivity analysis; empty: the scenarios' own robot)
    robot: dict[str, Any] = field(default_factory=dict)


def variants(
    preset: str = "default",
    brain: dict[str, Any] | None = None,
    protocol: LoadedProtocol | None = None,
) -> list[Variant]:
    """The protocol's variants: the main brain, its ablations, the swapped hues, literal.

    `brain` (field: value) changes the main brain (and so every variant that inherits it: the
    ablations and the swapped run); a variant with `inherit: false` (literal) keeps its own.
    """
    plan = protocol or load_protocol()
    p = plan.spec
    base = Path(plan.path).parent  # the protocol names its worlds relative to its own folder
    main = {"preset": preset, **(brain or {})}
    out = []
    for name, v in p.variants.items():
        if v.skip_when_preset is not None and v.skip_when_preset == preset:
            continue
        out.append(
            Variant(
                name,
                v.label.replace("{preset}", preset),
                {**main, **v.brain} if v.inherit else dict(v.brain),
                train=tuple(str((base / f).resolve()) for f in v.train),
                tests={role: str((base / f).resolve()) for role, f in v.tests.items()},
                repeats=dict(p.repeats),
                test_stage=dict(v.test_stage),
                lifelong=v.lifelong.model_dump() if v.lifelong is not None else None,
                agent=v.agent,
                recolour={
                    role: (str((base / r.from_).resolve()), r.swap)
                    for role, r in v.recolour.items()
                },
            )
        )
    return out


# --------------------------------------------------------------------------- job descriptions


def _resolved_text(
    path: Path,
    repeats: dict[str, int] | None,
    scale: float,
    stage: str | None,
    robot: dict[str, Any] | None = None,
    memo: dict[str, str] | None = None,
) -> str:
    """The resolved scenario with the given repeats (None: every stage once), scaled lengths,
    optionally only one stage and robot-block overrides. `memo`: texts already resolved, keyed
    by these arguments (filled in here)."""

    if memo is not None:
        key = json.dumps([str(path), repeats, scale, stage, robot], sort_keys=True)
        if key not in memo:
            memo[key] = _resolved_text(path, repeats, scale, stage, robot)
        return memo[key]
    s = load_scenario(path)
    over: dict[str, Any] = {f"robot.{k}": v for k, v in (robot or {}).items()}
    for i, st in enumerate(s.curriculum):
        if repeats is None or st.name in repeats:
            over[f"curriculum[{i}].repeat"] = 1 if repeats is None else repeats[st.name]
        if scale != 1.0:
            over[f"curriculum[{i}].iterations"] = max(1, round(st.iterations * scale))
    s = apply_overrides(s, over) if over else s
    if stage is not None:
        d = s.model_dump(by_alias=True, exclude_none=True)
        d["curriculum"] = [c for c in d["curriculum"] if c["name"] == stage]
        if not d["curriculum"]:
            raise ValueError(f"{path}: no stage named {stage!r}")
        s = type(s).model_validate(d)
    return dump_scenario_yaml(s)


def run_scale(quick: bool, iterations_scale: float = 1.0) -> float:
    """The factor on every stage's length: --quick's tenth times --iterations-scale (1: the
    protocol's size)."""
    if not (iterations_scale > 0 and math.isfinite(iterations_scale)):
        raise ValueError(
            f"--iterations-scale: must be a finite number > 0 (got {iterations_scale})"
        )
    return (QUICK_SCALE if quick else 1.0) * iterations_scale


def variant_spec(
    v: Variant,
    quick: bool,
    scenarios: Path = SCENARIOS,
    iterations_scale: float = 1.0,
    texts: dict[str, str] | None = None,
) -> dict[str, Any]:
    """JSON-able description of a variant's protocol (resolved scenario texts included); the
    stages' lengths times `run_scale(quick, iterations_scale)`. `texts`: resolved texts by
    their arguments, shared by the variants of one run (most train and test on the same
    files; resolving one to YAML was most of a run's start-up)."""
    scale = run_scale(quick, iterations_scale)

    text_of = functools.partial(_resolved_text, memo=texts)

    block = dict(v.brain)
    resolved = preset_params(str(block.pop("preset", "default")), **block).model_dump()
    out: dict[str, Any] = {
        "variant": v.name,
        "label": v.label,
        "brain": v.brain,
        # The resolved parameters are part of the job's identity: a changed default must not
        # reuse jobs computed with the old one.
        "brain_resolved": resolved,
        "train": [text_of(scenarios / f, v.repeats, scale, None, v.robot) for f in v.train],
        "tests": {
            role: text_of(
                scenarios / f,
                # tests: one pass per stage (with learning off, passes are identical); the
                # lifelong world is walked as written, repeats included
                {} if role == LIFELONG else None,
                scale if role != "spatial" else 1.0,
                v.test_stage.get(role),
                v.robot,
            )
            for role, f in v.tests.items()
        },
        **(
            {
                "lifelong": {
                    "iterations": max(1, round(v.lifelong["iterations"] * scale)),
                    "bins": v.lifelong["bins"],
                }
            }
            if v.lifelong
            else {}
        ),
    }
    if v.agent != "brain":  # only then: the jobs of brain variants keep their ids
        out["agent"] = v.agent
    for role, (source, swap) in v.recolour.items():  # the hues of the trained scenario
        test = parse_scenario(out["tests"][role], f"reproduce:{v.name}:{role}")
        recoloured = recolour(test, load_scenario(scenarios / source), swap)
        out["tests"][role] = dump_scenario_yaml(recoloured)
    if v.robot:  # only then: the reproduction's own job ids stay as they were
        out["robot"] = dict(v.robot)
    return out


def make_jobs(
    vs: list[Variant],
    seeds: list[int],
    out: Path,
    quick: bool,
    iterations_scale: float = 1.0,
    specs: dict[str, dict[str, Any]] | None = None,
) -> list[Job]:
    """The jobs of variants x seeds; `specs`: the variants' `variant_spec`s when the caller
    has them already (resolving the scenarios to YAML text is most of the start-up's time)."""
    jobs = []
    root = str(out.resolve())
    for v in vs:
        # The scaled stage lengths are in the spec's texts: another scale gives other job ids.
        spec = (
            specs[v.name]
            if specs is not None
            else variant_spec(v, quick, iterations_scale=iterations_scale)
        )
        text = json.dumps(spec, sort_keys=True)
        digest = hashlib.sha256(text.encode("utf-8")).hexdigest()
        limit = (v.lifelong or {}).get("seeds")
        for seed in seeds[:limit] if limit else seeds:
            jobs.append(
                Job(
                    job_id=make_job_id(f"reproduce-{v.name}", digest, seed, ()),
                    scenario_name=v.name,
                    scenario_source=f"reproduce:{v.name}",
                    scenario_text=text,
                    scenario_hash=digest,
                    seed=seed,
                    overrides=(),
                    out_dir=root,
                )
            )
    return jobs


def spec_cost(spec: dict[str, Any]) -> int:
    """The iterations a job of `spec` steps: its training passes, each test pass twice (trained
    and control), the lifelong learner and one walk of its world per reference; an estimate of
    its CPU time that orders the jobs (`colornav.sweep.engine.priorities`: long ones first)."""

    def walk(text: str) -> int:
        return sum(st.iterations * st.repeat for st in parse_scenario(text, "cost").curriculum)

    n = sum(walk(t) for t in spec["train"])
    for role, text in spec["tests"].items():
        if role == LIFELONG:  # learner, then control, frozen, random (Braitenberg: once a process)
            n += spec["lifelong"]["iterations"] + 3 * walk(text)
        else:  # one pass per stage
            n += 2 * sum(st.iterations for st in parse_scenario(text, "cost").curriculum)
    return n


# --------------------------------------------------------------------------- the job


@functools.lru_cache(maxsize=256)
def _parsed(text: str, source: str) -> Scenario:
    """A job's scenario text validated, once a worker process: every seed of a variant runs
    the same texts, and a Scenario is frozen (pydantic), so the seeds can share it."""
    return parse_scenario(text, source)


def run_reproduce_job(job: Job) -> dict[str, Any]:
    """One (variant, seed): run the protocol in a temp folder, then publish it complete."""

    spec = json.loads(job.scenario_text)
    protocol = {
        "brain": spec["brain"],
        "lifelong": spec.get("lifelong"),
        "agent": spec.get("agent", "brain"),
        "train": [_parsed(t, f"{job.scenario_source}:train") for t in spec["train"]],
        "tests": {r: _parsed(t, f"{job.scenario_source}:{r}") for r, t in spec["tests"].items()},
    }
    # Trajectories: every seed of the main variant (the report's median seed and its six-seed
    # gallery are chosen after all seeds ran; ~0.7 MB a seed), and seed 0 of the others.
    keep_traj = job.seed == 0 or spec["variant"] == "main"
    tmp = Path(job.out_dir) / RUNS / TMP / f"{job.job_id}-{uuid.uuid4().hex[:8]}"
    tmp.mkdir(parents=True)
    try:
        t0, c0 = time.perf_counter(), time.process_time()
        rec = run_protocol(protocol, job.seed, tmp, lambda *_: keep_traj, controls(job.out_dir))
        rec["wall_s"] = time.perf_counter() - t0
        rec["cpu_s"] = time.process_time() - c0  # the job's own CPU: sizes runs on a busy host
        rec["variant"] = spec["variant"]
        rec["seed"] = job.seed
        rec["job_id"] = job.job_id
        atomic.atomic_write_json(tmp / RECORD, rec, durable=False)
        record = {
            "job": job.describe(),
            "status": "ok",
            "attempts": 1,
            "error": None,
            "run_dir": f"{RUNS}/{job.job_id}",
            "finished": rundir.timestamp(),
        }
        atomic.atomic_write_json(tmp / JOB_JSON, record, durable=False)
        # One commit for the folder: every file made durable, then the marker (fsynced), then
        # the folder moved into place (a crash before the move: the job is run again; after
        # it: every file the marker promises is whole).
        atomic.sync_tree(tmp)
        rundir.mark_complete(tmp)
        final = job.run_dir
        if final.exists():
            shutil.rmtree(final)
        os.replace(tmp, final)
        atomic.fsync_path(final.parent)
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    return {**record, "reused": False}


def controls(out: str | Path) -> ControlStore:
    """The control passes the jobs of this invocation share (`colornav.reproduce.controls`)."""
    return ControlStore(Path(out) / RUNS / CONTROLS)


def read_records(jobs: list[Job]) -> dict[str, list[dict[str, Any]]]:
    """{variant: [record per seed]} of the jobs whose folders are complete."""
    out: dict[str, list[dict[str, Any]]] = {}
    for j in jobs:
        path = j.run_dir / RECORD
        if rundir.is_complete(j.run_dir) and path.is_file():
            out.setdefault(j.scenario_name, []).append(rundir.read_json(path))
    return out


# --------------------------------------------------------------------------- the command


def _shown(path: Path) -> str:
    """A path as recorded: relative to the source tree when inside it (no machine's folders)."""
    root = SCENARIOS.parent
    try:
        return str(path.resolve().relative_to(root))
    except ValueError:
        return str(path)


def reproduce(
    seeds: str = DEFAULT_SEEDS,
    out: Path = Path("results/reproduce"),
    quick: bool = False,
    workers: int | None = None,
    preset: str = "default",
    scheduler: str | None = None,
    progress: bool = True,
    brain: dict[str, Any] | None = None,
    protocol: Path | None = None,
    iterations_scale: float = 1.0,
) -> Path:
    """Run (or resume) the reproduction and write OUT/report.md; returns its path.

    `seeds`: a seed set of the protocol (`confirmation`, `tuning`), `N` (the first N tuning
    seeds), `A:B` or a list (`colornav.reproduce.plan.resolve_seeds`); `protocol`: the protocol
    file (default: the shipped one); `iterations_scale` multiplies every stage's length (after
    `quick`'s tenth): at any scale but 1, claims.json and the report say the run is not the
    protocol's size.
    """

    plan = load_protocol(protocol) if protocol is not None else load_protocol()
    seed_label, seed_list = resolve_seeds(str(seeds), plan)
    scale = run_scale(quick, iterations_scale)  # a bad scale: ValueError before anything runs
    out.mkdir(parents=True, exist_ok=True)
    vs = variants(preset, brain, plan)
    texts: dict[str, str] = {}
    specs = {
        v.name: variant_spec(v, quick, iterations_scale=iterations_scale, texts=texts) for v in vs
    }
    jobs = make_jobs(vs, seed_list, out, quick, iterations_scale, specs)
    cost = {name: spec_cost(spec) for name, spec in specs.items()}
    shared = controls(out.resolve())
    shared.clear()  # a cache of one invocation: nothing of an earlier (maybe older) run
    t0 = time.perf_counter()
    results = run_jobs(
        jobs,
        workers=workers,
        scheduler=scheduler,
        progress=progress,
        fn=run_reproduce_job,
        costs=[cost[j.scenario_name] for j in jobs],
    )
    wall = time.perf_counter() - t0
    shared.clear()
    failed = [r for r in results if r.get("status") != "ok"]
    records = read_records(jobs)
    claims = evaluate_claims(records, plan, {v.name: v.label for v in vs})
    figures = write_figures(out, records, specs, claims)
    computed = sum(1 for r in results if not r.get("reused"))
    timing_path = out / "timing.json"
    if computed:
        atomic.atomic_write_json(
            timing_path, {"wall_s": wall, "computed_jobs": computed, "at": rundir.timestamp()}
        )
    last_compute = rundir.read_json(timing_path) if timing_path.is_file() else None
    meta = {
        "last_compute": last_compute,
        "seeds": len(seed_list),
        "seed_list": seed_list,
        "seed_set": seed_label,
        "seeds_arg": str(seeds),
        "protocol": {"path": _shown(Path(plan.path)), "sha256": plan.sha256},
        "quick": quick,
        "iterations_scale": iterations_scale,
        "scale": scale,  # every stage's length against the protocol's (1: the protocol's size)
        "preset": preset,
        "brain": brain or {},
        "wall_s": wall,
        "cpu_s": sum(r.get("wall_s", 0.0) for rs in records.values() for r in rs),
        "computed_jobs": computed,
        "jobs": len(jobs),
        "failed": [f"{r['job']['job_id']}: {r.get('error')}" for r in failed],
        "variants": {v.name: v.label for v in vs},
        "repeats": vs[0].repeats,
    }
    return write_report(out, claims, records, specs, figures, meta)
