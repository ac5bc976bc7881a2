"""TensorBoard scalars of colornav's counts (`--tensorboard DIR`), through tensorboardX (the
optional `tensorboard` extra), so colornav runs sit beside Stable-Baselines3 runs in one
TensorBoard.

Tags (step: the run's global iteration at the end of the row), from metrics.csv rows:

    window/collisions_per_1000, window/captures_per_1000, window/attractive_contacts_per_1000,
    window/repulsive_contacts_per_1000, window/cells_visited, window/targets_left
    class/<CLASS>/contacts_per_1000, class/<CLASS>/episodes_per_1000, class/<CLASS>/captures
    pass/collisions_per_1000, pass/captures_per_1000 (one point per pass)

Rates are per 1000 of the row's own iterations (a short last window is still a rate). `Board`
writes live from `train`/`resume` (a resume purges the steps after its checkpoint, which it
writes again); `write_run` converts a finished run folder (what `sweep` does per job).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

from colornav.run import rundir

INSTALL_HINT = (
    "--tensorboard needs tensorboardX: pip install 'colornav[tensorboard]' "
    "(or pip install tensorboardX)"
)


class MissingTensorBoard(Exception):
    """tensorboardX is not installed; the message says how to install it."""


def _writer_class() -> Any:
    try:
        from tensorboardX import SummaryWriter
    except ImportError:
        raise MissingTensorBoard(INSTALL_HINT) from None
    return SummaryWriter


def require() -> None:
    """Raise MissingTensorBoard now (before a run starts) if tensorboardX is missing."""
    _writer_class()


def _rate(count: Any, n: int) -> float:
    return 1000.0 * float(count) / n if n else 0.0


def scalars(row: Mapping[str, Any], classes: Sequence[str]) -> dict[str, float]:
    """The tags of one metrics.csv row (values as written or as read back: strings)."""
    n = int(row["iterations"])
    if row["kind"] == "pass":
        return {
            "pass/collisions_per_1000": _rate(row["collisions"], n),
            "pass/captures_per_1000": _rate(row["captures"], n),
        }
    out = {
        "window/collisions_per_1000": _rate(row["collisions"], n),
        "window/captures_per_1000": _rate(row["captures"], n),
        "window/attractive_contacts_per_1000": _rate(row["attractive_contacts"], n),
        "window/repulsive_contacts_per_1000": _rate(row["repulsive_contacts"], n),
        "window/cells_visited": float(row["cells_visited"]),
        "window/targets_left": float(row["targets_left"]),
    }
    for c in classes:
        if f"contacts[{c}]" not in row:  # a run folder written before the class columns
            continue
        out[f"class/{c}/contacts_per_1000"] = _rate(row[f"contacts[{c}]"], n)
        out[f"class/{c}/episodes_per_1000"] = _rate(row[f"episodes[{c}]"], n)
        out[f"class/{c}/captures"] = float(row[f"captures[{c}]"])
    return out


class Board:
    """A live TensorBoard writer for one run (`train --tensorboard DIR`)."""

    def __init__(self, logdir: Path, classes: Sequence[str], purge_step: int | None = None):
        self.classes = list(classes)
        self.w = _writer_class()(str(logdir), purge_step=purge_step)

    def row(self, row: Mapping[str, Any]) -> None:
        step = int(row["global_iteration"])
        for tag, value in scalars(row, self.classes).items():
            self.w.add_scalar(tag, value, step)

    def close(self) -> None:
        self.w.close()


def write_run(run_dir: Path, logdir: Path, classes: Sequence[str]) -> None:
    """Every row of a run folder's metrics.csv as scalars in `logdir`."""
    board = Board(logdir, classes)
    try:
        for row in rundir.read_csv(Path(run_dir) / rundir.METRICS):
            board.row(row)
    finally:
        board.close()


def write_curves(rows: Sequence[Mapping[str, Any]], logdir: Path) -> None:
    """`colornav baseline`'s curves.csv rows, one TensorBoard run per agent and seed
    (`logdir/<agent>-s<seed>`): baseline/collisions_per_1000, captures_per_1000, reward."""
    writer = _writer_class()
    open_: dict[tuple[str, str], Any] = {}
    try:
        for r in rows:
            key = (str(r["agent"]), str(r["seed"]))
            if key not in open_:
                open_[key] = writer(str(Path(logdir) / f"{key[0]}-s{key[1]}"))
            step = int(r["step"])
            for tag in ("collisions_per_1000", "captures_per_1000", "reward"):
                open_[key].add_scalar(f"baseline/{tag}", float(r[tag]), step)
    finally:
        for w in open_.values():
            w.close()
