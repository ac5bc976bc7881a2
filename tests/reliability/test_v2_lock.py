"""Issue 14, concurrent commands: one command at a time in a run folder (colornav.run.lock).

Two `colornav resume RUN` at once used to both fail and leave metrics.csv with duplicate rows, so
that every later resume refused; two `train --out D` into one empty D both passed the emptiness
check. Now the second command says in one line that the folder is in use (exit 2), whatever the
timing, and the folder ends as if one command had run alone.
"""

from __future__ import annotations

import os
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
from typer.testing import CliRunner

from colornav.cli.main import app
from colornav.run import rundir
from colornav.run.lock import LOCK_NAME, FolderLock, claim_run_dir
from colornav.run.rundir import RunDirError
from tests.helpers import SCENARIOS
from tests.helpers.reliability import assert_same_results, env, folder_bytes
from tests.helpers.reliability_v2 import TWO_PASSES, interrupted_run, refuse_resume, train_stopped

# Long enough that two commands started together overlap (a few seconds of training).
LONG = TWO_PASSES.replace("iterations: 120", "iterations: 6000")


@pytest.fixture(scope="module")
def stopped(tmp_path_factory: pytest.TempPathFactory) -> dict[str, Path]:
    base = tmp_path_factory.mktemp("v2lock")
    return {
        "short": interrupted_run(base / "short"),
        "long": train_stopped(base / "long", 300, LONG),
        "long-reference": train_stopped(base / "long-reference", None, LONG),
    }


def test_a_held_run_folder_refuses_resume_in_one_line(
    stopped: dict[str, Path], tmp_path: Path
) -> None:
    run = tmp_path / "run"
    shutil.copytree(stopped["short"], run)
    with FolderLock(run):
        line = refuse_resume(run, [str(run)])
    assert "in use by another colornav command" in line
    assert not (run / LOCK_NAME).exists(), "the lock file outlived its holder"
    result = CliRunner().invoke(app, ["resume", str(run), "-q"])  # free again: it resumes
    assert result.exit_code == 0, result.output


def test_a_held_empty_folder_refuses_train(tmp_path: Path) -> None:
    out = tmp_path / "d"
    with claim_run_dir(out):
        result = CliRunner().invoke(
            app, ["train", str(SCENARIOS / "tiny.yaml"), "--out", str(out), "-q"]
        )
        assert result.exit_code == 2, result.output
        assert result.stderr.strip() == (
            f"{out}: in use by another colornav command (train, resume or sweep); "
            "try again once it has finished"
        )
        assert [p.name for p in out.iterdir()] == [LOCK_NAME]  # nothing written by the refused one
    assert list(out.iterdir()) == []


def test_no_lock_file_is_left_in_a_run_folder(tmp_path: Path) -> None:
    out = tmp_path / "d"
    result = CliRunner().invoke(
        app, ["train", str(SCENARIOS / "tiny.yaml"), "--out", str(out), "-q"]
    )
    assert result.exit_code == 0, result.output
    assert not (out / LOCK_NAME).exists()


def _popen(*args: str) -> subprocess.Popen[str]:
    return subprocess.Popen(
        [sys.executable, "-m", "colornav", *args],
        env=env(),
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )


def _both(a: list[str], b: list[str]) -> list[tuple[int, str]]:
    procs = [_popen(*a), _popen(*b)]
    out = []
    for p in procs:
        _, err = p.communicate(timeout=300)
        out.append((p.returncode, err))
    return out


def _metric_rows(run: Path) -> list[str]:
    return (run / rundir.METRICS).read_text().splitlines()[1:]


def test_two_trains_into_one_empty_folder_at_once(tmp_path: Path) -> None:
    scenario = tmp_path / "long.yaml"
    scenario.write_text(LONG)
    out = tmp_path / "d"
    out.mkdir()
    args = ["train", str(scenario), "--seed", "3", "--out", str(out), "-q"]
    results = sorted(_both(args, args))
    assert [code for code, _ in results] == [0, 2], results
    err = results[1][1].strip()
    assert "Traceback" not in err and len(err.splitlines()) == 1, err
    assert "in use by another colornav command" in err or "folder is not empty" in err
    assert rundir.is_complete(out)
    assert rundir.read_meta(out)["status"] == "complete"
    rows = _metric_rows(out)
    assert len(rows) == len(set(rows)), "doubled metrics rows"


def test_two_resumes_at_once(stopped: dict[str, Path], tmp_path: Path) -> None:
    run = tmp_path / "run"
    shutil.copytree(stopped["long"], run)
    results = sorted(_both(["resume", str(run), "-q"], ["resume", str(run), "-q"]))
    assert [code for code, _ in results] == [0, 2], results
    err = results[1][1].strip()
    assert len(err.splitlines()) == 1 and "Traceback" not in err, err
    assert "in use" in err or "already complete" in err
    assert_same_results(run, stopped["long-reference"])


def test_a_killed_holder_leaves_the_folder_free(tmp_path: Path) -> None:
    folder = tmp_path / "f"
    folder.mkdir()
    code = (
        "import sys, time; from pathlib import Path; from colornav.run.lock import FolderLock;"
        "FolderLock(Path(sys.argv[1])).acquire(); print('held', flush=True); time.sleep(60)"
    )
    holder = subprocess.Popen(
        [sys.executable, "-c", code, str(folder)], env=env(), stdout=subprocess.PIPE, text=True
    )
    try:
        assert holder.stdout is not None and holder.stdout.readline().strip() == "held"
        with pytest.raises(RunDirError, match="in use"):
            FolderLock(folder).acquire()
    finally:
        os.kill(holder.pid, signal.SIGKILL)
        holder.wait()
    lock = FolderLock(folder).acquire()  # the OS dropped the dead process's lock
    lock.release()


def test_a_waiting_holder_gets_the_lock_after_release(tmp_path: Path) -> None:
    # A sweep job's duplicate attempt waits (wait=True) instead of being refused; the lock file
    # removed by the first holder must not let two holders in.
    folder = tmp_path / "f"
    folder.mkdir()
    first = FolderLock(folder).acquire()
    code = (
        "import sys; from pathlib import Path; from colornav.run.lock import FolderLock;"
        "l = FolderLock(Path(sys.argv[1])).acquire(wait=True); print('got', flush=True)"
    )
    waiter = subprocess.Popen(
        [sys.executable, "-c", code, str(folder)], env=env(), stdout=subprocess.PIPE, text=True
    )
    time.sleep(1.0)
    assert waiter.poll() is None, "the waiter did not wait"
    first.release()
    out, _ = waiter.communicate(timeout=60)
    assert out.strip() == "got"


def test_a_held_sweep_folder_refuses_a_second_sweep(tmp_path: Path) -> None:
    pytest.importorskip("distributed")
    out = tmp_path / "sweep"
    out.mkdir()
    before = folder_bytes(out)
    with FolderLock(out):
        result = CliRunner().invoke(
            app, ["sweep", str(SCENARIOS / "tiny.yaml"), "--seeds", "1", "--out", str(out), "-q"]
        )
    assert result.exit_code == 2, result.output
    assert result.stderr.strip().startswith(f"{out}: in use by another colornav command")
    assert folder_bytes(out) == before
