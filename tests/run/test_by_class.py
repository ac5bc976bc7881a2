"""Per-class counts (issue 17): state.Tally.add_contacts, eval's `by_class`, metrics.csv's class
columns, and the old header kept by a run folder written before them."""

from __future__ import annotations

from pathlib import Path

import pytest

from colornav.run import rundir
from colornav.run.evaluate import CLASS_KEYS, evaluate
from colornav.run.state import ObjectInfo, Tally
from colornav.scenario import parse_scenario
from colornav.world.arena import StepResult
from tests.helpers.run import CORRIDOR, MULTI

OBJECTS = ObjectInfo(
    ids=["p1", "p2", "t1", "<walls>"], classes=["pillar", "pillar", "food", "wall"]
)


def _step(obj: int, behaviour: int, collision: bool = False, captured: int = -1) -> StepResult:
    return StepResult(obj, 3, behaviour, collision, captured, 0.35)


def test_add_contacts_by_hand() -> None:
    """Pillar p1 touched 3 steps (one episode), p2 1 step (one), the target captured (one step,
    one episode), the walls 2 steps (one episode): counted per class of the touched object."""
    t = Tally()
    contacts = [
        (0, _step(0, -1, collision=True)),
        (1, _step(0, -1)),
        (2, _step(0, -1)),
        (5, _step(1, -1, collision=True)),
        (7, _step(2, +1, captured=2)),
        (9, _step(3, -1, collision=True)),
        (10, _step(3, -1)),
    ]
    t.add_contacts(contacts[:3], OBJECTS)  # a trace boundary between two contact steps
    t.add_contacts(contacts[3:], OBJECTS)
    assert t.class_counts("pillar").counts() == {
        "contacts": 4,
        "episodes": 2,
        "captures": 0,
        "objects": 2,
    }
    assert t.class_counts("food").counts() == {
        "contacts": 1,
        "episodes": 1,
        "captures": 1,
        "objects": 1,
    }
    assert t.class_counts("wall").counts()["contacts"] == 2
    assert t.class_counts("nothing").counts() == dict.fromkeys(rundir.CLASS_COUNTS, 0)
    assert t.class_row(["food"]) == {
        "contacts[food]": 1,
        "episodes[food]": 1,
        "captures[food]": 1,
        "objects[food]": 1,
    }
    back = Tally.restore(t.scalars(), t.cells_array(), t.class_state())
    assert back.class_state() == t.class_state()


def test_hand_worked_corridor_by_class() -> None:
    """The corridor's one contact (tests/helpers/run.py): one step on the walls, one episode."""
    r = evaluate(parse_scenario(CORRIDOR, "corridor.yaml"), None)
    wall = r["stages"][0]["by_class"]["wall"]
    assert wall == {
        "behaviour": "repulsive",
        "hue": pytest.approx(0.6),
        "contacts": 1,
        "episodes": 1,
        "captures": 0,
        "objects": 1,
    }
    assert r["total"]["by_class"] == r["stages"][0]["by_class"]


def test_by_class_sums_to_the_behaviour_counts() -> None:
    s = parse_scenario(MULTI, "multi.yaml")
    r = evaluate(s, None, seed=5, learn=True)
    for e in [*r["stages"], r["total"]]:
        assert list(e["by_class"]) == list(s.classes)
        assert all(list(c) == list(CLASS_KEYS) for c in e["by_class"].values())
        rep = [c for c in e["by_class"].values() if c["behaviour"] == "repulsive"]
        att = [c for c in e["by_class"].values() if c["behaviour"] == "attractive"]
        assert sum(c["contacts"] for c in rep) == e["repulsive_contacts"]
        assert sum(c["contacts"] for c in att) == e["attractive_contacts"]
        assert sum(c["episodes"] for c in rep) == e["collisions"]
        assert sum(c["captures"] for c in att) == e["captures"]
        assert sum(c["episodes"] for c in att) == e["captures"]
    for name in s.classes:
        for key in rundir.CLASS_COUNTS:
            assert r["total"]["by_class"][name][key] == sum(
                e["by_class"][name][key] for e in r["stages"]
            )
    assert r["total"]["repulsive_contacts"] > 0  # the sums above are not all 0 == 0


def test_metrics_columns_keep_an_old_header(tmp_path: Path) -> None:
    """A metrics.csv written before the class columns keeps its header when the run resumes."""
    old = tmp_path / "metrics.csv"
    old.write_text(",".join(rundir.METRICS_COLUMNS) + "\n")
    assert rundir.metrics_columns(["wall"], old) == rundir.METRICS_COLUMNS
    new = rundir.metrics_columns(["wall", "food"], tmp_path / "absent.csv")
    assert new[: len(rundir.METRICS_COLUMNS)] == rundir.METRICS_COLUMNS
    assert new[len(rundir.METRICS_COLUMNS) :] == (
        "contacts[wall]",
        "episodes[wall]",
        "captures[wall]",
        "objects[wall]",
        "contacts[food]",
        "episodes[food]",
        "captures[food]",
        "objects[food]",
    )
