"""One command at a time in a run folder (or a sweep folder, or a sweep job): an OS file lock.

Two `colornav resume RUN` at once used to interleave their rows in metrics.csv, and two
`train --out D` into one empty D both passed the emptiness check. Now every command that writes a
folder first holds `FOLDER/.lock`, locked with filelock's `lock_descriptor` (flock on Unix,
LockFileEx on Windows): the OS drops the lock when the process dies, even by SIGKILL, so a killed
run never stays locked. The second command is refused in one line (`RunDirError`), or, for a
duplicate attempt of a sweep job, waits its turn.

The lock file is removed on release, so a finished folder holds exactly the files it always
held. Removing a lock file is racy unless the holder checks, once locked, that the path still
names the file it locked; `acquire` does (else it locked a file just removed, and tries again).
"""

from __future__ import annotations

import os
from pathlib import Path
from types import TracebackType

from filelock import lock_descriptor, unlock_descriptor

from colornav.run.rundir import DONE, RunDirError

LOCK_NAME = ".lock"


class FolderLock:
    """The lock of one folder; `acquire()` / `release()`, or `with FolderLock(...).acquire():`."""

    def __init__(self, folder: Path, lock_file: Path | None = None) -> None:
        self.folder = Path(folder)
        self.path = lock_file if lock_file is not None else self.folder / LOCK_NAME
        self._fd: int | None = None

    def acquire(self, wait: bool = False) -> FolderLock:
        """Hold the lock, or raise RunDirError saying the folder is in use (`wait`: block)."""
        while self._fd is None:
            # O_NOFOLLOW: a `.lock` planted as a symlink (to /etc/passwd, say) is never opened.
            flags = os.O_RDWR | os.O_CREAT | getattr(os, "O_NOFOLLOW", 0)
            fd = os.open(self.path, flags, 0o644)
            try:
                got = lock_descriptor(fd, blocking=wait)
            except OSError:
                os.close(fd)
                raise
            if not got:
                os.close(fd)
                raise RunDirError(
                    f"{self.folder}: in use by another colornav command (train, resume or "
                    "sweep); try again once it has finished"
                )
            try:
                same = os.path.samestat(os.fstat(fd), os.stat(self.path))
            except FileNotFoundError:
                same = False  # its holder removed it while we waited: lock the new one
            if same:
                self._fd = fd
            else:
                unlock_descriptor(fd)
                os.close(fd)
        return self

    def release(self) -> None:
        if self._fd is None:
            return
        fd, self._fd = self._fd, None
        try:
            self.path.unlink(missing_ok=True)  # while still locked: see the module docstring
        except OSError:
            pass  # a read-only folder keeps its lock file; it holds nothing
        finally:
            unlock_descriptor(fd)
            os.close(fd)

    @property
    def held(self) -> bool:
        return self._fd is not None

    def __enter__(self) -> FolderLock:
        return self.acquire() if not self.held else self

    def __exit__(
        self,
        kind: type[BaseException] | None,
        exc: BaseException | None,
        tb: TracebackType | None,
    ) -> None:
        self.release()


def claim_run_dir(path: Path) -> FolderLock:
    """Use `path` as a new run folder, atomically: create it (or accept it if it exists and is
    empty) and lock it before looking, so two commands cannot both find it empty."""
    path = Path(path)
    if path.exists() and not path.is_dir():
        raise RunDirError(f"{path}: exists and is not a folder")
    path.mkdir(parents=True, exist_ok=True)
    lock = FolderLock(path).acquire()
    if any(p.name != LOCK_NAME for p in path.iterdir()):
        lock.release()
        if (path / DONE).is_file():  # a finished run: resuming it would do nothing (issue 17)
            raise RunDirError(
                f"{path}: folder is not empty: it holds a complete run; choose another --out"
            )
        raise RunDirError(f"{path}: folder is not empty (use `colornav resume {path}` to continue)")
    return lock
