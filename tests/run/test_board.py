"""`--tensorboard DIR` (issue 17): metrics windows, passes and per-class rates as TensorBoard
scalars (tensorboardX), read back from the event files."""

from __future__ import annotations

import struct
from collections import defaultdict
from pathlib import Path

import pytest
from typer.testing import CliRunner

from colornav.cli.main import app
from colornav.run import board, rundir
from tests.helpers.run import MULTI

event_pb2 = pytest.importorskip("tensorboardX.proto.event_pb2")


def read_scalars(folder: Path) -> dict[str, dict[int, float]]:
    """{tag: {step: value}} of every event file under `folder` (TFRecord framing: length,
    its CRC, the Event proto, its CRC), later files overriding earlier ones."""
    out: dict[str, dict[int, float]] = defaultdict(dict)
    for path in sorted(folder.glob("events.out.tfevents.*")):
        data = path.read_bytes()
        i = 0
        while i < len(data):
            (n,) = struct.unpack("<Q", data[i : i + 8])
            event = event_pb2.Event.FromString(data[i + 12 : i + 12 + n])
            i += 12 + n + 4
            for v in event.summary.value:
                out[v.tag][event.step] = v.simple_value
    return dict(out)


def test_train_writes_every_metrics_row(tmp_path: Path) -> None:
    scenario = tmp_path / "multi.yaml"
    scenario.write_text(MULTI)
    run, logs = tmp_path / "run", tmp_path / "tb"
    args = ["train", str(scenario), "--out", str(run), "--iterations-scale", "0.2", "-q"]
    r = CliRunner().invoke(app, [*args, "--window", "100", "--tensorboard", str(logs)])
    assert r.exit_code == 0, r.output
    got = read_scalars(logs)
    rows = rundir.read_csv(run / rundir.METRICS)
    windows = [w for w in rows if w["kind"] == "window"]
    coll = got["window/collisions_per_1000"]
    assert sorted(coll) == sorted(int(w["global_iteration"]) for w in windows)
    for w in windows:
        step, n = int(w["global_iteration"]), int(w["iterations"])
        assert coll[step] == pytest.approx(1000 * int(w["collisions"]) / n)
        want = 1000 * int(w["episodes[wall]"]) / n
        assert got["class/wall/episodes_per_1000"][step] == pytest.approx(want)
        assert got["class/food/captures"][step] == int(w["captures[food]"])
    passes = [p for p in rows if p["kind"] == "pass"]
    assert len(got["pass/captures_per_1000"]) == len(passes)


def test_scalars_of_an_old_row_and_curves(tmp_path: Path) -> None:
    old = {k: "1" for k in rundir.METRICS_COLUMNS} | {"kind": "window", "iterations": "500"}
    tags = board.scalars(old, ["wall"])  # a run folder written before the class columns
    assert tags["window/collisions_per_1000"] == 2.0 and not any("class/" in t for t in tags)
    rows = [
        {
            "agent": "paper",
            "seed": 0,
            "step": 100,
            "collisions_per_1000": 5.0,
            "captures_per_1000": 0.0,
            "reward": -1.0,
        },
        {
            "agent": "random",
            "seed": 1,
            "step": 100,
            "collisions_per_1000": 9.0,
            "captures_per_1000": 1.0,
            "reward": 0.5,
        },
    ]
    board.write_curves(rows, tmp_path)
    assert read_scalars(tmp_path / "random-s1")["baseline/collisions_per_1000"] == {100: 9.0}
    assert read_scalars(tmp_path / "paper-s0")["baseline/reward"] == {100: -1.0}
