"""Attacks issue 14 did not name, tried after its fixes: those that broke something are fixed and
kept here as regression tests, with those that held."""

from __future__ import annotations

import os
import shutil
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

from colornav.cli.main import app
from colornav.run import rundir
from colornav.store import npz
from colornav.store.npz import load_npz
from tests.helpers import SCENARIOS
from tests.helpers.reliability import assert_clean_refusal
from tests.helpers.reliability_v2 import interrupted_run, refuse_resume

TINY = SCENARIOS / "tiny.yaml"


@pytest.fixture(scope="module")
def killed(tmp_path_factory: pytest.TempPathFactory) -> Path:
    return interrupted_run(tmp_path_factory.mktemp("v2more") / "run")


def test_a_planted_lock_symlink_is_never_followed(tmp_path: Path) -> None:
    # Broke: train opened the link's target read-write (as root: any file) to lock it.
    victim = tmp_path / "victim.txt"
    victim.write_text("precious")
    out = tmp_path / "d"
    out.mkdir()
    (out / ".lock").symlink_to(victim)
    result = CliRunner().invoke(app, ["train", str(TINY), "--out", str(out), "-q"])
    assert result.exit_code == 2, result.output
    assert_clean_refusal(result.stderr, [str(out)])
    assert victim.read_text() == "precious" and (out / ".lock").is_symlink()


def test_the_scenario_inside_a_checkpoint_may_not_include(killed: Path, tmp_path: Path) -> None:
    # Broke: the embedded scenario's includes were resolved from the current folder, so a
    # checkpoint from elsewhere made `eval` read the reader's own files.
    run = tmp_path / "run"
    shutil.copytree(killed, run)
    ckpt = run / rundir.FINAL_CHECKPOINT if (run / rundir.FINAL_CHECKPOINT).exists() else None
    ckpt = ckpt or rundir.list_checkpoints(run)[-1][1]
    shutil.copy(TINY, tmp_path / "other.yaml")
    arrays = load_npz(ckpt)
    text = str(arrays["run/scenario_yaml"]).replace(
        "curriculum:", f"curriculum:\n- include: {tmp_path / 'other.yaml'}", 1
    )
    arrays["run/scenario_yaml"] = np.array(text)
    npz.save_npz_reproducible(ckpt, arrays)
    result = CliRunner().invoke(app, ["eval", "--checkpoint", str(ckpt), "--json"])
    assert result.exit_code == 2, result.output
    (line,) = assert_clean_refusal(result.stderr, [str(ckpt)])
    assert "self-contained" in line


def test_an_include_symlink_loop(tmp_path: Path) -> None:  # held
    (tmp_path / "a.yaml").symlink_to("b.yaml")
    (tmp_path / "b.yaml").symlink_to("a.yaml")
    top = tmp_path / "top.yaml"
    top.write_text(
        "name: t\nclasses:\n  wall: {hue: 0.5, behaviour: repulsive}\ncurriculum:\n"
        "  - include: a.yaml\n"
    )
    result = CliRunner().invoke(app, ["validate", str(top)])
    assert result.exit_code == 2
    (line,) = assert_clean_refusal(result.stderr, [str(tmp_path)])
    assert "symbolic links" in line


def test_a_newest_checkpoint_that_links_to_dev_zero(killed: Path, tmp_path: Path) -> None:  # held
    run = tmp_path / "run"
    shutil.copytree(killed, run)
    (run / rundir.CHECKPOINTS / "ckpt_999999.npz").symlink_to("/dev/zero")
    line = refuse_resume(run, [str(run)])
    assert "not a regular file" in line


def test_a_pose_spool_that_is_a_fifo(killed: Path, tmp_path: Path) -> None:  # held: no hang
    run = tmp_path / "run"
    shutil.copytree(killed, run)
    (spool,) = (run / rundir.TRAJECTORIES).glob(".*.part")
    spool.unlink()
    os.mkfifo(spool)
    refuse_resume(run, [str(spool), str(run)])


@pytest.mark.parametrize("out", ["file", "/proc/x"])
def test_reproduce_out_that_cannot_be_a_folder(tmp_path: Path, out: str) -> None:
    # Broke: FileExistsError / FileNotFoundError tracebacks from mkdir.
    target = tmp_path / "file" if out == "file" else Path(out)
    if out == "file":
        target.write_text("keep me")
    result = CliRunner().invoke(
        app, ["reproduce", "--seeds", "1", "--quick", "--out", str(target), "-q"]
    )
    assert result.exit_code == 2, result.output
    assert result.exception is None or isinstance(result.exception, SystemExit), result.exception
    (line,) = assert_clean_refusal(result.stderr, [str(target)])
    if out == "file":
        assert target.read_text() == "keep me"


def test_a_job_json_that_is_a_fifo_does_not_hang_the_summary(tmp_path: Path) -> None:
    # Broke: read_json opened the FIFO and waited for a writer forever.
    from colornav.scenario import load_scenario
    from colornav.sweep import write_summary
    from colornav.sweep.job import JOB_JSON, make_job, read_record

    job = make_job(load_scenario(TINY), 0, tmp_path)
    job.run_dir.mkdir(parents=True)
    os.mkfifo(job.run_dir / JOB_JSON)
    assert read_record(job) is None
    assert [r["status"] for r in rundir.read_csv(write_summary(tmp_path, [job]))] == ["pending"]
