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

from colornav.store.atomic import atomic_write_bytes, check_target

MAX_NPZ_BYTES = 1 << 30
"""Largest total unpacked size of the arrays `load_npz` reads (1 GiB, ~20 times the checkpoint of
the largest brain a scenario allows): a 2 MB zip bomb inflating to gigabytes is refused unread."""


Arrays = dict[str, NDArray[np.generic]]
ARRAY_KINDS = "biufcSU"  # bool, ints, floats, complex, bytes and text: all a checkpoint holds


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
    check_target(path)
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
            infos = zf.infolist()
            unpacked = sum(info.file_size for info in infos)
            if unpacked <= MAX_NPZ_BYTES:
                for info in infos:
                    _check_member(path, zf, info)
    except (OSError, ValueError, zipfile.BadZipFile, EOFError, zlib.error):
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


def _check_member(path: Path, zf: zipfile.ZipFile, info: zipfile.ZipInfo) -> None:
    """Refuse a member whose .npy header numpy would act on badly, reading the header only.

    A header is a promise the data may not keep: `|V0` (zero bytes an item) with shape (10**18,)
    is a few bytes of file that np.load spends hours building; an object dtype would be a pickle.
    The array's bytes (dims x itemsize, in Python ints) must fit in the member the zip declares.
    """
    if not info.filename.endswith(".npy"):
        raise CheckpointError(f"{path}: member {info.filename[:40]!r} is not an array (.npy)")
    with zf.open(info) as fh:
        version = np.lib.format.read_magic(fh)
        if version == (1, 0):
            shape, _, dtype = np.lib.format.read_array_header_1_0(fh)
        elif version == (2, 0):
            shape, _, dtype = np.lib.format.read_array_header_2_0(fh)
        else:
            raise CheckpointError(f"{path}: {info.filename[:40]}: .npy format {version} refused")
    name = info.filename[:40]
    if dtype.hasobject:
        raise CheckpointError(
            f"{path}: unreadable checkpoint: holds pickled (object) arrays, refused"
        )
    if dtype.itemsize == 0:
        raise CheckpointError(f"{path}: {name}: array of zero-byte items ({dtype}) refused")
    if dtype.kind not in ARRAY_KINDS or dtype.fields is not None or dtype.subdtype is not None:
        raise CheckpointError(f"{path}: {name}: unsupported array type {str(dtype)[:20]}")
    n = 1
    for dim in shape:
        n *= int(dim)
    if n * dtype.itemsize > info.file_size:
        raise CheckpointError(
            f"{path}: {name}: header claims {n * dtype.itemsize:,} bytes of data in a "
            f"{info.file_size:,}-byte member"
        )


def save_npz_reproducible(
    path: Path, arrays: Mapping[str, np.ndarray], durable: bool = True
) -> None:
    """Write an .npz atomically and reproducibly: equal arrays give equal bytes.

    numpy.savez stamps every member with the current time, so two identical runs would differ; here
    every member carries a fixed date, and object arrays are refused (allow_pickle=False).
    `durable=False`: no fsync (`atomic.atomic_write_bytes`; the folder's commit syncs it).
    """
    buf = io.BytesIO()
    with zipfile.ZipFile(buf, "w", compression=zipfile.ZIP_STORED) as zf:
        for key, value in arrays.items():
            member = io.BytesIO()
            np.lib.format.write_array(member, np.asanyarray(value), allow_pickle=False)
            info = zipfile.ZipInfo(f"{key}.npy", date_time=(1980, 1, 1, 0, 0, 0))
            info.external_attr = 0o644 << 16
            zf.writestr(info, member.getvalue())
    atomic_write_bytes(path, buf.getvalue(), durable)
