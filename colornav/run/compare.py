"""A trained brain beside its untrained control (`colornav compare`): same worlds, same seed.

`compare(scenario, trained, control)` evaluates both with learning off, one pass per stage (with
learning off a second pass differs only through the reflex's hysteresis), and returns

    {"trained": EVAL, "control": EVAL, "ratio": EVAL-shaped}

where EVAL is `colornav eval --json`'s object (colornav.run.evaluate) and `ratio` has the same
keys with every count and rate trained / control (null where the control's is 0: no ratio),
`name` and `pass` as in the others, `capture_order` null, and in `by_class` the class's
`behaviour` and `hue` with its counts' ratios. The control is the brain `train` started from:
`colornav.run.context.untrained_brain(the run's own scenario, the run's seed)`.

`save_compare(run_dir, result, seed)` writes it to RUN/compare.json (atomically), with the seed;
`colornav plot` draws the control's rates from there.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from colornav.brain import Brain
from colornav.run import rundir
from colornav.run.evaluate import evaluate
from colornav.scenario import Scenario
from colornav.store import atomic

COUNTED = (
    "iterations",
    "collisions",
    "captures",
    "targets",
    "collisions_per_1000",
    "captures_per_1000",
    "attractive_contacts",
    "repulsive_contacts",
    "cells_visited",
)


def _ratio(a: float, b: float) -> float | None:
    return float(a) / float(b) if b else None


def ratio_entry(trained: dict[str, Any], control: dict[str, Any]) -> dict[str, Any]:
    """The `ratio` entry of one pair of eval entries (same stage and pass)."""
    out: dict[str, Any] = {"name": trained["name"], "pass": trained["pass"]}
    for key in COUNTED:
        out[key] = _ratio(trained[key], control[key])
    out["capture_order"] = None
    out["by_class"] = {
        name: {
            "behaviour": c["behaviour"],
            "hue": c["hue"],
            **{k: _ratio(c[k], control["by_class"][name][k]) for k in rundir.CLASS_COUNTS},
        }
        for name, c in trained["by_class"].items()
    }
    # Keep eval's key order.
    return {k: out[k] for k in trained}


def compare(scenario: Scenario, trained: Brain, control: Brain) -> dict[str, Any]:
    """Both brains through every stage of `scenario`, one pass each, learning off."""
    a = evaluate(scenario, trained, passes=1)
    b = evaluate(scenario, control, passes=1)
    ratio = {
        "stages": [ratio_entry(x, y) for x, y in zip(a["stages"], b["stages"], strict=True)],
        "total": ratio_entry(a["total"], b["total"]),
    }
    return {"trained": a, "control": b, "ratio": ratio}


def save_compare(run_dir: Path, result: dict[str, Any], seed: int) -> Path:
    """RUN/compare.json: `result` (compare's object) and the control's seed, written atomically."""
    path = Path(run_dir) / rundir.COMPARE
    atomic.atomic_write_json(path, {"seed": seed, **result})
    return path


def _pair(a: int | float, b: int | float, rate: bool = False) -> str:
    return f"{a:.1f} / {b:.1f}" if rate else f"{a} / {b}"


def _times(r: float | None) -> str:
    return "-" if r is None else f"{r:.2f}x"


def render_compare(result: dict[str, Any], title: str) -> list[Any]:
    """Two rich Tables (at most ~80 columns wide): per stage, then per stage and class; each
    cell is `trained / control`, and the ratio column is trained / control ("-": control 0)."""
    from rich.table import Table

    main = Table(
        title=title,
        title_justify="left",
        caption="each cell: trained / control; coll./capt. per 1000 iterations; ratio: trained "
        "/ control collisions",
        caption_justify="left",
    )
    for col in ("stage", "iters", "coll./1000", "ratio", "captures", "cells"):
        main.add_column(col, justify="left" if col == "stage" else "right")
    trained, control, ratio = result["trained"], result["control"], result["ratio"]
    rows = list(
        zip(
            [*trained["stages"], trained["total"]],
            [*control["stages"], control["total"]],
            [*ratio["stages"], ratio["total"]],
            strict=True,
        )
    )
    for i, (a, b, r) in enumerate(rows):
        last = i == len(rows) - 1
        main.add_row(
            a["name"],
            str(a["iterations"]),
            _pair(a["collisions_per_1000"], b["collisions_per_1000"], rate=True),
            _times(r["collisions"]),
            f"{a['captures']} / {b['captures']} of {a['targets']}",
            _pair(a["cells_visited"], b["cells_visited"]),
            end_section=i == len(rows) - 2,
            style="bold" if last else None,
        )
    classes = Table(
        title="by class (trained / control)",
        title_justify="left",
        caption="contacts: iterations touching the class; episodes: repulsive: collisions, "
        "attractive: captures; objects: distinct objects touched",
        caption_justify="left",
    )
    for col in ("stage", "class", *rundir.CLASS_COUNTS):
        classes.add_column(col, justify="left" if col in ("stage", "class") else "right")
    for i, (a, b, _) in enumerate(rows):
        last = i == len(rows) - 1
        n = len(a["by_class"])
        for j, (name, c) in enumerate(a["by_class"].items()):
            d = b["by_class"][name]
            classes.add_row(
                a["name"] if j == 0 else "",
                f"{name} ({c['behaviour'][:3]}.)",
                *(_pair(c[k], d[k]) for k in rundir.CLASS_COUNTS),
                end_section=j == n - 1,
                style="bold" if last else None,
            )
    return [main, classes]
