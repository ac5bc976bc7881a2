"""The start order of a sweep's jobs (`colornav.sweep.engine.priorities`): long ones first."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import pytest

from colornav.sweep import run_jobs
from colornav.sweep.engine import LONG, priorities
from colornav.sweep.job import Job, make_job_id


def _jobs(out: Path, names: list[str], seeds: list[int]) -> list[Job]:
    return [
        Job(
            job_id=make_job_id(name, "0" * 64, seed, ()),
            scenario_name=name,
            scenario_source=name,
            scenario_text="{}",
            scenario_hash="0" * 64,
            seed=seed,
            overrides=(),
            out_dir=str(out),
        )
        for name in names
        for seed in seeds
    ]


def test_without_costs_the_order_is_seed_major(tmp_path: Path) -> None:
    jobs = _jobs(tmp_path, ["a", "b"], [5, 3, 9])
    assert priorities(jobs) == [0, -1, -2, 0, -1, -2]


def test_long_jobs_go_first_longest_first_then_seed_major(tmp_path: Path) -> None:
    jobs = _jobs(tmp_path, ["s1", "s2", "s3", "long", "longer"], [0, 1])
    # median 12: 25 and 50 are at least LONG (2) times it
    costs = [10.0] * 4 + [12.0] * 2 + [25.0] * 2 + [50.0] * 2
    assert LONG == 2.0
    rank = priorities(jobs, costs)
    # seed-major among the short ones; the long ones above all of them, the longest highest
    assert rank[:6] == [0, -1, 0, -1, 0, -1]
    assert min(rank[6:]) > 0
    assert rank[8] == rank[9] > rank[6] == rank[7]
    with pytest.raises(ValueError, match="one cost per job"):
        priorities(jobs, costs[:-1])


def test_the_in_process_engine_runs_the_long_jobs_first(tmp_path: Path) -> None:
    jobs = _jobs(tmp_path, ["a", "b", "c", "long"], [0, 1])
    ran: list[tuple[str, int]] = []

    def fn(job: Job) -> dict[str, Any]:
        ran.append((job.scenario_name, job.seed))
        return {"job": job.describe(), "status": "ok", "attempts": 1, "error": None}

    records = run_jobs(jobs, workers=0, progress=False, fn=fn, costs=[1] * 6 + [9] * 2)
    seed_major = [("a", 0), ("b", 0), ("c", 0), ("a", 1), ("b", 1), ("c", 1)]
    assert ran == [("long", 0), ("long", 1), *seed_major]
    assert [r["job"]["job_id"] for r in records] == [j.job_id for j in jobs]  # job order
    ran.clear()
    run_jobs(jobs, workers=0, progress=False, fn=fn)  # no costs: job order, as before
    assert ran == [(j.scenario_name, j.seed) for j in jobs]


def test_a_resumed_run_keeps_a_partly_finished_seed_in_its_place(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    # decision-major jobs (d1 s0, d1 s1, d2 s0, d2 s1); d1 s0 finished: seed 0's remaining job
    # (d2 s0) still ranks before seed 1's jobs
    import colornav.sweep.engine as engine

    jobs = _jobs(tmp_path, ["d1", "d2"], [0, 1])
    seen: list[tuple[list[str], list[int]]] = []
    monkeypatch.setattr(
        engine,
        "completed_record",
        lambda j: {"job_id": j.job_id, "status": "ok"} if j is jobs[0] else None,
    )
    monkeypatch.setattr(engine, "reset_attempts", lambda j: None)

    def serial(pending, retries, fn, done, order) -> None:  # type: ignore[no-untyped-def]
        seen.append(([j.scenario_name + str(j.seed) for _, j in pending], list(order)))
        for i, j in pending:
            done(i, {"job_id": j.job_id, "status": "ok"})

    monkeypatch.setattr(engine, "_run_serial", serial)
    run_jobs(jobs, workers=0, costs=[1.0] * 4, quiet=True)
    names, order = seen[0]
    assert names == ["d1" + "1", "d2" + "0", "d2" + "1"]
    assert order == [-1, 0, -1]  # d2 s0 (seed 0) ranks above seed 1's jobs
