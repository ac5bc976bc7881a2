"""summary.csv and summary.json of a baseline folder, computed from its curves.csv and meta.json.

`summarise(run_dir, targets=None)` is the only writer: `run_baselines` calls it while building the
folder, and it can be called again on a finished folder with other target rates (`colornav
baseline-summary RUN --collision-target 2`) without running anything again.
"""

from __future__ import annotations

import csv
import io
import math
import statistics
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

from colornav.baselines.curves import Targets, seed_summary
from colornav.run import rundir
from colornav.store import atomic

CURVES = "curves.csv"
SUMMARY_CSV = "summary.csv"
SUMMARY_JSON = "summary.json"
SUMMARY_COLUMNS = (
    "agent",
    "seed",
    "steps",
    "collisions",
    "captures",
    "episodes",
    "final_collisions_per_1000",
    "final_captures_per_1000",
    "steps_to_collision_target",
    "steps_to_capture_target",
    "collisions_after_collision_target",
    "captures_after_capture_target",
    "seconds",
)
_INT_COLUMNS = ("seed", "window", "step", "iterations", "collisions", "captures", "episodes")


def targets_dict(t: Targets) -> dict[str, float | int]:
    return {
        "collisions_per_1000": t.collisions,
        "captures_per_1000": t.captures,
        "windows": t.windows,
    }


def _targets_of(d: Mapping[str, Any]) -> Targets:
    return Targets(
        collisions=float(d["collisions_per_1000"]),
        captures=float(d["captures_per_1000"]),
        windows=int(d.get("windows", 1)),
    )


def aggregate(rows: Sequence[Mapping[str, Any]]) -> dict[str, Any]:
    """Median / min / max over seeds of every number. For steps_to_*, a seed that never reached
    the target counts as infinite in the median (None when that is the median) and is left out
    of min / max; `<key>_reached` says how many seeds reached it."""
    out: dict[str, Any] = {"seeds": len(rows)}
    for key in SUMMARY_COLUMNS[2:]:
        vals = [r[key] for r in rows]
        if key.startswith("steps_to_"):
            reached = [float(v) for v in vals if v is not None]
            out[f"{key}_reached"] = len(reached)
            med = statistics.median([math.inf if v is None else float(v) for v in vals])
            out[key] = {
                "median": None if math.isinf(med) else med,
                "min": min(reached) if reached else None,
                "max": max(reached) if reached else None,
            }
            continue
        finite = [float(v) for v in vals if v is not None and not math.isnan(float(v))]
        out[key] = {
            "median": statistics.median(finite) if finite else None,
            "min": min(finite) if finite else None,
            "max": max(finite) if finite else None,
        }
    return out


def summarise(run_dir: Path, targets: Targets | None = None) -> dict[str, Any]:
    """(Re)write summary.csv and summary.json of a baseline folder; return the summary.json object.

    `targets` default to those the run was made with (meta.json). Raises RunDirError for a folder
    that is not a baseline folder or lacks its curves.
    """
    run_dir = Path(run_dir)
    meta = rundir.read_json(run_dir / rundir.META)
    if meta.get("kind") != "baseline":
        raise rundir.RunDirError(f"{run_dir}: not a baseline folder (meta.json kind)")
    targets = targets or _targets_of(meta["targets"])
    curves = rundir.read_csv(run_dir / CURVES)
    by_run: dict[tuple[str, int], list[dict[str, Any]]] = {}
    for r in curves:
        row: dict[str, Any] = dict(r)
        for c in _INT_COLUMNS:
            row[c] = int(r[c])
        by_run.setdefault((r["agent"], row["seed"]), []).append(row)
    seconds = meta.get("seconds", {})
    rows = []
    agent_seeds = meta.get("agent_seeds") or {}  # a merged folder's agents may differ in seeds
    for agent in meta["agents"]:
        for seed in agent_seeds.get(agent, meta["seeds"]):
            curve = by_run.get((agent, int(seed)))
            if not curve:
                raise rundir.RunDirError(f"{run_dir / CURVES}: no rows for {agent} seed {seed}")
            s = seed_summary(curve, targets, bool(meta["has_targets"]))
            took = seconds.get(agent, {}).get(str(seed))
            rows.append({"agent": agent, "seed": int(seed), **s, "seconds": took})
    write_csv(run_dir / SUMMARY_CSV, SUMMARY_COLUMNS, rows)
    summary = {
        "scenario": meta["scenario"],
        "agents": meta["agents"],
        "seeds": meta["seeds"],
        "steps": meta["steps"],
        "window": meta["window"],
        "stage": meta.get("stage"),
        "has_targets": meta["has_targets"],
        "targets": targets_dict(targets),
        "by_agent": {a: aggregate([r for r in rows if r["agent"] == a]) for a in meta["agents"]},
    }
    atomic.atomic_write_json(run_dir / SUMMARY_JSON, summary)
    return summary


def _cell(value: Any) -> str:
    if value is None:
        return ""  # a target never reached, a rate over no iterations
    return rundir.format_cell(value)


def write_csv(path: Path, columns: Sequence[str], rows: Sequence[Mapping[str, Any]]) -> None:
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(columns)
    w.writerows([_cell(r[c]) for c in columns] for r in rows)
    atomic.atomic_write_text(path, buf.getvalue())
