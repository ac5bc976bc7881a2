"""Atomic .npz checkpoints and brain checkpoints: bit-exact round trip, every bad file refused."""

from __future__ import annotations

import json
import os
import zipfile
from pathlib import Path

import numpy as np
import pytest

from colornav.brain import Brain, BrainParams, preset_params
from colornav.brain.checkpoint import load_checkpoint, save_brain
from colornav.store.npz import CheckpointError, load_npz, save_npz

N = 67


def trained_brain(seed: int = 0, steps: int = 120, params: BrainParams | None = None) -> Brain:
    rng = np.random.default_rng(seed)
    b = Brain(params or BrainParams(), N, 15.0, np.random.default_rng(seed + 1))
    for i in range(steps):
        c = np.zeros(N)
        innate = 0
        if i % 5 == 0:
            c[rng.integers(N)] = 1.0
            innate = int(rng.choice([-1, 1]))
        hue = np.where(rng.random(N) < 0.3, -1.0, rng.choice([0.333, 0.667], N))
        b.step(rng.random(N), hue, c, innate)
    return b


def stimuli(seed: int, steps: int):  # type: ignore[no-untyped-def]
    rng = np.random.default_rng(seed)
    for i in range(steps):
        c = np.zeros(N)
        innate = 0
        if i % 4 == 0:
            c[rng.integers(N)] = 1.0
            innate = -1 if i % 8 else 1
        yield rng.random(N), rng.choice([-1.0, 0.333, 0.667], N), c, innate


def test_npz_round_trip_and_atomic_write(tmp_path: Path) -> None:
    arrays = {"a": np.arange(5, dtype=np.int64), "run/b": np.eye(2), "s": np.array("txt")}
    p = tmp_path / "x.npz"
    save_npz(p, arrays)
    got = load_npz(p)
    assert set(got) == set(arrays)
    for k, v in arrays.items():
        assert got[k].dtype == v.dtype and np.array_equal(got[k], v)
    assert os.listdir(tmp_path) == ["x.npz"]  # no temp file left behind


def test_npz_failed_write_keeps_the_old_file(tmp_path: Path, monkeypatch) -> None:  # type: ignore[no-untyped-def]
    p = tmp_path / "x.npz"
    save_npz(p, {"a": np.arange(3)})

    def boom(*args, **kwargs):  # type: ignore[no-untyped-def]
        raise OSError("disk full")

    monkeypatch.setattr(np, "savez", boom)
    with pytest.raises(OSError, match="disk full"):
        save_npz(p, {"a": np.arange(4)})
    monkeypatch.undo()
    assert load_npz(p)["a"].tolist() == [0, 1, 2]
    assert os.listdir(tmp_path) == ["x.npz"]


def test_npz_refuses_object_arrays(tmp_path: Path) -> None:
    with pytest.raises(CheckpointError, match="object dtype"):
        save_npz(tmp_path / "x.npz", {"a": np.array([{"x": 1}], dtype=object)})
    with pytest.raises(CheckpointError, match="not a numpy array"):
        save_npz(tmp_path / "x.npz", {"a": [1, 2]})  # type: ignore[dict-item]
    assert not (tmp_path / "x.npz").exists()


@pytest.mark.parametrize("damage", ["missing", "truncated", "garbage", "pickled", "npy", "empty"])
def test_npz_damaged_files_are_refused(tmp_path: Path, damage: str) -> None:
    p = tmp_path / "ck.npz"
    if damage != "missing":
        save_npz(p, {"a": np.arange(1000, dtype=np.float64), "b": np.ones((30, 30))})
    raw = p.read_bytes() if p.exists() else b""
    if damage == "truncated":
        p.write_bytes(raw[: len(raw) // 2])
    elif damage == "garbage":
        p.write_bytes(b"\x00\x01 not a zip at all" * 50)
    elif damage == "pickled":
        np.savez(p, a=np.array([{"evil": 1}], dtype=object))
    elif damage == "npy":
        with open(p, "wb") as fh:
            np.save(fh, np.arange(3))
    elif damage == "empty":
        p.write_bytes(b"")
    with pytest.raises(CheckpointError) as info:
        load_npz(p)
    msg = str(info.value)
    assert str(p) in msg and "\n" not in msg


def test_npz_corrupted_member_is_refused(tmp_path: Path) -> None:
    # Flip bytes inside the stored array data: the zip's CRC check must catch it.
    p = tmp_path / "ck.npz"
    save_npz(p, {"a": np.arange(4000, dtype=np.float64)})
    raw = bytearray(p.read_bytes())
    mid = len(raw) // 2
    raw[mid : mid + 16] = bytes(16)
    p.write_bytes(bytes(raw))
    with pytest.raises(CheckpointError, match=str(p.name)):
        load_npz(p)


def test_brain_state_dict_round_trip_is_bit_exact(tmp_path: Path) -> None:
    b = trained_brain()
    p = tmp_path / "brain.npz"
    save_brain(
        p, b, extra={"run/iteration": np.array(120), "run/rng": np.arange(4, dtype=np.uint64)}
    )
    b2, extra = load_checkpoint(p)
    assert extra["run/iteration"] == 120 and extra["run/rng"].dtype == np.uint64
    s1, s2 = b.state_dict(), b2.state_dict()
    assert set(s1) == set(s2)
    for k in s1:
        assert s1[k].dtype == s2[k].dtype and np.array_equal(s1[k], s2[k]), k
    assert b2.config_hash() == b.config_hash() and b2.params == b.params
    for d, h, c, innate in stimuli(7, 200):
        assert b.step(d, h, c, innate) == b2.step(d, h, c, innate)
    for k, v in b.state_dict().items():
        assert np.array_equal(v, b2.state_dict()[k]), k


def test_load_state_dict_in_memory_round_trip() -> None:
    b = trained_brain(3)
    fresh = Brain(BrainParams(), N, 15.0, np.random.default_rng(99))
    fresh.load_state_dict(b.state_dict())
    for d, h, c, innate in stimuli(1, 100):
        assert b.step(d, h, c, innate) == fresh.step(d, h, c, innate)


def test_mismatched_configuration_is_refused(tmp_path: Path) -> None:
    b = trained_brain()
    p = tmp_path / "brain.npz"
    save_brain(p, b)
    assert load_checkpoint(p, params=BrainParams(), n_sensors=N, max_turn=15.0)[0].steps == b.steps
    with pytest.raises(CheckpointError, match="configuration mismatch"):
        load_checkpoint(p, params=BrainParams(eta=0.3))
    with pytest.raises(CheckpointError, match="configuration mismatch"):
        load_checkpoint(p, params=preset_params("literal"))
    with pytest.raises(CheckpointError, match="configuration mismatch"):
        load_checkpoint(p, n_sensors=65)
    with pytest.raises(CheckpointError, match="configuration mismatch"):
        load_checkpoint(p, max_turn=10.0)


def _rewrite(p: Path, **changes: np.ndarray | None) -> None:
    data = load_npz(p)
    for k, v in changes.items():
        key = k.replace("__", "/")
        if v is None:
            del data[key]
        else:
            data[key] = v
    save_npz(p, data)


@pytest.mark.parametrize(
    ("change", "match"),
    [
        ({"format_version": np.array(2)}, "format version 2"),
        ({"format_version": None}, "not a brain checkpoint"),
        ({"config_hash": np.frombuffer(b"0" * 64, dtype=np.uint8)}, "config_hash does not match"),
        ({"brain__pi_u": np.zeros((25, 11))}, "pi_u has shape"),
        ({"brain__act_w": np.zeros((11, 50), dtype=np.float32)}, "act_w has dtype"),
        ({"brain__rr_w": np.full((25, 12), np.nan)}, "rr_w contains NaN"),
        ({"brain__pi_e": np.full((25, 12), 3.0)}, "pi_e outside"),
        ({"brain__ci_m": None}, "missing keys"),
        ({"brain__bogus": np.zeros(2)}, "unknown keys"),
        ({"params_json": np.frombuffer(b"{not json", dtype=np.uint8)}, "bad brain configuration"),
    ],
)
def test_damaged_brain_checkpoints_are_refused(tmp_path: Path, change: dict, match: str) -> None:
    p = tmp_path / "brain.npz"
    save_brain(p, trained_brain())
    _rewrite(p, **change)
    with pytest.raises(CheckpointError, match=match) as info:
        load_checkpoint(p)
    assert str(p) in str(info.value)


def test_tampered_params_are_caught_by_the_hash(tmp_path: Path) -> None:
    p = tmp_path / "brain.npz"
    save_brain(p, trained_brain())
    params = json.loads(load_npz(p)["params_json"].tobytes())
    params["eta"] = 0.1
    text = json.dumps(params).encode()
    _rewrite(p, params_json=np.frombuffer(text, dtype=np.uint8))
    with pytest.raises(CheckpointError, match="config_hash does not match"):
        load_checkpoint(p)


def test_load_state_dict_refuses_without_half_loading() -> None:
    b = trained_brain()
    before = b.state_dict()
    bad = b.state_dict()
    bad["ar_w"] = np.zeros((25, 12))  # valid
    bad["act_w"] = np.full((11, 50), np.inf)  # invalid: nothing may change
    with pytest.raises(CheckpointError, match="act_w"):
        b.load_state_dict(bad)
    for k, v in b.state_dict().items():
        assert np.array_equal(v, before[k]), k


def test_extra_keys_must_not_collide(tmp_path: Path) -> None:
    b = trained_brain(steps=3)
    for key in ("brain/pi_u", "config_hash", "brain/new"):
        with pytest.raises(CheckpointError, match="collides"):
            save_brain(tmp_path / "b.npz", b, extra={key: np.zeros(1)})


def test_checkpoint_holds_no_pickles(tmp_path: Path) -> None:
    p = tmp_path / "brain.npz"
    save_brain(p, trained_brain(steps=5), extra={"run/x": np.zeros(3)})
    with zipfile.ZipFile(p) as z:
        for name in z.namelist():
            with z.open(name) as fh:
                fmt = np.lib.format
                major, _ = fmt.read_magic(fh)
                read = fmt.read_array_header_1_0 if major == 1 else fmt.read_array_header_2_0
                _, _, dtype = read(fh)
                assert not dtype.hasobject, name
