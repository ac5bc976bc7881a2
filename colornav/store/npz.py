"""`.npz` archives of plain arrays: atomic writers and a bounded reader (allow_pickle=False)."""

from __future__ import annotations

import io
import os
import tempfile
import zipfile
import zlib
from collections.abc import Mapping
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from colornav.store.atomic import atomic_write_bytes

MAX_NPZ_BYTES = 1 << 30
"""Largest total unpacked size of the arrays `load_npz` reads (1 GiB, ~20 times the checkpoint of
the largest brain a scenario allows): a 2 MB zip bomb inflating to gigabytes is refused unread."""


Arrays = dict[str, NDArray[np.generic]]


class CheckpointError(Exception):
    """A checkpoint that cannot be written, read or used; the message is one line."""


def save_npz(path: str | os.PathLike[str], arrays: Arrays) -> None:
    """Write `arrays` to `path` atomically (temp file in the same folder, fsync, os.replace)."""
    path = Path(path)
    for key, a in arrays.items():
        if not isinstance(key, str) or not key:
            raise CheckpointError(f"{path}: array names must be non-empty strings, got {key!r}")
        if not isinstance(a, np.ndarray):
            raise CheckpointError(f"{path}: {key} is {type(a).__name__}, not a numpy array")
        if a.dtype.hasobject:
            raise CheckpointError(f"{path}: {key} has object dtype (would need pickle)")
    folder = path.parent if str(path.parent) else Path(".")
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=folder)
    try:
        with os.fdopen(fd, "wb") as fh:
            np.savez(fh, **arrays)  # type: ignore[arg-type]
            fh.flush()
            os.fsync(fh.fileno())
        os.replace(tmp, path)
    except BaseException as exc:
        try:
            os.unlink(tmp)
        except FileNotFoundError:
            pass
        if isinstance(exc, OSError) and exc.errno and exc.filename is None:  # disk full: name it
            raise OSError(exc.errno, exc.strerror, str(path)) from exc
        raise
    try:  # make the rename itself durable; not every platform lets a folder be opened
        dfd = os.open(folder, os.O_RDONLY)
    except OSError:
        return
    try:
        os.fsync(dfd)
    except OSError:
        pass
    finally:
        os.close(dfd)


def load_npz(path: str | os.PathLike[str]) -> Arrays:
    """Every array of the .npz at `path`, read fully with allow_pickle=False.

    Any failure (missing, unreadable, truncated, not a zip, pickled arrays) is a CheckpointError
    naming the file.
    """
    path = Path(path)
    if not path.is_file():
        raise CheckpointError(f"{path}: no such checkpoint file")
    try:  # the sizes the zip directory declares, before anything is inflated
        with zipfile.ZipFile(path) as zf:
            unpacked = sum(info.file_size for info in zf.infolist())
    except (OSError, ValueError, zipfile.BadZipFile):
        unpacked = 0  # not a zip: np.load below says what it is
    if unpacked > MAX_NPZ_BYTES:
        raise CheckpointError(
            f"{path}: arrays would take {unpacked:,} bytes unpacked, more than {MAX_NPZ_BYTES:,}"
        )
    try:
        data = np.load(path, allow_pickle=False)
        if not isinstance(data, np.lib.npyio.NpzFile):
            raise CheckpointError(f"{path}: not an .npz archive")
        with data:
            return {key: np.array(data[key]) for key in data.files}
    except CheckpointError:
        raise
    except ValueError as exc:
        msg = str(exc).splitlines()[0] if str(exc) else type(exc).__name__
        if "pickle" in msg:
            msg = "holds pickled (object) arrays, refused"
        raise CheckpointError(f"{path}: unreadable checkpoint: {msg}") from None
    except (OSError, EOFError, zipfile.BadZipFile, zlib.error, KeyError) as exc:
        msg = str(exc).splitlines()[0] if str(exc) else type(exc).__name__
        raise CheckpointError(f"{path}: unreadable checkpoint: {msg}") from None
    except MemoryError:  # a header claiming a huge shape for a few bytes of data
        raise CheckpointError(f"{path}: unreadable checkpoint: an array too large") from None


def save_npz_reproducible(path: Path, arrays: Mapping[str, np.ndarray]) -> None:
    """Write an .npz atomically and reproducibly: equal arrays give equal bytes.

    numpy.savez stamps every member with the current time, so two identical runs would differ; here
    every member carries a fixed date, and object arrays are refused (allow_pickle=False).
    """
    buf = io.BytesIO()
    with zipfile.ZipFile(buf, "w", compression=zipfile.ZIP_STORED) as zf:
        for key, value in arrays.items():
            member = io.BytesIO()
            np.lib.format.write_array(member, np.asanyarray(value), allow_pickle=False)
            info = zipfile.ZipInfo(f"{key}.npy", date_time=(1980, 1, 1, 0, 0, 0))
            info.external_attr = 0o644 << 16
            zf.writestr(info, member.getvalue())
    atomic_write_bytes(path, buf.getvalue())
