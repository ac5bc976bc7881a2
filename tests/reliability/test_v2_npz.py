"""Issue 14, checkpoints: hostile .npy headers and deeply nested JSON in a checkpoint.

A header is a promise the data need not keep: `|V0` with shape (10**18,) is 262 bytes of file
that np.load spent hours on; `params_json` of `"[" * 100000` was a RecursionError traceback. Each
must be refused by `eval --checkpoint` and `resume` with exit 2 and one line naming the file,
quickly, touching nothing.
"""

from __future__ import annotations

import io
import json
import shutil
import zipfile
from collections.abc import Callable
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

from colornav.cli.main import app
from colornav.run import rundir
from colornav.store import npz
from colornav.store.npz import CheckpointError, load_npz
from tests.helpers.reliability import assert_clean_refusal, folder_bytes, run_colornav
from tests.helpers.reliability_v2 import interrupted_run


def npy_bytes(
    descr: str, shape: str, data: bytes = b"", version: tuple[int, int] = (1, 0)
) -> bytes:
    """A .npy member with the header we choose (numpy would never write most of these)."""
    header = f"{{'descr': {descr}, 'fortran_order': False, 'shape': {shape}, }}".encode("latin1")
    size = 2 if version == (1, 0) else 4
    pad = 64 - (10 + size - 2 + len(header) + 1) % 64
    header += b" " * pad + b"\n"
    head = b"\x93NUMPY" + bytes(version) + len(header).to_bytes(size, "little")
    return head + header + data


def zip_of(members: dict[str, bytes]) -> bytes:
    buf = io.BytesIO()
    with zipfile.ZipFile(buf, "w", zipfile.ZIP_STORED) as zf:
        for name, data in members.items():
            zf.writestr(name, data)
    return buf.getvalue()


HOSTILE = {
    "zero-itemsize": npy_bytes("'|V0'", "(10**18,)".replace("10**18", str(10**18))),
    "zero-itemsize-2d": npy_bytes("'|V0'", "(1000000000, 1000000000)"),
    "huge-shape": npy_bytes("'<f8'", "(1000000, 1000000)", b"\0" * 64),
    "more-than-the-member": npy_bytes("'<i8'", "(100,)", b"\0" * 8),
    "structured": npy_bytes("[('a', '<f8'), ('b', '<i4')]", "(2,)", b"\0" * 24),
    "subarray": npy_bytes("('<f8', (2,))", "(2,)", b"\0" * 32),
    "object": npy_bytes("'|O'", "(1,)", b"\0" * 8),
    "datetime": npy_bytes("'<M8[s]'", "(1,)", b"\0" * 8),
    "version-3": npy_bytes("'<f8'", "(1,)", b"\0" * 8, version=(3, 0)),
    "bad-header": b"\x93NUMPY\x01\x00\x10\x00{'descr': x}   \n",
    "not-npy-member": b"just bytes",
}


@pytest.mark.parametrize("name", sorted(HOSTILE))
def test_load_npz_refuses_hostile_headers_unread(tmp_path: Path, name: str) -> None:
    f = tmp_path / "x.npz"
    member = "a.bin" if name == "not-npy-member" else "a.npy"
    f.write_bytes(zip_of({member: HOSTILE[name]}))
    with pytest.raises(CheckpointError) as info:
        load_npz(f)
    assert str(info.value).startswith(str(f)) and "\n" not in str(info.value)


def test_load_npz_still_reads_every_kind_a_checkpoint_holds(tmp_path: Path) -> None:
    arrays = {
        "f": np.arange(6, dtype=np.float64).reshape(2, 3),
        "i": np.array(3, dtype=np.int64),
        "b": np.array([True, False]),
        "u": np.array("text"),
        "s": np.array([b"ab"]),
        "c": np.zeros(2, dtype=np.complex128),
        "empty": np.zeros((0, 2), dtype=np.int64),
    }
    npz.save_npz_reproducible(tmp_path / "ok.npz", arrays)
    back = load_npz(tmp_path / "ok.npz")
    assert all(np.array_equal(back[k], arrays[k]) for k in arrays)


def test_the_262_byte_zero_itemsize_checkpoint_does_not_hang_eval(tmp_path: Path) -> None:
    f = tmp_path / "v0.npz"
    f.write_bytes(zip_of({"format_version.npy": HOSTILE["zero-itemsize"]}))
    assert len(f.read_bytes()) < 400
    done = run_colornav(["eval", "--checkpoint", str(f), "--json"], timeout=60)
    assert done.returncode == 2, done.stderr
    (line,) = assert_clean_refusal(done.stderr, [str(f)])
    assert "zero-byte items" in line


@pytest.fixture(scope="module")
def killed(tmp_path_factory: pytest.TempPathFactory) -> Path:
    return interrupted_run(tmp_path_factory.mktemp("v2npz") / "run")


def _resume_refuses(killed: Path, tmp_path: Path, damage: Callable[[Path], None]) -> str:
    run = tmp_path / "run"
    shutil.copytree(killed, run)
    ckpt = rundir.list_checkpoints(run)[-1][1]
    damage(ckpt)
    before = folder_bytes(run)
    result = CliRunner().invoke(app, ["resume", str(run), "-q"])
    assert result.exit_code == 2, result.output
    assert result.exception is None or isinstance(result.exception, SystemExit), result.exception
    (line,) = assert_clean_refusal(result.stderr, [str(ckpt), str(run)])
    assert folder_bytes(run) == before
    eval_result = CliRunner().invoke(app, ["eval", "--checkpoint", str(ckpt), "--json"])
    assert eval_result.exit_code == 2, eval_result.output
    assert_clean_refusal(eval_result.stderr, [str(ckpt)])
    return line


def _add_member(name: str, data: bytes) -> Callable[[Path], None]:
    def damage(ckpt: Path) -> None:
        with zipfile.ZipFile(ckpt, "a") as zf:
            zf.writestr(name, data)

    return damage


def _text(key: str, text: str) -> Callable[[Path], None]:
    def damage(ckpt: Path) -> None:
        arrays = load_npz(ckpt)
        if key == "params_json":
            arrays[key] = np.frombuffer(text.encode(), dtype=np.uint8).copy()
        else:
            arrays[key] = np.array(text)
        npz.save_npz_reproducible(ckpt, arrays)

    return damage


def test_resume_refuses_a_zero_itemsize_member(killed: Path, tmp_path: Path) -> None:
    line = _resume_refuses(killed, tmp_path, _add_member("run/evil.npy", HOSTILE["zero-itemsize"]))
    assert "zero-byte items" in line


@pytest.mark.parametrize("key", ["params_json", "run/state_json"])
def test_deeply_nested_json_in_a_checkpoint(killed: Path, tmp_path: Path, key: str) -> None:
    line = _resume_refuses(killed, tmp_path, _text(key, "[" * 100_000))
    assert "nested too deeply" in line


def test_a_state_json_that_is_a_huge_flat_list(killed: Path, tmp_path: Path) -> None:
    line = _resume_refuses(
        killed, tmp_path, _text("run/state_json", json.dumps(list(range(10**5))))
    )
    assert len(line) < 400
