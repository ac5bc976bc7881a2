"""A reproduce job's folder is committed once: files written without a wait each, the whole
folder synced, then the completion marker, then the move into place (crash-safe: a job is
complete or run again, never half-read as complete)."""

from __future__ import annotations

import json
import os
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from colornav.reproduce import study
from colornav.run import rundir
from colornav.store import atomic, npz


def test_a_write_without_durability_has_the_same_bytes_and_no_fsync(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    arrays = {"x": np.arange(5, dtype=np.float32), "ids": np.asarray(["a", "bc"], dtype=np.str_)}
    npz.save_npz_reproducible(tmp_path / "a.npz", arrays)
    atomic.atomic_write_json(tmp_path / "a.json", {"k": [1, 2.5]})
    synced: list[int] = []
    monkeypatch.setattr(os, "fsync", lambda fd: synced.append(fd))
    npz.save_npz_reproducible(tmp_path / "b.npz", arrays, durable=False)
    atomic.atomic_write_json(tmp_path / "b.json", {"k": [1, 2.5]}, durable=False)
    assert synced == []
    assert (tmp_path / "a.npz").read_bytes() == (tmp_path / "b.npz").read_bytes()
    assert (tmp_path / "a.json").read_bytes() == (tmp_path / "b.json").read_bytes()
    assert not list(tmp_path.glob(".*.tmp"))  # still temp file + rename


def test_sync_tree_syncs_every_file_then_the_folders_deepest_first(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    (tmp_path / "traj" / "deep").mkdir(parents=True)
    for name in ("record.json", "traj/a.npz", "traj/deep/b.npz"):
        (tmp_path / name).write_bytes(b"x")
    seen: list[Path] = []
    monkeypatch.setattr(atomic, "fsync_path", lambda p: seen.append(Path(p)))
    atomic.sync_tree(tmp_path)
    files = [p for p in seen if p.is_file()]
    dirs = [p for p in seen if p.is_dir()]
    assert sorted(files) == sorted(
        tmp_path / n for n in ("record.json", "traj/a.npz", "traj/deep/b.npz")
    )
    assert dirs == [tmp_path / "traj" / "deep", tmp_path / "traj", tmp_path]
    assert seen == files + dirs  # the files before any folder


def test_fsync_path_syncs_a_file_and_a_folder(tmp_path: Path) -> None:
    (tmp_path / "f").write_bytes(b"x")
    atomic.fsync_path(tmp_path / "f")
    atomic.fsync_path(tmp_path)
    with pytest.raises(OSError):
        atomic.fsync_path(tmp_path / "absent")


def test_the_job_folder_is_synced_before_its_marker_and_moved_after(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    order: list[str] = []

    def protocol(spec: Any, seed: int, out: Path, keep: Any, controls: Any) -> dict[str, Any]:
        (out / "traj").mkdir()
        npz.save_npz_reproducible(out / "traj" / "p.npz", {"x": np.zeros(3)}, durable=False)
        return {"train": [], "tests": {}}

    sync, mark = atomic.sync_tree, rundir.mark_complete

    def synced(folder: Path) -> None:
        assert not rundir.is_complete(folder)
        order.append("sync")
        sync(folder)

    def marked(folder: Path) -> None:
        assert Path(folder).parent.name == ".tmp"  # not in place yet
        order.append("mark")
        mark(folder)

    monkeypatch.setattr(study, "run_protocol", protocol)
    monkeypatch.setattr(atomic, "sync_tree", synced)
    monkeypatch.setattr(rundir, "mark_complete", marked)
    vs = [v for v in study.variants() if v.name == "scratch-octagon"]
    job = study.make_jobs(vs, [0], tmp_path, quick=True)[0]
    rec = study.run_reproduce_job(job)
    assert order == ["sync", "mark"]
    assert rec["status"] == "ok" and rundir.is_complete(job.run_dir)
    assert json.loads((job.run_dir / study.RECORD).read_text())["seed"] == 0
    assert (job.run_dir / "traj" / "p.npz").is_file()
