"""Disk full during a run: a clear one-line error, the previous checkpoint intact, and a run that
resumes (once there is space again) to the same results as one that never failed.

Two ways to fill the disk: a simulated ENOSPC at every single atomic write of a run in turn (half
the bytes written, then the error), and, where the tests run as root, a real tmpfs too small for
the run (skipped elsewhere).
"""

from __future__ import annotations

import errno
import os
import shutil
import subprocess
import uuid
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest
from typer.testing import CliRunner

from colornav.cli.main import app
from colornav.run import rundir
from colornav.store.npz import load_npz
from tests.helpers import SCENARIOS
from tests.helpers.reliability import (
    assert_clean_refusal,
    assert_same_results,
    record,
    run_colornav,
)

SCENARIO = (
    (SCENARIOS / "tiny.yaml")
    .read_text(encoding="utf-8")
    .replace("iterations: 200", "iterations: 150\n    repeat: 2")
)
ARGS = ["--seed", "2", "--checkpoint-every", "50", "--window", "20", "-q"]


class _FullDisk:
    """A file object that writes half of what it is given, then fails as a full disk does."""

    def __init__(self, f: Any) -> None:
        self._f = f

    def write(self, data: bytes) -> int:
        self._f.write(bytes(data)[: len(data) // 2])
        self._f.flush()
        raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))

    def __getattr__(self, name: str) -> Any:
        return getattr(self._f, name)

    def __enter__(self) -> _FullDisk:
        return self

    def __exit__(self, *exc: object) -> None:
        self._f.close()


def _train(scenario: Path, out: Path) -> Any:
    return CliRunner().invoke(app, ["train", str(scenario), "--out", str(out), *ARGS])


@pytest.fixture(scope="module")
def scenario(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, Path, int]:
    """(scenario file, uninterrupted run, number of atomic writes that run makes)."""
    base = tmp_path_factory.mktemp("full")
    path = base / "full.yaml"
    path.write_text(SCENARIO, encoding="utf-8")
    real = os.fdopen
    count = {"n": 0}

    def counting(fd: int, *a: Any, **kw: Any) -> Any:
        count["n"] += 1
        return real(fd, *a, **kw)

    os.fdopen = counting  # type: ignore[assignment]
    try:
        result = _train(path, base / "reference")
    finally:
        os.fdopen = real
    assert result.exit_code == 0, result.output
    return path, base / "reference", count["n"]


def _check_after_failure(run: Path, reference: Path) -> None:
    """The folder holds no half file, every checkpoint in it loads, and resume finishes it."""
    assert not rundir.is_complete(run)
    leftovers = [p for p in run.rglob("*.tmp")]
    assert not leftovers, leftovers
    for _, ckpt in rundir.list_checkpoints(run):
        load_npz(ckpt)  # raises if damaged
    if not (run / rundir.META).is_file() or not (run / rundir.CONFIG).is_file():
        return  # failed while being set up: not a run folder, and resume says so
    result = CliRunner().invoke(app, ["resume", str(run), "-q"])
    assert result.exit_code == 0, result.output
    assert_same_results(run, reference)


def test_a_full_disk_at_every_write_in_turn(
    scenario: tuple[Path, Path, int], tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    path, reference, writes = scenario
    real = os.fdopen
    failed = 0
    for k in range(1, writes + 1):
        count = {"n": 0}

        def fdopen(fd: int, *a: Any, _k: int = k, _count: dict[str, int] = count, **kw: Any) -> Any:
            f = real(fd, *a, **kw)
            _count["n"] += 1
            return _FullDisk(f) if _count["n"] == _k else f

        run = tmp_path / f"run{k}"
        monkeypatch.setattr(os, "fdopen", fdopen)
        result = _train(path, run)
        monkeypatch.setattr(os, "fdopen", real)
        assert result.exit_code == 2, (k, result.output)
        assert result.exception is None or isinstance(result.exception, SystemExit)
        lines = assert_clean_refusal(result.stderr, [str(run), "/"])
        assert len(lines) == 1 and "No space left on device" in lines[0], lines
        failed += 1
        _check_after_failure(run, reference)
    record("disk_full_simulated", writes_failed=failed)


@pytest.fixture
def small_tmpfs(tmp_path: Path) -> Iterator[Path]:
    mount = tmp_path / f"tmpfs-{uuid.uuid4().hex[:8]}"
    mount.mkdir()
    if shutil.which("mount") is None or os.geteuid() != 0:
        pytest.skip("needs root to mount a tmpfs")
    done = subprocess.run(
        ["mount", "-t", "tmpfs", "-o", "size=96k", "tmpfs", str(mount)], capture_output=True
    )
    if done.returncode != 0:
        pytest.skip(f"cannot mount a tmpfs here: {done.stderr.decode(errors='replace').strip()}")
    try:
        yield mount
    finally:
        subprocess.run(["umount", "-l", str(mount)], capture_output=True)


def test_a_real_full_tmpfs(scenario: tuple[Path, Path, int], small_tmpfs: Path) -> None:
    path, reference, _ = scenario
    run = small_tmpfs / "run"
    done = run_colornav(["train", str(path), "--out", str(run), *ARGS], timeout=120)
    assert done.returncode == 2, done.stderr
    lines = assert_clean_refusal(done.stderr, [str(run)])
    assert len(lines) == 1 and "No space left on device" in lines[0], lines
    ckpts = rundir.list_checkpoints(run)
    assert ckpts, "the disk filled before the first checkpoint: make the tmpfs bigger"
    for _, ckpt in ckpts:
        load_npz(ckpt)
    assert not list(run.rglob("*.tmp"))
    # Space comes back: the run resumes from its last checkpoint to the uninterrupted result.
    subprocess.run(["mount", "-o", "remount,size=16m", str(small_tmpfs)], check=True)
    done = run_colornav(["resume", str(run), "-q"], timeout=120)
    assert done.returncode == 0, done.stderr
    assert_same_results(run, reference)
    record("disk_full_tmpfs", checkpoints_before_full=len(ckpts))
