"""Atomic writes: a reader sees the old file or the new one, never half of either.

Each writer makes a temp file in the target's folder, fsyncs it, gives it the permissions a plain
open() would have, and renames it over the target (os.replace).
"""

from __future__ import annotations

import errno
import json
import os
import stat
import tempfile
from pathlib import Path
from typing import Any


def _read_umask() -> int:
    mask = os.umask(0o022)
    os.umask(mask)
    return mask


_UMASK = _read_umask()  # read once, at import, while nothing else runs


def make_readable(path: Path) -> None:
    """Give a temp file the permissions a plain open() would have (mkstemp makes it 0600)."""
    os.chmod(path, 0o666 & ~_UMASK)


def check_target(path: Path) -> None:
    """Refuse to replace what is not a regular file: os.replace would put a file where a FIFO,
    a socket or a device node was (as root, `--out /dev/full` replaced the device with a PNG), or
    fail on a folder only after all the work. A symlink is replaced itself, never its target."""
    try:
        mode = os.lstat(path).st_mode
    except FileNotFoundError:
        return
    except OSError:
        return  # unreadable parent etc.: the write itself reports it, naming the file
    if not (stat.S_ISREG(mode) or stat.S_ISLNK(mode)):
        raise OSError(
            errno.EEXIST, "exists and is not a regular file; refusing to replace it", str(path)
        )


def atomic_write_bytes(path: Path, data: bytes, durable: bool = True) -> None:
    """Write `data` to `path` so that readers see the old file or the new one, never a mix.

    `durable=False` skips the fsync: for a file in a folder that is published later as a
    whole, after `sync_tree` (one pass over the folder instead of a wait per file)."""
    path = Path(path)
    check_target(path)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    try:
        with os.fdopen(fd, "wb") as f:
            f.write(data)
            f.flush()
            if durable:
                os.fsync(f.fileno())
        make_readable(Path(tmp))
        os.replace(tmp, path)
    except OSError as exc:
        Path(tmp).unlink(missing_ok=True)
        if exc.errno and exc.filename is None:  # a failed write (disk full) names no file
            raise OSError(exc.errno, exc.strerror, str(path)) from exc
        raise
    except BaseException:
        # Never leave the temp file behind, whatever interrupted us (disk full, KeyboardInterrupt).
        Path(tmp).unlink(missing_ok=True)
        raise


def atomic_write_text(path: Path, text: str, durable: bool = True) -> None:
    atomic_write_bytes(path, text.encode("utf-8"), durable)


def atomic_write_json(path: Path, obj: Any, durable: bool = True) -> None:
    """Sorted keys and a fixed indent, so equal objects give equal bytes."""
    text = json.dumps(obj, indent=2, sort_keys=True, allow_nan=False) + "\n"
    atomic_write_text(path, text, durable)


def fsync_path(path: Path) -> None:
    """fsync a file or a folder (a folder: its entries, e.g. a rename into it); a platform
    that cannot open a folder skips it."""
    try:
        fd = os.open(path, os.O_RDONLY)
    except OSError:
        if Path(path).is_dir():
            return
        raise
    try:
        os.fsync(fd)
    except OSError:
        if not Path(path).is_dir():
            raise
    finally:
        os.close(fd)


def sync_tree(folder: Path) -> None:
    """Make everything under `folder` durable: every file, then every folder, deepest first.

    The commit of a folder written with `durable=False`: after it, a marker written (durably)
    into the folder promises whole files, as a per-file fsync would have."""
    folder = Path(folder)
    dirs = [folder]
    for root, subdirs, files in os.walk(folder):
        for name in files:
            fsync_path(Path(root) / name)
        dirs += [Path(root) / d for d in subdirs]
    for d in sorted(dirs, key=lambda p: len(p.parts), reverse=True):
        fsync_path(d)
