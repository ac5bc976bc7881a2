"""Issue 14, writes: no `--out` replaces what is not a regular file; a full disk during an append
names the file and leaves meta.json saying `failed`.
"""

from __future__ import annotations

import errno
import os
import stat
from pathlib import Path
from typing import Any

import pytest
from typer.testing import CliRunner

from colornav.cli.main import app
from colornav.run import rundir
from colornav.store.atomic import atomic_write_text, check_target
from tests.helpers import SCENARIOS
from tests.helpers.reliability import assert_clean_refusal

TINY = SCENARIOS / "tiny.yaml"


def _special(tmp_path: Path, kind: str) -> Path:
    p = tmp_path / f"target-{kind}.png"
    if kind == "fifo":
        os.mkfifo(p)
    elif kind == "folder":
        p.mkdir()
    elif kind == "device":
        if os.geteuid() != 0:
            pytest.skip("making a device node needs root")
        os.mknod(p, 0o666 | stat.S_IFCHR, os.makedev(1, 7))  # what /dev/full is
    return p


@pytest.mark.parametrize("kind", ["fifo", "folder", "device"])
def test_show_out_refuses_what_is_not_a_regular_file(tmp_path: Path, kind: str) -> None:
    target = _special(tmp_path, kind)
    mode = os.lstat(target).st_mode
    result = CliRunner().invoke(app, ["show", str(TINY), "--out", str(target)])
    assert result.exit_code == 2, result.output
    (line,) = assert_clean_refusal(result.stderr, [str(target)])
    assert "not a regular file" in line
    assert os.lstat(target).st_mode == mode, "the special file was replaced"
    assert [p.name for p in tmp_path.iterdir()] == [target.name], "a temp file was left"


def test_every_atomic_write_refuses_a_fifo(tmp_path: Path) -> None:
    fifo = _special(tmp_path, "fifo")
    with pytest.raises(OSError) as info:
        atomic_write_text(fifo, "x")
    assert info.value.filename == str(fifo) and info.value.errno == errno.EEXIST
    check_target(tmp_path / "missing.txt")  # absent, a file or a symlink: fine
    (tmp_path / "f.txt").write_text("old")
    atomic_write_text(tmp_path / "f.txt", "new")
    (tmp_path / "link.txt").symlink_to(fifo)
    atomic_write_text(tmp_path / "link.txt", "new")  # the link is replaced, never the FIFO
    assert stat.S_ISFIFO(os.lstat(fifo).st_mode)


def test_train_out_refuses_a_fifo(tmp_path: Path) -> None:
    fifo = _special(tmp_path, "fifo")
    result = CliRunner().invoke(app, ["train", str(TINY), "--out", str(fifo), "-q"])
    assert result.exit_code == 2, result.output
    assert_clean_refusal(result.stderr, [str(fifo)])
    assert stat.S_ISFIFO(os.lstat(fifo).st_mode)


def test_a_full_disk_during_an_append_names_the_log_and_marks_the_run_failed(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    # ENOSPC when an append to metrics.csv is made durable (delayed allocation reports it at
    # fsync; a buffered write reports it at flush): the error carries no file name of its own.
    out = tmp_path / "run"
    real = os.fsync

    def fsync(fd: int) -> None:
        name = os.readlink(f"/proc/self/fd/{fd}")
        if name.endswith(rundir.METRICS) and os.path.getsize(name) > 400:
            raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))
        real(fd)

    if not Path("/proc/self/fd").is_dir():
        pytest.skip("needs /proc/self/fd to tell the files apart")
    monkeypatch.setattr(os, "fsync", fsync)
    result = CliRunner().invoke(
        app, ["train", str(TINY), "--out", str(out), "--checkpoint-every", "50", "--window", "20"]
    )
    monkeypatch.setattr(os, "fsync", real)
    assert result.exit_code == 2, result.output
    (line,) = assert_clean_refusal(result.stderr, [str(out / rundir.METRICS)])
    assert line == f"{out / rundir.METRICS}: cannot write: No space left on device"
    meta: dict[str, Any] = rundir.read_meta(out)
    assert meta["status"] == "failed" and "No space left" in meta["error"]
    assert not rundir.is_complete(out)
    result = CliRunner().invoke(app, ["resume", str(out), "-q"])  # space again: it finishes
    assert result.exit_code == 0, result.output
    assert rundir.is_complete(out)
