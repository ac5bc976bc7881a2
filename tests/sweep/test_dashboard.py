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
