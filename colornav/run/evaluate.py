"""Evaluation: run a brain through stages (learning off unless asked) and count what happened.

`evaluate` returns the JSON object of `colornav eval --json`:

    {"stages": [{"name", "pass", "iterations", "collisions", "captures", "targets",
                 "capture_order", "collisions_per_1000", "captures_per_1000",
                 "attractive_contacts", "repulsive_contacts", "cells_visited",
                 "by_class": {CLASS: {"behaviour", "hue", "contacts", "episodes",
                                      "captures", "objects"}}}, ...],
     "total": {the same keys}}

One entry per pass (`pass` 1-based; `repeat` passes unless `passes` says otherwise) of every
selected stage, in curriculum order. The counts are
those of metrics.csv (both go through state.Tally): `collisions` are contact episodes with
repulsive objects, `attractive_contacts` / `repulsive_contacts` are steps ending in contact,
`cells_visited` counts the distinct cells, one robot diameter wide, that the robot's centre was in
after a step. `by_class` has every class of the scenario, in its order, with the counts of
state.ClassCounts: `contacts` steps ending touching one of its objects, `episodes` contact
episodes (a repulsive class: its collisions; an attractive one: its captures), `captures`, and
`objects` the distinct objects of the class touched. In `total`, counts and `targets` are sums
over the entries, `capture_order` their concatenation, the two rates are recomputed from the
summed counts (not summed), `name` is "total" and `pass` the number of passes run; its
`by_class` counts are sums too (`objects` sums each pass's distinct objects: passes may run in
different worlds).
"""

from __future__ import annotations

import copy
from collections.abc import Mapping, Sequence
from typing import Any

from colornav.brain import Brain
from colornav.run import rundir
from colornav.run.context import new_world, object_table, untrained_brain
from colornav.run.driver import Driver
from colornav.run.state import ObjectInfo, Tally
from colornav.scenario import ClassSpec, Scenario

CHUNK = 4096  # iterations per Driver.run: its trace's arrays, ~200 kB

KEYS = (
    "name",
    "pass",
    "iterations",
    "collisions",
    "captures",
    "targets",
    "capture_order",
    "collisions_per_1000",
    "captures_per_1000",
    "attractive_contacts",
    "repulsive_contacts",
    "cells_visited",
    "by_class",
)
CLASS_KEYS = ("behaviour", "hue", *rundir.CLASS_COUNTS)


def _per_1000(count: int, iterations: int) -> float:
    return 1000.0 * count / iterations if iterations else 0.0


def by_class(t: Tally, classes: Mapping[str, ClassSpec]) -> dict[str, dict[str, Any]]:
    """The `by_class` object of a tally: every class of `classes`, in order."""
    return {
        name: {"behaviour": c.behaviour, "hue": float(c.hue), **t.class_counts(name).counts()}
        for name, c in classes.items()
    }


def _entry(
    name: str, pass_no: int, t: Tally, targets: int, order: list[str], cells: int
) -> dict[str, Any]:
    return {
        "name": name,
        "pass": pass_no,
        "iterations": t.iterations,
        "collisions": t.collisions,
        "captures": t.captures,
        "targets": targets,
        "capture_order": order,
        "collisions_per_1000": _per_1000(t.collisions, t.iterations),
        "captures_per_1000": _per_1000(t.captures, t.iterations),
        "attractive_contacts": t.attractive_contacts,
        "repulsive_contacts": t.repulsive_contacts,
        "cells_visited": cells,
        "by_class": {},
    }


def evaluate(
    scenario: Scenario,
    brain: Brain | None,
    stages: Sequence[str] | None = None,
    learn: bool = False,
    seed: int = 0,
    passes: int | None = None,
) -> dict[str, Any]:
    """Run every pass of the selected stages (default: all) with a copy of `brain`.

    `brain=None` evaluates the untrained control of `seed`: exactly the brain that
    `train(scenario, seed)` starts from. A given brain is never changed (a deep copy runs; with
    `learn` the copy keeps learning across passes and stages, as in training) and `seed` is then
    unused: the worlds are deterministic. Unknown stage names raise scenario.UnknownStageError (a
    ScenarioError) listing the valid ones. `passes` replaces every stage's `repeat` (with learning
    off, passes differ only through the reflex's hysteresis, so one is usually enough).
    """
    if passes is not None and passes < 1:
        raise ValueError(f"passes must be >= 1 (got {passes})")
    brain = untrained_brain(scenario, seed) if brain is None else copy.deepcopy(brain)
    chosen = [scenario.stage(n) for n in stages] if stages else list(scenario.curriculum)
    cell = 2.0 * scenario.robot.radius
    entries: list[dict[str, Any]] = []
    for stage in chosen:
        world = new_world(stage, scenario)
        ids = world.objects.ids
        objects = ObjectInfo(*object_table(world)[:2])
        targets = int(world.objects.attractive.sum())
        driver = Driver(brain, world, learn, CHUNK)
        for pass_no in range(1, (passes or stage.repeat) + 1):
            world.reset()
            driver.begin()
            tally, order = Tally(), []
            for start in range(0, stage.iterations, CHUNK):
                # --- the paper's loop (colornav.run.driver), then its counts ---------------
                tr = driver.run(min(CHUNK, stage.iterations - start))
                tally.add_trace(tr, cell)
                tally.add_contacts(tr.contacts, objects)
                order += [ids[step.captured] for _, step in tr.contacts if step.captured >= 0]
            entry = _entry(stage.name, pass_no, tally, targets, order, len(tally.cells))
            entry["by_class"] = by_class(tally, scenario.classes)
            entries.append(entry)
    return {"stages": entries, "total": total_of(entries)}


def total_of(entries: list[dict[str, Any]]) -> dict[str, Any]:
    """The `total` object: sums, the concatenated capture order, rates from the sums."""
    t = Tally()
    for e in entries:
        t.iterations += e["iterations"]
        t.collisions += e["collisions"]
        t.captures += e["captures"]
        t.attractive_contacts += e["attractive_contacts"]
        t.repulsive_contacts += e["repulsive_contacts"]
    order = [i for e in entries for i in e["capture_order"]]
    total = _entry(
        "total",
        len(entries),
        t,
        sum(e["targets"] for e in entries),
        order,
        sum(e["cells_visited"] for e in entries),
    )
    classes: dict[str, dict[str, Any]] = {}
    for e in entries:
        for name, c in e["by_class"].items():
            into = classes.setdefault(
                name,
                {
                    "behaviour": c["behaviour"],
                    "hue": c["hue"],
                    **dict.fromkeys(rundir.CLASS_COUNTS, 0),
                },
            )
            for key in rundir.CLASS_COUNTS:
                into[key] += c[key]
    total["by_class"] = classes
    return total


def render_class_table(result: dict[str, Any]) -> Any:
    """A rich Table of an `evaluate` result's per-class counts: one row per pass and class."""
    from rich.table import Table

    table = Table(
        title="by class",
        title_justify="left",
        caption="contacts: iterations ending touching the class; episodes: contact episodes "
        "(repulsive: collisions, attractive: captures); objects: distinct objects touched",
        caption_justify="left",
    )
    for col in ("stage", "pass", "class", "behaviour", "hue", *rundir.CLASS_COUNTS):
        text = col in ("stage", "class")  # names wrap in a narrow terminal, numbers stay whole
        table.add_column(
            col,
            justify="left" if text or col == "behaviour" else "right",
            no_wrap=not text,
            overflow="fold",
        )
    rows = [*result["stages"], result["total"]]
    for i, e in enumerate(rows):
        last = i == len(rows) - 1
        n = len(e["by_class"])
        for j, (name, c) in enumerate(e["by_class"].items()):
            table.add_row(
                e["name"] if j == 0 else "",
                ("" if j else f"{e['pass']} passes" if last else str(e["pass"])),
                name,
                c["behaviour"],
                f"{c['hue']:.3f}",
                *(str(c[k]) for k in rundir.CLASS_COUNTS),
                end_section=j == n - 1,
                style="bold" if last else None,
            )
    return table


COLUMNS = (
    ("stage", "left"),
    ("pass", "right"),
    ("iters", "right"),
    ("collisions", "right"),
    ("coll./1000", "right"),
    ("captures", "right"),
    ("capt./1000", "right"),
    ("attr.", "right"),
    ("rep.", "right"),
    ("cells", "right"),
    ("capture order", "left"),
)
ORDER_ROOM = 16  # columns left for the capture order (it wraps) before the table is split
SPLIT = 7  # a narrow terminal: columns [0, SPLIT) in one table, stage, pass and the rest below
CAPTION = (
    "coll./capt.: collisions (contact episodes with repulsive objects) and captures per 1000 "
    "iterations; attr./rep.: iterations ending in contact; cells: distinct cells one robot "
    "diameter wide visited"
)


def _cells(e: dict[str, Any], last: bool) -> list[str]:
    return [
        e["name"],
        f"{e['pass']} passes" if last else str(e["pass"]),
        str(e["iterations"]),
        str(e["collisions"]),
        f"{e['collisions_per_1000']:.1f}",
        f"{e['captures']}/{e['targets']}",
        f"{e['captures_per_1000']:.1f}",
        str(e["attractive_contacts"]),
        str(e["repulsive_contacts"]),
        str(e["cells_visited"]),
        " ".join(e["capture_order"]) or "-",
    ]


def _table(result: dict[str, Any], title: str | None, cols: Sequence[int], caption: bool) -> Any:
    from rich.table import Table

    table = Table(
        title=title,
        title_justify="left",
        caption=CAPTION if caption else None,
        caption_justify="left",
    )
    for i in cols:
        col, justify = COLUMNS[i]
        # Numbers stay whole (never cut to "12…"); a long stage name or capture order wraps.
        text = col in ("stage", "capture order")
        table.add_column(col, justify=justify, no_wrap=not text, overflow="fold")  # type: ignore[arg-type]
    rows = [*result["stages"], result["total"]]
    for i, e in enumerate(rows):
        last = i == len(rows) - 1
        cells = _cells(e, last)
        table.add_row(
            *(cells[k] for k in cols),
            end_section=i == len(rows) - 2,
            style="bold" if last else None,
        )
    return table


def render_tables(result: dict[str, Any], title: str, width: int | None = None) -> list[Any]:
    """rich Tables of an `evaluate` result (the default output of `colornav eval`): one table,
    or, when it would not fit `width` columns, the same cells stacked in two (stage and pass
    repeated), so a narrow terminal loses no number."""
    from rich.console import Console
    from rich.measure import Measurement

    whole = _table(result, title, range(len(COLUMNS)), caption=True)
    if width is None:
        return [whole]
    console = Console(width=width)
    numbers = _table(result, title, range(len(COLUMNS) - 1), caption=False)
    # Room for the numbers at their natural width and a capture order that can wrap.
    if Measurement.get(console, console.options, numbers).maximum + ORDER_ROOM <= width:
        return [whole]
    first = _table(result, title, range(SPLIT), caption=False)
    second = _table(result, None, [0, 1, *range(SPLIT, len(COLUMNS))], caption=True)
    return [first, second]


def render_table(result: dict[str, Any], title: str) -> Any:
    """The one rich Table of an `evaluate` result (render_tables without a width)."""
    return render_tables(result, title)[0]
