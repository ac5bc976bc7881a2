"""`sweep --dashboard` (issue 17): Dask's dashboard only when asked, on a free port."""

from __future__ import annotations

from pathlib import Path

import pytest

from colornav.sweep import build_jobs, run_jobs
from tests.sweep.test_sweep import write_scenario

pytest.importorskip("distributed")


@pytest.mark.filterwarnings("error:Port .* is already in use")
@pytest.mark.parametrize("dashboard", [False, True])
def test_dashboard_is_opt_in(
    tmp_path: Path, capfd: pytest.CaptureFixture[str], dashboard: bool
) -> None:
    jobs = build_jobs([write_scenario(tmp_path, 40)], [0], [], tmp_path / "out")
    (rec,) = run_jobs(jobs, workers=1, progress=False, quiet=True, dashboard=dashboard)
    assert rec["status"] == "ok"
    err = capfd.readouterr().err
    assert ("Dask dashboard: http://" in err) == dashboard
    assert "8787" not in err  # no fixed port, so no "already in use" warning


def test_tensorboard_runs_named_by_settings(tmp_path: Path) -> None:
    from colornav.cli.sweeps import _write_boards, board_name
    from colornav.sweep import parse_set
    from tests.run.test_board import read_scalars

    jobs = build_jobs(
        [write_scenario(tmp_path, 40)], [3], [parse_set("brain.eta=0.2")], tmp_path / "out"
    )
    records = run_jobs(jobs, workers=0, progress=False, quiet=True)  # in-process
    assert board_name(jobs[0]) == f"{jobs[0].scenario_name}-eta=0.2-s3"
    _write_boards(jobs, records, tmp_path / "tb")
    got = read_scalars(tmp_path / "tb" / board_name(jobs[0]))
    assert "window/collisions_per_1000" in got and "pass/collisions_per_1000" in got


def _worker_config(job: object) -> dict[str, object]:
    """A job function that reports the Dask config its worker runs under."""
    import dask

    keys = ("distributed.admin.tick.interval", "distributed.worker.profile.enabled")
    return {"status": "ok", "config": {k: dask.config.get(k) for k in keys}}


@pytest.mark.parametrize("dashboard", [False, True])
def test_local_workers_run_with_slow_housekeeping(tmp_path: Path, dashboard: bool) -> None:
    import dask

    from colornav.sweep.engine import LOCAL_CONFIG

    jobs = build_jobs([write_scenario(tmp_path, 40)], [0], [], tmp_path / "out")
    (rec,) = run_jobs(
        jobs, workers=1, progress=False, quiet=True, fn=_worker_config, dashboard=dashboard
    )
    tick = "distributed.admin.tick.interval"
    assert rec["config"][tick] == LOCAL_CONFIG[tick]
    # the profile (10 ms stack samples) only for the dashboard, which shows it
    assert rec["config"]["distributed.worker.profile.enabled"] is dashboard
    assert dask.config.get(tick) != LOCAL_CONFIG[tick]  # the caller's config is left as it was
