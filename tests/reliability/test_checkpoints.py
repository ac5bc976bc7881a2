"""Checkpoints are untrusted input: `colornav eval --checkpoint` and `colornav resume` on damaged,
tampered, foreign and hostile checkpoint files.

Every case must be refused with exit 2 and one line naming the file (or its run folder), no
traceback, no pickle ever unpickled, and nothing else touched: every byte of the run folder is the
same after the refusal as before it.
"""

from __future__ import annotations

import io
import json
import os
import shutil
import signal
import zipfile
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from typer.testing import CliRunner

from colornav.cli.main import app
from colornav.run import rundir, training
from colornav.scenario import parse_scenario
from colornav.store import npz
from colornav.store.npz import load_npz
from colornav.world.arena import World
from tests.helpers import SCENARIOS
from tests.helpers.reliability import assert_clean_refusal, folder_bytes, record, size

TINY = (SCENARIOS / "tiny.yaml").read_text(encoding="utf-8")
TWO_PASSES = TINY.replace("iterations: 200", "iterations: 120\n    repeat: 2")
STOP_AT = 70  # interrupted mid-way through pass 1, after the periodic checkpoint at 40


def _train(out: Path, text: str = TWO_PASSES, stop_at: int | None = None) -> Path:
    """Train in-process; with `stop_at`, a SIGINT arrives during that iteration's world step."""
    scenario = parse_scenario(text, "tiny-test.yaml")
    if stop_at is None:
        return training.train(scenario, 3, out, checkpoint_every=40, window=25)
    original = World.step
    calls = {"n": 0}

    def step(self: World, turn: float) -> Any:
        calls["n"] += 1
        if calls["n"] == stop_at:
            signal.raise_signal(signal.SIGINT)  # the run's own handler turns it into a stop
        return original(self, turn)

    World.step = step  # type: ignore[method-assign]
    try:
        with pytest.raises(training.Interrupted):
            training.train(scenario, 3, out, checkpoint_every=40, window=25)
    finally:
        World.step = original  # type: ignore[method-assign]
    return out


@pytest.fixture(scope="module")
def runs(tmp_path_factory: pytest.TempPathFactory) -> dict[str, Path]:
    base = tmp_path_factory.mktemp("ckpt")
    return {
        "finished": _train(base / "finished"),
        "interrupted": _train(base / "interrupted", stop_at=STOP_AT),
        "other-sensors": _train(
            base / "other",
            TWO_PASSES.replace("classes:", "robot: {sensors: {count: 33}}\nclasses:"),
        ),
    }


# --------------------------------------------------------------------------- damage


def _rewrite(path: Path, change: Callable[[dict[str, np.ndarray]], None]) -> None:
    arrays = load_npz(path)
    change(arrays)
    npz.save_npz_reproducible(path, arrays)


def _state(path: Path, change: Callable[[dict[str, Any]], None]) -> None:
    def edit(a: dict[str, np.ndarray]) -> None:
        state = json.loads(str(a["run/state_json"]))
        change(state)
        a["run/state_json"] = np.array(json.dumps(state, sort_keys=True))

    _rewrite(path, edit)


def _set(key: str, value: Any) -> Callable[[dict[str, np.ndarray]], None]:
    def edit(a: dict[str, np.ndarray]) -> None:
        a[key] = value(a[key]) if callable(value) else value

    return edit


def _drop(key: str) -> Callable[[dict[str, np.ndarray]], None]:
    def edit(a: dict[str, np.ndarray]) -> None:
        del a[key]

    return edit


class _Payload:
    """Unpickling this creates the marker file: proof that a pickle was (not) loaded."""

    marker = ""

    def __reduce__(self) -> tuple[Any, ...]:
        return (open, (self.marker, "w"))


def _pickled(path: Path, marker: Path) -> None:
    arrays = load_npz(path)
    _Payload.marker = str(marker)
    evil = np.empty(1, dtype=object)
    evil[0] = _Payload()
    buf = io.BytesIO()
    np.savez(buf, **arrays, **{"run/evil": evil})  # np.savez pickles object arrays
    path.write_bytes(buf.getvalue())


# A zip bomb: a few MB that inflate past the unpacked-size limit. At full size it is the real
# limit (1 GiB; 1.28 GB of zeros take ~10 s to deflate); in CI the limit is lowered to 64 MiB.
BOMB_BYTES = size(80_000_000, 1_280_000_000)


@pytest.fixture(autouse=True)
def _bomb_limit(monkeypatch: pytest.MonkeyPatch) -> None:
    if BOMB_BYTES < npz.MAX_NPZ_BYTES:
        monkeypatch.setattr(npz, "MAX_NPZ_BYTES", 64 << 20)


def _zip_bomb(path: Path) -> None:
    with zipfile.ZipFile(path, "w", compression=zipfile.ZIP_DEFLATED, compresslevel=1) as zf:
        with zf.open("brain/pi_w.npy", "w", force_zip64=True) as f:
            header = io.BytesIO()
            np.lib.format.write_array_header_1_0(
                header, {"descr": "<f8", "fortran_order": False, "shape": (BOMB_BYTES // 8,)}
            )
            f.write(header.getvalue())
            zeros = bytes(1 << 22)
            for _ in range(BOMB_BYTES // len(zeros)):
                f.write(zeros)
    assert path.stat().st_size < BOMB_BYTES // 100


def _huge_header(path: Path) -> None:
    header = io.BytesIO()
    np.lib.format.write_array_header_1_0(
        header, {"descr": "<f8", "fortran_order": False, "shape": (10**12,)}
    )
    with zipfile.ZipFile(path, "w") as zf:
        zf.writestr("brain/pi_w.npy", header.getvalue() + bytes(64))


def _flip_middle(path: Path) -> None:
    data = bytearray(path.read_bytes())
    for i in range(len(data) // 2, len(data) // 2 + 64):
        data[i] ^= 0xFF
    path.write_bytes(bytes(data))


def _foreign(runs: dict[str, Path]) -> Callable[[Path], None]:
    def copy(path: Path) -> None:
        other = runs["other-sensors"] / rundir.FINAL_CHECKPOINT
        path.write_bytes(other.read_bytes())

    return copy


TAG = "!!python/object/apply:builtins.open ['{marker}', 'w']"
DAMAGE: dict[str, Callable[..., None]] = {
    "truncated-half": lambda p: p.write_bytes(p.read_bytes()[: p.stat().st_size // 2]),
    "truncated-tail": lambda p: p.write_bytes(p.read_bytes()[:-10]),
    "empty": lambda p: p.write_bytes(b""),
    "not-a-zip": lambda p: p.write_text("just some text\n"),
    "zip-without-arrays": lambda p: zipfile.ZipFile(p, "w").writestr("readme.txt", "hi"),
    "plain-npy": lambda p: (
        np.save(p.with_suffix(".tmp.npy"), np.zeros(3)) or os.replace(p.with_suffix(".tmp.npy"), p)
    ),
    "flipped-bytes": _flip_middle,
    "missing-weights": lambda p: _rewrite(p, _drop("brain/pi_w")),
    "missing-run-state": lambda p: _rewrite(p, _drop("run/state_json")),
    "missing-window-cells": lambda p: _rewrite(p, _drop("run/window/cells")),
    "missing-world-pose": lambda p: _rewrite(p, _drop("world/pose")),
    "wrong-shape": lambda p: _rewrite(p, _set("brain/pi_w", lambda a: a[:, :, :-1].copy())),
    "wrong-dtype": lambda p: _rewrite(p, _set("brain/pi_w", lambda a: a.astype(np.float32))),
    "nan-weights": lambda p: _rewrite(p, _set("brain/act_w", lambda a: a * np.nan)),
    "inf-potentials": lambda p: _rewrite(p, _set("brain/pi_u", lambda a: a + np.inf)),
    "weights-out-of-range": lambda p: _rewrite(p, _set("brain/ar_w", lambda a: a + 2.0)),
    "format-version-2": lambda p: _rewrite(p, _set("format_version", np.array(2))),
    "format-version-float": lambda p: _rewrite(p, _set("format_version", np.array(1.0))),
    "run-format": lambda p: _rewrite(p, _set("run/format", np.array("colornav-run/99"))),
    "tampered-hash": lambda p: _rewrite(p, _set("config_hash", lambda a: a[::-1].copy())),
    "tampered-params": lambda p: _rewrite(
        p,
        _set(
            "params_json",
            lambda a: np.frombuffer(
                a.tobytes().replace(b'"eta": 0.4', b'"eta": 0.9'), dtype=np.uint8
            ).copy(),
        ),
    ),
    "state-not-json": lambda p: _rewrite(p, _set("run/state_json", np.array("{not json"))),
    "state-without-seed": lambda p: _state(p, lambda s: s.pop("seed")),
    "state-without-logs": lambda p: _state(p, lambda s: s.pop("logs")),
    "state-cursor-past-end": lambda p: _state(p, lambda s: s["cursor"].update(stage_index=9)),
    "state-bad-rng": lambda p: _state(p, lambda s: s["rng"]["brain"].update(state="garbage")),
    # a valid PCG64 state or count, only not this run's: only the digest tells (the tamper
    # fuzzer's finds)
    "state-rng-replaced": lambda p: _state(
        p, lambda s: s["rng"]["brain"]["state"].update(inc=10**30)
    ),
    "state-tally-raised": lambda p: _state(p, lambda s: s["pass"].update(collisions=10**30)),
    "state-digest": lambda p: _state(p, lambda s: s.update(digest="0" * 64)),
    "state-logs-too-long": lambda p: _state(
        p, lambda s: s["logs"]["metrics"].__setitem__(0, 10**9)
    ),
    "world-pose-nan": lambda p: _rewrite(p, _set("world/pose", lambda a: a * np.nan)),
    "world-alive-wrong-size": lambda p: _rewrite(p, _set("world/alive", np.ones(7, dtype=bool))),
    "zip-bomb": _zip_bomb,
    "huge-header": _huge_header,
}
# Parts of a run checkpoint that only `resume` reads (eval needs the brain and the scenario).
RESUME_ONLY = {
    "missing-world-pose",
    "world-pose-nan",
    "world-alive-wrong-size",
    "state-bad-rng",
    "state-logs-too-long",
    "missing-window-cells",
}


def _prepare(runs: dict[str, Path], which: str, tmp: Path) -> tuple[Path, Path]:
    run = tmp / which
    shutil.copytree(runs[which], run)
    if which == "finished":
        return run, run / rundir.FINAL_CHECKPOINT
    # As if killed a little after its checkpoint: rows past the recorded sizes, which a resume
    # would cut, so a refusal that comes after the cut shows up as changed bytes.
    for log in (rundir.METRICS, rundir.EVENTS):
        with open(run / log, "a", encoding="utf-8") as f:
            f.write("window,corridor,0,1,7")
    return run, rundir.list_checkpoints(run)[-1][1]


def _apply(name: str, path: Path, runs: dict[str, Path], marker: Path) -> None:
    if name == "pickled-object":
        _pickled(path, marker)
    elif name == "scenario-with-tag":
        _rewrite(path, _set("run/scenario_yaml", np.array(TAG.format(marker=marker))))
    elif name == "foreign-brain":
        _foreign(runs)(path)
    else:
        DAMAGE[name](path)


ALL = sorted([*DAMAGE, "pickled-object", "scenario-with-tag", "foreign-brain"])
REFUSED: list[str] = []


@pytest.mark.parametrize("name", ALL)
def test_eval_refuses_a_damaged_checkpoint_and_touches_nothing(
    runs: dict[str, Path], tmp_path: Path, name: str
) -> None:
    if name in RESUME_ONLY:
        pytest.skip("a finished run's checkpoint holds no world state")
    run, ckpt = _prepare(runs, "finished", tmp_path)
    marker = tmp_path / "pwned"
    _apply(name, ckpt, runs, marker)
    before = folder_bytes(run)
    args = ["eval", "--checkpoint", str(ckpt), "--json"]
    if name == "foreign-brain":  # a 33-sensor brain evaluated in the 67-sensor scenario
        args.insert(1, str(run / rundir.CONFIG))
    result = CliRunner().invoke(app, args)
    assert result.exit_code == 2, (result.exit_code, result.output)
    assert result.exception is None or isinstance(result.exception, SystemExit), result.exception
    lines = assert_clean_refusal(result.stderr, [str(ckpt)])
    assert len(lines) == 1, lines
    assert result.stdout == ""
    assert not marker.exists(), "a pickle or tag ran code"
    assert folder_bytes(run) == before
    REFUSED.append(f"eval:{name}")


@pytest.mark.parametrize("name", ALL)
def test_resume_refuses_a_damaged_checkpoint_and_touches_nothing(
    runs: dict[str, Path], tmp_path: Path, name: str
) -> None:
    run, ckpt = _prepare(runs, "interrupted", tmp_path)
    marker = tmp_path / "pwned"
    _apply(name, ckpt, runs, marker)
    before = folder_bytes(run)
    result = CliRunner().invoke(app, ["resume", str(run), "-q"])
    assert result.exit_code == 2, (result.exit_code, result.output)
    assert result.exception is None or isinstance(result.exception, SystemExit), result.exception
    lines = assert_clean_refusal(result.stderr, [str(ckpt), str(run)])
    assert len(lines) == 1, lines
    assert not marker.exists(), "a pickle or tag ran code"
    assert folder_bytes(run) == before
    REFUSED.append(f"resume:{name}")


def test_checkpoint_paths_that_are_not_files(runs: dict[str, Path], tmp_path: Path) -> None:
    fifo = tmp_path / "fifo.npz"
    os.mkfifo(fifo)  # opening it for reading would block forever
    folder = tmp_path / "folder.npz"
    folder.mkdir()
    link = tmp_path / "zero.npz"
    link.symlink_to("/dev/zero")
    for path in (fifo, folder, link, tmp_path / "missing.npz"):
        result = CliRunner().invoke(app, ["eval", "--checkpoint", str(path), "--json"])
        assert result.exit_code == 2, result.output
        assert_clean_refusal(result.stderr, [str(path)])


def test_an_intact_checkpoint_still_works(runs: dict[str, Path], tmp_path: Path) -> None:
    # The refusals above are not a checkpoint reader that refuses everything.
    run, ckpt = _prepare(runs, "finished", tmp_path)
    result = CliRunner().invoke(app, ["eval", "--checkpoint", str(ckpt), "--json"])
    assert result.exit_code == 0, result.output
    assert json.loads(result.stdout)["total"]["iterations"] == 240
    run, _ = _prepare(runs, "interrupted", tmp_path / "i")
    result = CliRunner().invoke(app, ["resume", str(run), "-q"])
    assert result.exit_code == 0, result.output
    assert rundir.is_complete(run)


@pytest.fixture(scope="module", autouse=True)
def _figures() -> Iterator[None]:
    yield
    record("checkpoints", refused=len(REFUSED), cases=len(ALL))
