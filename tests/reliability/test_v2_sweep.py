"""Issue 14, sweep bookkeeping: damaged job.json records, `--out` that cannot be a sweep folder,
seeds past 2**64 - 1. Tracebacks before (AttributeError, KeyError, ValueError, FileExistsError,
OverflowError); now a damaged record counts as absent (the job runs again and rewrites it) and bad
options are one line, exit 2.
"""

from __future__ import annotations

import json
from collections.abc import Callable
from pathlib import Path
from typing import Any

import pytest
from typer.testing import CliRunner

from colornav.cli.main import app
from colornav.run import rundir
from colornav.scenario import load_scenario
from colornav.store import atomic
from colornav.sweep import SweepError, parse_seeds, write_summary
from colornav.sweep.job import JOB_JSON, completed_record, make_job, read_record
from tests.helpers import SCENARIOS

TINY = SCENARIOS / "tiny.yaml"


def _good(job: Any) -> dict[str, Any]:
    return {
        "job": job.describe(),
        "status": "ok",
        "attempts": 1,
        "error": None,
        "run_dir": f"runs/{job.job_id}",
        "train": None,
        "eval": None,
        "metrics": {"train_first_collisions_per_1000": 1.0},
        "finished": "now",
    }


DAMAGE: dict[str, Callable[[dict[str, Any]], None]] = {
    "job-text": lambda r: r.__setitem__("job", "x"),
    "job-id-number": lambda r: r["job"].__setitem__("job_id", 7),
    "attempts-deleted": lambda r: r.pop("attempts"),
    "attempts-text": lambda r: r.__setitem__("attempts", "2"),
    "run-dir-deleted": lambda r: r.pop("run_dir"),
    "metrics-text": lambda r: r.__setitem__("metrics", "zzz"),
    "metrics-values": lambda r: r.__setitem__("metrics", {"train_first_captures_per_1000": "x"}),
    "metrics-unknown": lambda r: r.__setitem__("metrics", {"job_id": 1.0}),
    "status-other": lambda r: r.__setitem__("status", "done"),
    "error-list": lambda r: r.__setitem__("error", ["x"]),
}


@pytest.mark.parametrize("name", sorted(DAMAGE))
def test_a_damaged_job_json_counts_as_absent(tmp_path: Path, name: str) -> None:
    job = make_job(load_scenario(TINY), 0, tmp_path)
    job.run_dir.mkdir(parents=True)
    rec = _good(job)
    assert read_record(job) is None
    atomic.atomic_write_json(job.run_dir / JOB_JSON, rec)
    assert read_record(job) == rec  # the well-formed one is read
    DAMAGE[name](rec)
    (job.run_dir / JOB_JSON).write_text(json.dumps(rec))
    assert read_record(job) is None and completed_record(job) is None
    path = write_summary(tmp_path, [job])  # no traceback: the job is listed as pending
    rows = rundir.read_csv(path)
    assert [r["status"] for r in rows] == ["pending"]


@pytest.mark.parametrize(
    "text",
    ["18446744073709551616", "0:18446744073709551617", "1" + "0" * 30, "0:10000000000", "9" * 5000],
)
def test_seeds_past_the_bound_or_too_many(text: str) -> None:
    with pytest.raises(SweepError) as info:
        parse_seeds(text)
    assert len(str(info.value)) < 200


def test_seeds_at_the_bound_still_parse() -> None:
    assert parse_seeds("5,18446744073709551615") == [5, 2**64 - 1]
    assert parse_seeds("18446744073709551614:18446744073709551616") == [2**64 - 2, 2**64 - 1]


def _sweep(tmp_path: Path, *extra: str) -> Any:
    pytest.importorskip("distributed")
    return CliRunner().invoke(app, ["sweep", str(TINY), "--seeds", "1", "-q", *extra])


def test_sweep_out_an_existing_file(tmp_path: Path) -> None:
    f = tmp_path / "file"
    f.write_text("keep me")
    result = _sweep(tmp_path, "--out", str(f))
    assert result.exit_code == 2, result.output
    assert result.stderr.strip() == f"{f}: exists and is not a folder"
    assert f.read_text() == "keep me"


def test_sweep_out_under_proc(tmp_path: Path) -> None:
    result = _sweep(tmp_path, "--out", "/proc/x")
    assert result.exit_code == 2, result.output
    (line,) = result.stderr.strip().splitlines()
    assert line.startswith("/proc/x") and "cannot write" in line and "Traceback" not in line


@pytest.mark.parametrize(
    ("seeds", "says"),
    [
        ("18446744073709551616", "more than 100,000 seeds"),  # N: a count
        ("0,18446744073709551616", "seeds must be <= 18446744073709551615"),
    ],
)
def test_sweep_seeds_past_2_64(tmp_path: Path, seeds: str, says: str) -> None:
    result = _sweep(tmp_path, "--seeds", seeds, "--out", str(tmp_path / "s"))
    assert result.exit_code == 2, result.output
    (line,) = result.stderr.strip().splitlines()
    assert says in line
    assert not (tmp_path / "s").exists()
