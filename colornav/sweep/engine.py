"""The sweep engine: runs `colornav.sweep.job.run_job` over many jobs on Dask distributed.

`run_jobs` is the one entry point (re-exported as `colornav.sweep.run_jobs`; `colornav reproduce`
uses it too). Without a scheduler address it starts a `LocalCluster` of single-threaded worker
processes and shuts it down afterwards; with one it connects to a running cluster. Finished jobs
are found on disk first and never submitted. A job that raises is retried by Dask (`retries=`);
a job whose worker process dies is rescheduled by Dask on another worker (that does not use up a
retry). After the last attempt the failure is recorded in the job's folder and the sweep goes on.

Imports Dask only inside the functions: without the `sweep` extra, `workers=0` (in-process,
serial) still works.
"""

from __future__ import annotations

import logging
import os
import sys
import traceback as tb_module
from collections.abc import Callable, Sequence
from contextlib import ExitStack
from typing import Any

from rich.console import Console
from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeElapsedColumn

from colornav.sweep.job import (
    TMP,
    Job,
    completed_record,
    one_line,
    read_attempts,
    record_failure,
    reset_attempts,
    run_job,
)

# Each job is single-threaded NumPy; several BLAS/numba threads per worker would only fight
# over the cores the other workers use.
WORKER_ENV = {
    "OMP_NUM_THREADS": "1",
    "MKL_NUM_THREADS": "1",
    "OPENBLAS_NUM_THREADS": "1",
    "NUMBA_NUM_THREADS": "1",
}

Record = dict[str, Any]

# A local cluster's housekeeping, slowed: every process of it (scheduler, nannies, workers)
# wakes 50 times a second for the event-loop tick, 10 and 2 times for the memory and system
# monitors, and each worker samples its own stack every 10 ms for the dashboard's profile:
# about 6% of a core beside two busy workers (a sweep's jobs are seconds long, nothing here
# needs a faster look). The profiler stays on with `dashboard`, which shows it.
LOCAL_CONFIG = {
    "distributed.admin.tick.interval": "1s",
    "distributed.admin.system-monitor.interval": "5s",
    "distributed.worker.memory.monitor-interval": "5s",
    "distributed.worker.profile.enabled": False,
}


def default_workers() -> int:
    try:
        return max(len(os.sched_getaffinity(0)), 1)
    except AttributeError:  # not on Linux
        return max(os.cpu_count() or 1, 1)


class _Bar:
    """One rich bar over jobs: done / running / failed; silent when not a terminal."""

    def __init__(self, total: int, enabled: bool) -> None:
        console = Console(stderr=True)
        self.progress = Progress(
            TextColumn("sweep"),
            BarColumn(),
            MofNCompleteColumn(),
            TextColumn("{task.fields[state]}"),
            TimeElapsedColumn(),
            console=console,
            disable=not (enabled and console.is_terminal),
            transient=False,
        )
        self.task = self.progress.add_task("sweep", total=total, state="")
        self.done = self.failed = self.reused = self.running = 0

    def __enter__(self) -> _Bar:
        self.progress.start()
        return self

    def __exit__(self, *exc: object) -> None:
        self.progress.stop()

    def update(self, record: Record | None = None, running: int | None = None) -> None:
        if record is not None:
            self.done += 1
            self.failed += record["status"] != "ok"
            self.reused += bool(record.get("reused"))
        if running is not None:
            self.running = running
        state = f"running {self.running}  failed {self.failed}"
        if self.reused:
            state += f"  (already done {self.reused})"
        self.progress.update(self.task, completed=self.done, state=state)


def _fail(job: Job, exc: BaseException, tb: Any = None) -> Record:
    text = "".join(tb_module.format_tb(tb)) if tb is not None else None
    return record_failure(job, one_line(exc), max(read_attempts(job), 1), text)


LONG = 2.0
"""A job whose `costs` entry is at least LONG times the median is started before the others."""


def priorities(jobs: Sequence[Job], costs: Sequence[float] | None = None) -> list[int]:
    """Each job's rank in the start order, higher first (Dask's `priority`).

    Seed-major: a half-finished sweep has every setting at the first seeds. With `costs` (an
    estimate per job, e.g. the iterations it steps), the long jobs (at least `LONG` times the
    median cost) go first, longest first: a long job started last would leave the other
    workers idle while it finishes.
    """
    seed_rank = {s: r for r, s in enumerate(dict.fromkeys(j.seed for j in jobs))}
    base = [-seed_rank[j.seed] for j in jobs]
    if not costs:
        return base
    if len(costs) != len(jobs):
        raise ValueError("one cost per job")
    ordered = sorted(costs)
    median = ordered[len(ordered) // 2]
    # above every seed-major rank (0 .. -(seeds - 1)), the longest highest; equal costs keep
    # the submission order (seed-major among themselves)
    long = sorted({c for c in costs if c >= LONG * median and c > 0})
    rank = {c: len(seed_rank) + r for r, c in enumerate(long)}
    return [rank.get(c, b) for b, c in zip(base, costs, strict=True)]


def _run_serial(
    pending: Sequence[tuple[int, Job]],
    retries: int,
    fn: Callable[[Job], Record],
    done: Callable[[int, Record], None],
    order: Sequence[int] | None,
) -> None:
    # job order, or with `order` (costs given) the Dask start order (stable: ties keep job order)
    ks = (
        range(len(pending))
        if order is None
        else sorted(range(len(pending)), key=lambda k: -order[k])
    )
    for k in ks:
        i, job = pending[k]
        for attempt in range(retries + 1):
            try:
                rec = fn(job)
                break
            except Exception as exc:  # a failed job must not stop the sweep
                if attempt == retries:
                    rec = _fail(job, exc, exc.__traceback__)
        done(i, rec)


def _run_dask(
    pending: Sequence[tuple[int, Job]],
    workers: int,
    scheduler: str | None,
    retries: int,
    fn: Callable[[Job], Record],
    done: Callable[[int, Record], None],
    bar: _Bar,
    quiet: bool,
    order: Sequence[int],
    dashboard: bool = False,
) -> None:
    import dask
    import distributed

    # Failures are reported in the summary and job.json (with the traceback); distributed's own
    # log lines (a traceback per failed attempt) would only scramble the progress bar.
    level = logging.CRITICAL
    logging.getLogger("distributed").setLevel(logging.CRITICAL if quiet else logging.ERROR)
    with ExitStack() as stack:
        if scheduler is None:
            # the nannies hand the config to the workers they start
            local = {k: v for k, v in LOCAL_CONFIG.items() if not (dashboard and "profile" in k)}
            stack.enter_context(dask.config.set(local))
            cluster = stack.enter_context(
                distributed.LocalCluster(
                    n_workers=workers,
                    threads_per_worker=1,
                    processes=True,
                    # The dashboard is opt-in (`sweep --dashboard`). Either way the scheduler's
                    # HTTP server (health, metrics) binds a free port: its default :8787 warns
                    # "already in use" whenever another sweep or notebook holds it.
                    dashboard_address=":0",
                    scheduler_kwargs={"dashboard": dashboard},
                    silence_logs=level,
                    env=WORKER_ENV,
                )
            )
            client = stack.enter_context(distributed.Client(cluster))
            if dashboard:
                print(f"Dask dashboard: {client.dashboard_link}", file=sys.stderr, flush=True)
        else:
            client = stack.enter_context(distributed.Client(scheduler, timeout="30s"))
        token = os.urandom(4).hex()  # keys unique per invocation on a shared scheduler
        futures = {
            client.submit(
                fn,
                job,
                key=f"colornav-{job.job_id}-{token}",
                retries=retries,
                pure=False,
                priority=rank,  # `priorities`: long jobs first, then seed-major
            ): (i, job)
            for (i, job), rank in zip(pending, order, strict=True)
        }
        left = set(futures)
        while left:
            try:
                finished, _ = distributed.wait(left, timeout=1.0, return_when="FIRST_COMPLETED")
            except TimeoutError:
                finished = set()
            for fut in finished:
                left.discard(fut)
                i, job = futures[fut]
                try:
                    rec = fut.result()
                except Exception as exc:
                    rec = _fail(job, exc, fut.traceback() if fut.status == "error" else None)
                done(i, rec)
            processing = client.processing()
            bar.update(running=min(sum(len(v) for v in processing.values()), len(left)))


def run_jobs(
    jobs: Sequence[Job],
    workers: int | None = None,
    scheduler: str | None = None,
    retries: int = 2,
    progress: bool = True,
    quiet: bool = False,
    fn: Callable[[Job], Record] | None = None,
    *,
    dashboard: bool = False,
    costs: Sequence[float] | None = None,
) -> list[Record]:
    """Run every job (skipping finished ones) and return their records, in job order.

    `workers`: LocalCluster worker processes (default: the usable cores); 0 runs the jobs in this
    process, one after the other, without Dask. `scheduler`: address of a running Dask scheduler
    (`tcp://host:8786`); `workers` is then ignored. `retries`: extra attempts for a job that
    raises. `fn`: the job function (default `colornav.sweep.job.run_job`; tests pass others).
    `dashboard`: start the LocalCluster's Dask dashboard on a free port and print its link to
    stderr (default off). `costs`: an estimate of each job's work (any unit; `priorities`: the
    long ones start first).
    A record is the job's job.json content plus `"reused"` (true when found finished on disk).
    """

    if retries < 0:
        raise ValueError("retries must be >= 0")
    ids = [j.job_id for j in jobs]
    if len(set(ids)) != len(ids):
        raise ValueError("two jobs with the same job_id would share a run folder")
    fn = fn or run_job
    results: list[Record | None] = [None] * len(jobs)
    pending: list[tuple[int, Job]] = []
    for i, job in enumerate(jobs):
        rec = completed_record(job)
        if rec is not None:
            results[i] = {**rec, "reused": True}
        else:
            reset_attempts(job)
            pending.append((i, job))

    with _Bar(len(jobs), progress and not quiet) as bar:
        for rec in results:
            if rec is not None:
                bar.update(rec)

        def done(i: int, rec: Record) -> None:
            # Computed by this sweep even if the job found its folder finished (a rescheduled
            # duplicate of an attempt whose result was lost with its worker).
            rec = {**rec, "reused": False}
            results[i] = rec
            bar.update(rec)

        # Ranked over every job, then read for the pending ones: on a resumed run a partly
        # finished seed keeps its place (ranked over the pending jobs alone, its first pending
        # job could come after later seeds', e.g. in an audit listed decision-major).
        ranks = priorities(jobs, costs)
        order = [ranks[i] for i, _ in pending]
        if pending and scheduler is None and workers == 0:
            _run_serial(pending, retries, fn, done, None if costs is None else order)
        elif pending:
            n = default_workers() if workers is None else workers
            if n < 1:
                raise ValueError("workers must be >= 1 (or 0 for in-process)")
            # More worker processes than jobs would only cost start-up time.
            _run_dask(
                pending,
                min(n, len(pending)),
                scheduler,
                retries,
                fn,
                done,
                bar,
                quiet,
                order,
                dashboard,
            )
    for job in jobs[:1]:  # tidy: the temp folder is empty unless another sweep is running
        try:
            (job.run_dir.parent / TMP).rmdir()
        except OSError:
            pass
    assert all(r is not None for r in results)
    return [r for r in results if r is not None]
