"""Run folders: layout, atomic writers, append-only CSV logs, meta.json and the completion marker.

A run folder holds (names below are the contract other tools read):

    config.yaml          the resolved scenario that was run (scenario.dump_scenario_yaml)
    command.txt          the command line that created the run
    meta.json            versions, seed and its source, git revision, timestamps, status
    metrics.csv          one row per iteration window and one per pass (METRICS_COLUMNS)
    events.csv           one row per contact step (EVENTS_COLUMNS)
    trajectories/        <stage>_p<pass>.npz per finished pass (float32 x, y, heading)
    checkpoints/         ckpt_<global iteration>.npz, the exact training state
    checkpoint.npz       the final state (the trained brain), written when training finishes
    DONE                 the completion marker, written last of all

A folder without DONE is incomplete, whatever else it holds. Every file except the two CSV logs is
written atomically (temp file in the same folder + os.replace), so a reader sees either the old or
the new version, never half of one. The CSV logs are append-only; a checkpoint records their byte
sizes, and resuming truncates them back to those sizes (rows written after the checkpoint are
rewritten identically by the resumed run, so none is lost or duplicated).
"""

from __future__ import annotations

import csv
import io
import json
import os
import platform
import re
import subprocess
from collections.abc import Mapping, Sequence
from datetime import datetime, timezone
from importlib import metadata
from pathlib import Path
from typing import Any

from colornav import __version__
from colornav.store.atomic import atomic_write_json, atomic_write_text

CONFIG = "config.yaml"
COMMAND = "command.txt"
META = "meta.json"
METRICS = "metrics.csv"
EVENTS = "events.csv"
TRAJECTORIES = "trajectories"
CHECKPOINTS = "checkpoints"
FINAL_CHECKPOINT = "checkpoint.npz"
DONE = "DONE"
# `colornav compare RUN --save`: the trained brain beside its untrained control (run.compare);
# `colornav plot` draws the control from it.
COMPARE = "compare.json"

# Counts in a metrics row cover exactly the row's own iterations (a window or a whole pass).
METRICS_COLUMNS = (
    "kind",  # "window" (at most `window` iterations of one pass) or "pass" (the whole pass)
    "stage",  # stage name
    "stage_index",  # 0-based position in the curriculum
    "pass",  # 1-based pass of the stage
    "global_iteration",  # iterations done in the whole run at the end of the row
    "iteration",  # iterations done in this pass at the end of the row
    "iterations",  # iterations the row covers
    "collisions",  # contact episodes with repulsive objects
    "captures",  # attractive objects removed
    "attractive_contacts",  # steps that ended touching an attractive object
    "repulsive_contacts",  # steps that ended touching a repulsive object
    "distance",  # distance travelled by the robot's centre (scenario units)
    "cells_visited",  # distinct cells (one robot diameter wide) the centre was in
    "targets_left",  # attractive objects still in the world at the end of the row
)

CLASS_COUNTS = ("contacts", "episodes", "captures", "objects")
"""The per-class counts (state.ClassCounts), in the order of eval's `by_class` and of
metrics.csv's class columns."""


def class_columns(classes: Sequence[str]) -> list[str]:
    """metrics.csv's per-class columns after the fixed ones, in the scenario's class order:
    `contacts[red]`, `episodes[red]`, `captures[red]`, `objects[red]`, then the next class."""
    return [f"{key}[{name}]" for name in classes for key in CLASS_COUNTS]


def metrics_columns(classes: Sequence[str], existing: Path | None) -> tuple[str, ...]:
    """The header of a run's metrics.csv: METRICS_COLUMNS, then the class columns.

    A run folder written before the class columns (its metrics.csv has exactly METRICS_COLUMNS)
    keeps that header when resumed, so its rows stay one table.
    """
    if existing is not None and existing.is_file() and existing.stat().st_size:
        with open(existing, encoding="utf-8", newline="") as f:
            header = tuple(next(csv.reader([f.readline()]), []))
        if header == METRICS_COLUMNS:
            return METRICS_COLUMNS
    return (*METRICS_COLUMNS, *class_columns(classes))


EVENTS_COLUMNS = (
    "global_iteration",  # 0-based iteration of the whole run at which the contact happened
    "stage",
    "pass",
    "iteration",  # 0-based iteration within the pass
    "x",  # robot centre after the step
    "y",
    "object",  # object id from the scenario (walls: the world's id for them)
    "class",
    "behaviour",  # +1 attractive, -1 repulsive
    "sensor",  # contact sensor index (0 = rightmost)
    "collision",  # 1 on the first step of a contact episode with a repulsive object
    "captured",  # 1 when this step removed the object
)


class RunDirError(Exception):
    """A run folder is missing, incomplete, or not in a state the command can use."""


# --------------------------------------------------------------------------- atomic writes


def remove_temp_files(run_dir: Path) -> None:
    """Delete the temp files atomic writes leave behind when a process is killed mid-write
    (`.<name>.<random>.tmp` in the run folder and its checkpoints/ and trajectories/)."""
    run_dir = Path(run_dir)
    for folder in (run_dir, run_dir / CHECKPOINTS, run_dir / TRAJECTORIES):
        for p in folder.glob(".*.tmp"):
            p.unlink(missing_ok=True)


def read_json(path: Path) -> dict[str, Any]:
    if Path(path).exists() and not Path(path).is_file():  # a FIFO would block the read forever
        raise RunDirError(f"{path}: not a regular file")
    try:
        obj = json.loads(Path(path).read_text(encoding="utf-8"))
    except FileNotFoundError:
        raise RunDirError(f"{path}: missing") from None
    except (OSError, UnicodeDecodeError, json.JSONDecodeError) as exc:
        raise RunDirError(f"{path}: unreadable JSON ({exc})") from None
    if not isinstance(obj, dict):
        raise RunDirError(f"{path}: expected a JSON object")
    return obj


# --------------------------------------------------------------------------- CSV logs


def format_cell(value: Any) -> str:
    """Deterministic text for a CSV cell: repr() of floats is the shortest exact round-trip."""
    if isinstance(value, bool):
        return "1" if value else "0"
    if isinstance(value, float):
        return repr(value)
    return str(value)


def csv_line(values: Sequence[Any]) -> str:
    buf = io.StringIO()
    csv.writer(buf, lineterminator="\n").writerow([format_cell(v) for v in values])
    return buf.getvalue()


def _named(exc: OSError, path: Path) -> OSError:
    """`exc` with `path` as its file: a failed buffered write (disk full) names no file."""
    if exc.filename is not None:
        return exc
    return OSError(exc.errno, exc.strerror or str(exc), str(path))


class CsvLog:
    """An append-only CSV file with a fixed header; `sync()` makes it durable and sizes it.

    Rows are buffered by the file object; `sync()` (called before every checkpoint) flushes and
    fsyncs so that the size it returns is really on disk when the checkpoint that records it is.
    """

    def __init__(self, path: Path, columns: Sequence[str]) -> None:
        self.path = Path(path)
        self.columns = tuple(columns)
        new = not self.path.exists() or self.path.stat().st_size == 0
        self._f = open(self.path, "a", encoding="utf-8", newline="")  # kept open: append-only log
        if new:
            self._f.write(csv_line(self.columns))
            self.rows = 0
        else:
            self.rows = count_rows(self.path)

    def write(self, row: Mapping[str, Any]) -> None:
        try:
            self._f.write(csv_line([row[c] for c in self.columns]))
        except OSError as exc:
            raise _named(exc, self.path) from exc
        self.rows += 1

    def sync(self) -> tuple[int, int]:
        """Flush to disk; return (byte size, data rows)."""
        try:
            self._f.flush()
            os.fsync(self._f.fileno())
        except OSError as exc:
            raise _named(exc, self.path) from exc
        return self._f.tell(), self.rows

    def close(self) -> None:
        if not self._f.closed:
            try:
                self._f.flush()
                os.fsync(self._f.fileno())
            except OSError as exc:
                raise _named(exc, self.path) from exc
            finally:
                self._close_quietly()

    def _close_quietly(self) -> None:
        """Close even if the last flush failed (its rows are past the checkpoint anyway)."""
        try:
            self._f.close()
        except OSError:
            pass

    def __enter__(self) -> CsvLog:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


def count_rows(path: Path) -> int:
    """Data rows (lines after the header) of a CSV log written by CsvLog (no embedded newlines)."""
    with open(path, "rb") as f:
        lines = sum(chunk.count(b"\n") for chunk in iter(lambda: f.read(1 << 20), b""))
    return max(lines - 1, 0)


def truncate_log(path: Path, size: int, rows: int) -> None:
    """Cut a CSV log back to `size` bytes, checking it then holds exactly `rows` data rows."""
    path = Path(path)
    actual = path.stat().st_size if path.exists() else -1
    if actual < size:
        raise RunDirError(
            f"{path}: {max(actual, 0)} bytes on disk but the checkpoint recorded {size}; "
            "the log lost rows and the run cannot be resumed exactly"
        )
    with open(path, "r+b") as f:
        f.truncate(size)
        f.flush()
        os.fsync(f.fileno())
    found = count_rows(path)
    if found != rows:
        raise RunDirError(
            f"{path}: {found} rows after truncation to {size} bytes, checkpoint recorded {rows}"
        )


def read_csv(path: Path) -> list[dict[str, str]]:
    """All rows of a CSV log as dicts of strings."""
    try:
        with open(path, encoding="utf-8", newline="") as f:
            return list(csv.DictReader(f))
    except FileNotFoundError:
        raise RunDirError(f"{path}: missing") from None


# --------------------------------------------------------------------------- run folders


def timestamp() -> str:
    """UTC time, ISO 8601 with seconds: what meta.json records."""
    return datetime.now(timezone.utc).isoformat(timespec="seconds")


def safe_name(name: str) -> str:
    """A scenario name made safe as one path component."""
    cleaned = re.sub(r"[^A-Za-z0-9._-]+", "_", name).strip("._")
    return cleaned or "scenario"


def new_run_dir(base: Path, scenario_name: str, seed: int) -> Path:
    """Create `base/<scenario>/<timestamp>_s<seed>/` (a `-N` suffix if that already exists)."""
    parent = Path(base) / safe_name(scenario_name)
    parent.mkdir(parents=True, exist_ok=True)
    stem = f"{datetime.now().strftime('%Y%m%d-%H%M%S')}_s{seed}"
    for n in range(1, 1000):
        candidate = parent / (stem if n == 1 else f"{stem}-{n}")
        try:
            candidate.mkdir()  # mkdir is the atomic claim: two runs never share a folder
        except FileExistsError:
            continue
        return candidate
    raise RunDirError(f"{parent}: cannot find a free run folder name for {stem}")


def is_complete(run_dir: Path) -> bool:
    return (Path(run_dir) / DONE).is_file()


def require_run_dir(run_dir: Path) -> Path:
    run_dir = Path(run_dir)
    if not run_dir.is_dir():
        raise RunDirError(f"{run_dir}: no such run folder")
    if not (run_dir / CONFIG).is_file() or not (run_dir / META).is_file():
        raise RunDirError(f"{run_dir}: not a colornav run folder (no {CONFIG} / {META})")
    return run_dir


def require_complete(run_dir: Path) -> Path:
    """The folder, if it is a finished run; else RunDirError saying what to do."""
    run_dir = require_run_dir(run_dir)
    if not is_complete(run_dir):
        raise RunDirError(
            f"{run_dir}: run is incomplete (no {DONE} marker); "
            f"finish it with `colornav resume {run_dir}`"
        )
    return run_dir


def mark_complete(run_dir: Path) -> None:
    """Write the completion marker: the very last write of a run."""
    atomic_write_text(Path(run_dir) / DONE, "complete\n")


def trajectory_name(stage: str, pass_no: int) -> str:
    return f"{safe_name(stage)}_p{pass_no}.npz"


def checkpoint_name(global_iteration: int) -> str:
    return f"ckpt_{global_iteration}.npz"


def list_checkpoints(run_dir: Path) -> list[tuple[int, Path]]:
    """Periodic/interrupt checkpoints of a run, sorted by global iteration."""
    found = []
    for p in (Path(run_dir) / CHECKPOINTS).glob("ckpt_*.npz"):
        m = re.fullmatch(r"ckpt_(\d+)\.npz", p.name)
        if m:
            found.append((int(m.group(1)), p))
    return sorted(found)


def prune_checkpoints(run_dir: Path, every: int, keep: int = 2, final: bool = False) -> None:
    """Keep the newest `keep` periodic checkpoints (iteration a multiple of `every`).

    An interrupt checkpoint (any other iteration) is kept while it is newer than every periodic
    one, because it is then the only way back to where the run stopped; once a periodic one
    passes it, or the run is finished (`final`), it goes. The checkpoints left at the end of an
    interrupted-and-resumed run are thus exactly those of the run left alone.
    """
    ckpts = list_checkpoints(run_dir)
    periodic = [(i, p) for i, p in ckpts if every > 0 and i % every == 0]
    newest_periodic = periodic[-1][0] if periodic else -1
    doomed = [p for _, p in periodic[:-keep]] if keep > 0 else [p for _, p in periodic]
    for i, p in ckpts:
        is_periodic = every > 0 and i % every == 0
        if not is_periodic and (final or i < newest_periodic):
            doomed.append(p)
    for p in doomed:
        p.unlink(missing_ok=True)


# --------------------------------------------------------------------------- meta.json


def _version(dist: str) -> str | None:
    try:
        return metadata.version(dist)
    except metadata.PackageNotFoundError:
        return None


def git_revision(start: Path | None = None) -> dict[str, Any] | None:
    """The commit of the colornav source tree (and whether it had local changes), if in git."""
    where = Path(start) if start else Path(__file__).resolve().parent
    try:
        rev = subprocess.run(
            ["git", "-C", str(where), "rev-parse", "HEAD"],
            capture_output=True,
            text=True,
            timeout=5,
            check=True,
        ).stdout.strip()
        dirty = subprocess.run(
            ["git", "-C", str(where), "status", "--porcelain", "--untracked-files=no"],
            capture_output=True,
            text=True,
            timeout=5,
            check=True,
        ).stdout.strip()
    except (OSError, subprocess.SubprocessError):
        return None
    return {"commit": rev, "dirty": bool(dirty)} if rev else None


def environment() -> dict[str, Any]:
    """Versions of everything that can change a result."""

    return {
        "colornav": __version__,
        "python": platform.python_version(),
        "numpy": _version("numpy"),
        "shapely": _version("shapely"),
        "pydantic": _version("pydantic"),
        "platform": platform.platform(),
    }


def write_meta(run_dir: Path, meta: Mapping[str, Any]) -> None:
    atomic_write_json(Path(run_dir) / META, dict(meta))


def read_meta(run_dir: Path) -> dict[str, Any]:
    return read_json(Path(run_dir) / META)


def update_meta(run_dir: Path, **changes: Any) -> dict[str, Any]:
    meta = read_meta(run_dir)
    meta.update(changes)
    write_meta(run_dir, meta)
    return meta
