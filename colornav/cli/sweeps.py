"""The bodies of `colornav sweep` and `colornav plot-sweep` (the typer signatures are in cli.py).

Both return the exit status: 0 done; 1 some jobs failed (the sweep still finished the others);
2 bad input, Dask missing or scheduler unreachable; 130 interrupted (rerun to resume).
"""

from __future__ import annotations

import dataclasses
import signal
from collections.abc import Sequence
from pathlib import Path
from types import FrameType
from typing import Any

import typer

from colornav.run import board, rundir
from colornav.run.lock import FolderLock
from colornav.scenario import load_scenario
from colornav.store import atomic
from colornav.sweep import (
    SWEEP_JSON,
    Job,
    SweepError,
    build_jobs,
    parameters,
    parse_seeds,
    parse_set,
    run_jobs,
    write_summary,
)
from colornav.sweep.naming import setting_parts

INSTALL_HINT = "colornav sweep needs Dask distributed: pip install 'colornav[sweep]'"


def _err(message: str) -> None:
    typer.echo(message, err=True)


def _interrupt(signum: int, frame: FrameType | None) -> None:
    raise KeyboardInterrupt  # SIGTERM like Ctrl-C: stop, write the summary, exit 130


def _option_problem(workers: int | None, retries: int, tensorboard: Path | None) -> str | None:
    """The first bad option, as its one line, or None."""
    if tensorboard is not None:
        try:
            board.require()
        except board.MissingTensorBoard as exc:
            return str(exc)
    if workers is not None and workers < 1:
        return f"--workers {workers}: must be at least 1"
    if retries < 0:
        return f"--retries {retries}: must be at least 0"
    return None


def board_name(job: Job) -> str:
    """A job's TensorBoard run: its run folder's name without the digest, e.g.
    `room-eta=0.2-s3` (colornav.sweep.naming)."""
    parts = setting_parts(job.overrides, job.iterations_scale)
    return "-".join([rundir.safe_name(job.scenario_name), *parts, f"s{job.seed}"])


def _write_boards(jobs: Sequence[Job], records: Sequence[dict[str, Any]], folder: Path) -> None:
    """Each finished job's metrics.csv as TensorBoard scalars under FOLDER/<board_name>."""
    for job, rec in zip(jobs, records, strict=True):
        if rec["status"] == "ok":
            classes = list(load_scenario(job.run_dir / rundir.CONFIG).classes)
            board.write_run(job.run_dir, folder / board_name(job), classes)


def run_sweep(
    scenarios: Sequence[Path],
    seeds: str,
    sets: Sequence[str],
    workers: int | None,
    scheduler: str | None,
    out: Path | None,
    retries: int,
    eval_scenario: Path | None,
    quiet: bool,
    command: str,
    dashboard: bool = False,
    tensorboard: Path | None = None,
    iterations_scale: float = 1.0,
) -> int:
    try:
        import distributed  # noqa: F401
    except ImportError:
        _err(INSTALL_HINT)
        return 2

    problem = _option_problem(workers, retries, tensorboard)
    if problem is not None:
        _err(problem)
        return 2
    try:
        seed_list = parse_seeds(seeds)
        grid = [parse_set(text) for text in sets]
        jobs = build_jobs(scenarios, seed_list, grid, out or ".", eval_scenario, iterations_scale)
    except SweepError as exc:
        _err(str(exc))
        return 2
    if out is None:  # stable by default, so the same command finds its sweep again
        names = "+".join(rundir.safe_name(n) for n in dict.fromkeys(j.scenario_name for j in jobs))
        out = Path("results/sweeps") / names
        where = str(out.resolve())
        jobs = [dataclasses.replace(j, out_dir=where) for j in jobs]
    if out.exists() and not out.is_dir():
        _err(f"{out}: exists and is not a folder")
        return 2
    try:
        out.mkdir(parents=True, exist_ok=True)
        lock = FolderLock(out).acquire()  # one sweep command per folder; jobs lock their own
    except rundir.RunDirError as exc:
        _err(str(exc))
        return 2
    except OSError as exc:
        _err(f"{exc.filename or out}: cannot write: {exc.strerror or exc}")
        return 2
    try:
        with lock:
            atomic.atomic_write_json(
                out / SWEEP_JSON,
                {
                    "command": command,
                    "scenarios": [str(s) for s in scenarios],
                    "seeds": seed_list,
                    "parameters": {p: v for p, v in grid},
                    "eval_scenario": None if eval_scenario is None else str(eval_scenario),
                    "iterations_scale": iterations_scale,
                    "jobs": [j.job_id for j in jobs],
                    "started": rundir.timestamp(),
                },
            )
            old = signal.signal(signal.SIGTERM, _interrupt)
            try:
                records = run_jobs(
                    jobs,
                    workers,
                    scheduler,
                    retries,
                    progress=not quiet,
                    quiet=quiet,
                    dashboard=dashboard,
                )
            except KeyboardInterrupt:
                path = write_summary(out, jobs)  # from the job folders: finished ones are kept
                _err(
                    "interrupted; finished jobs are kept, rerun the same command to resume "
                    f"({path})"
                )
                return 130
            except OSError as exc:  # the scheduler cannot be reached (timeout, refused)
                msg = (str(exc).splitlines() or [type(exc).__name__])[0].strip("'\"")
                _err(f"--scheduler {scheduler}: cannot connect ({msg})")
                return 2
            finally:
                signal.signal(signal.SIGTERM, old)
            path = write_summary(out, jobs, records)
            if tensorboard is not None:
                _write_boards(jobs, records, tensorboard)
            failed = [r for r in records if r["status"] != "ok"]
            for r in failed:
                _err(
                    f"failed: {out / r['run_dir']}: {r['error']} (after {r['attempts']} attempt(s))"
                )
            if not quiet:
                reused = sum(bool(r.get("reused")) for r in records)
                params = ", ".join(parameters(jobs)) or "none"
                ok = len(records) - len(failed)
                _err(
                    f"{len(records)} job(s) (parameters: {params}): {ok} ok "
                    f"({reused} already done), {len(failed)} failed"
                )
            typer.echo(str(path))
            return 1 if failed else 0
    except OSError as exc:  # a full disk while writing sweep.json or summary.csv
        _err(f"{exc.filename or out}: cannot write: {exc.strerror or exc}")
        return 2


def run_plot_sweep(out_dir: Path, dest: Path | None, band: str) -> int:
    # lazy: matplotlib: ~0.7 s of start-up
    from colornav.plotting.sweep import (
        SweepPlotError,
        plot_sweep,
    )

    try:
        paths = plot_sweep(out_dir, dest, band)
    except SweepPlotError as exc:
        _err(str(exc))
        return 2
    for p in paths:
        typer.echo(str(p))
    return 0
