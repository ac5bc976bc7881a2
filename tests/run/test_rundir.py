"""Run-folder primitives: atomic writes, CSV logs and their truncation, checkpoint pruning."""

from __future__ import annotations

import json
import os
from pathlib import Path

import pytest

from colornav.run import rundir
from colornav.run.lock import claim_run_dir
from colornav.store import atomic, npz


def test_atomic_write_replaces_and_leaves_no_temp(tmp_path: Path) -> None:
    p = tmp_path / "a.json"
    atomic.atomic_write_json(p, {"b": 1, "a": [1.5, 2]})
    atomic.atomic_write_json(p, {"b": 2, "a": 0.1})
    assert json.loads(p.read_text()) == {"a": 0.1, "b": 2}
    assert p.read_text().index('"a"') < p.read_text().index('"b"')  # sorted keys: stable bytes
    assert [q.name for q in tmp_path.iterdir()] == ["a.json"]


def test_atomic_write_failure_keeps_old_file(tmp_path: Path) -> None:
    p = tmp_path / "a.json"
    atomic.atomic_write_json(p, {"ok": 1})
    with pytest.raises(ValueError):
        atomic.atomic_write_json(p, {"bad": float("nan")})  # not JSON: refused before replacing
    assert json.loads(p.read_text()) == {"ok": 1}
    assert [q.name for q in tmp_path.iterdir()] == ["a.json"]


def test_csv_log_formats_exactly_and_truncates_back(tmp_path: Path) -> None:
    p = tmp_path / "m.csv"
    with rundir.CsvLog(p, ["a", "b", "c"]) as log:
        log.write({"a": 1, "b": 0.1 + 0.2, "c": "x,y"})
        size, rows = log.sync()
        log.write({"a": 2, "b": True, "c": "z"})
    assert p.read_text() == 'a,b,c\n1,0.30000000000000004,"x,y"\n2,1,z\n'
    assert (size, rows) == (len('a,b,c\n1,0.30000000000000004,"x,y"\n'), 1)
    rundir.truncate_log(p, size, rows)
    assert rundir.read_csv(p) == [{"a": "1", "b": "0.30000000000000004", "c": "x,y"}]
    with rundir.CsvLog(p, ["a", "b", "c"]) as log:  # reopening appends, no second header
        assert log.rows == 1
        log.write({"a": 3, "b": 1.0, "c": ""})
    assert p.read_text().count("a,b,c") == 1 and rundir.count_rows(p) == 2


def test_truncate_refuses_a_log_shorter_than_recorded(tmp_path: Path) -> None:
    p = tmp_path / "m.csv"
    p.write_text("a\n1\n")
    with pytest.raises(rundir.RunDirError, match="bytes on disk"):
        rundir.truncate_log(p, 100, 5)
    with pytest.raises(rundir.RunDirError, match="rows after truncation"):
        rundir.truncate_log(p, 4, 3)


def test_prune_keeps_last_two_periodic_and_a_newer_interrupt(tmp_path: Path) -> None:
    d = tmp_path / rundir.CHECKPOINTS
    d.mkdir()

    def present() -> list[int]:
        return [i for i, _ in rundir.list_checkpoints(tmp_path)]

    for i in (1000, 1234):
        (d / rundir.checkpoint_name(i)).write_bytes(b"x")
    rundir.prune_checkpoints(tmp_path, every=1000)
    assert present() == [1000, 1234]  # the interrupt checkpoint is the newest state: kept
    (d / rundir.checkpoint_name(2000)).write_bytes(b"x")
    rundir.prune_checkpoints(tmp_path, every=1000)
    assert present() == [1000, 2000]  # same set as a run that was never interrupted
    for i in (2500, 3000):
        (d / rundir.checkpoint_name(i)).write_bytes(b"x")
    rundir.prune_checkpoints(tmp_path, every=1000, final=True)
    assert present() == [2000, 3000]


def test_run_dir_naming_and_completion(tmp_path: Path) -> None:
    a = rundir.new_run_dir(tmp_path, "my scenario/1", 7)
    b = rundir.new_run_dir(tmp_path, "my scenario/1", 7)
    assert a != b and a.parent == b.parent == tmp_path / "my_scenario_1"
    assert a.name.endswith("_s7")
    with pytest.raises(rundir.RunDirError, match="not a colornav run folder"):
        rundir.require_complete(a)
    (a / rundir.CONFIG).write_text("x")
    rundir.write_meta(a, {"status": "running"})
    with pytest.raises(rundir.RunDirError, match="incomplete"):
        rundir.require_complete(a)
    rundir.mark_complete(a)
    assert rundir.require_complete(a) == a
    with pytest.raises(rundir.RunDirError, match="not empty: it holds a complete run"):
        claim_run_dir(a)
    os.remove(a / rundir.DONE)
    with pytest.raises(rundir.RunDirError, match="use `colornav resume"):
        claim_run_dir(a)


def test_save_npz_is_reproducible_and_loadable(tmp_path: Path) -> None:
    import numpy as np

    arrays = {"a/x": np.arange(5, dtype=np.float32), "s": np.array("text")}
    npz.save_npz_reproducible(tmp_path / "1.npz", arrays)
    npz.save_npz_reproducible(tmp_path / "2.npz", arrays)
    assert (tmp_path / "1.npz").read_bytes() == (tmp_path / "2.npz").read_bytes()
    with np.load(tmp_path / "1.npz", allow_pickle=False) as z:
        assert z["a/x"].dtype == np.float32 and str(z["s"]) == "text"
    with pytest.raises(ValueError):
        npz.save_npz_reproducible(tmp_path / "3.npz", {"o": np.array([object()])})
    assert not (tmp_path / "3.npz").exists()
