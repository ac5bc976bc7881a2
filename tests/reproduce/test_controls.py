"""Control passes shared between the jobs of one reproduce run (colornav.reproduce.controls)."""

from __future__ import annotations

import copy
import json
from pathlib import Path

import numpy as np

from colornav.reproduce.controls import ControlStore, control_key, walk_key
from colornav.reproduce.protocol import _shared_walk, _test_pass, make_brain, run_pass, run_walk
from colornav.scenario import load_scenario
from colornav.world.arena import World
from tests.helpers import SCENARIOS


def _states_equal(a: dict[str, np.ndarray], b: dict[str, np.ndarray]) -> bool:
    return a.keys() == b.keys() and all(np.array_equal(a[k], b[k]) for k in a)


def test_a_shared_control_pass_is_the_pass_it_replaces(tmp_path: Path) -> None:
    sc = load_scenario(SCENARIOS / "targets.yaml")
    # two passes in a row: the second starts from the state the first left (read or run)
    stages = [st.model_copy(update={"iterations": n}) for st in sc.curriculum for n in (400, 300)]
    brain = {"preset": "default"}
    writer = make_brain(sc, brain, 3)
    reader, alone = copy.deepcopy(writer), copy.deepcopy(writer)
    store = ControlStore(tmp_path / "controls")
    for st in stages:
        key = control_key(writer, sc.robot, sc, st)
        assert control_key(reader, sc.robot, sc, st) == key  # same state, same world
        row_w, traj = _test_pass(writer, sc, st, (store, key), read=True)
        assert traj is not None  # nothing stored yet: run
        row_r, none = _test_pass(reader, sc, st, (store, key), read=True)
        assert none is None  # read, not run
        row_a, _ = _test_pass(alone, sc, st, None, read=True)
        # the row as the record writes it, and the state the next pass starts from
        assert json.dumps(row_r, sort_keys=True) == json.dumps(row_a, sort_keys=True)
        assert json.dumps(row_w, sort_keys=True) == json.dumps(row_a, sort_keys=True)
        assert _states_equal(reader.state_dict(), alone.state_dict())
        assert _states_equal(writer.state_dict(), alone.state_dict())
    store.clear()
    assert not (tmp_path / "controls").exists()


def test_the_key_tells_states_worlds_and_brains_apart() -> None:
    sc = load_scenario(SCENARIOS / "targets.yaml")
    st = sc.curriculum[0].model_copy(update={"iterations": 300})
    a = make_brain(sc, {"preset": "default"}, 3)
    key = control_key(a, sc.robot, sc, st)
    assert control_key(make_brain(sc, {"preset": "default"}, 4), sc.robot, sc, st) != key
    assert control_key(make_brain(sc, {"preset": "literal"}, 3), sc.robot, sc, st) != key
    assert control_key(a, sc.robot, sc, st.model_copy(update={"iterations": 301})) != key
    other = load_scenario(SCENARIOS / "corridors.yaml")
    assert control_key(a, sc.robot, other, other.curriculum[0]) != key  # another world
    b = copy.deepcopy(a)
    run_pass(b, World(st, sc.classes, sc.robot), 300, learn=True)  # its weights changed
    assert control_key(b, sc.robot, sc, st) != key


def test_an_unreadable_entry_is_run_again(tmp_path: Path) -> None:
    sc = load_scenario(SCENARIOS / "targets.yaml")
    st = sc.curriculum[0].model_copy(update={"iterations": 200})
    b = make_brain(sc, {"preset": "default"}, 1)
    store = ControlStore(tmp_path)
    key = control_key(b, sc.robot, sc, st)
    (tmp_path / f"{key}.json").write_text("{not json", encoding="utf-8")
    before = b.state_dict()
    assert store.get(key, b) is None
    assert _states_equal(b.state_dict(), before)
    row, traj = _test_pass(b, sc, st, (store, key), read=True)
    assert traj is not None and store.get(key, copy.deepcopy(b)) is not None


def test_a_shared_walk_is_the_walk_it_replaces(tmp_path: Path) -> None:
    sc = load_scenario(SCENARIOS / "transfer.yaml")
    st = sc.curriculum[0].model_copy(update={"iterations": 400})
    store = ControlStore(tmp_path)
    world = World(st, sc.classes, sc.robot)
    alone = run_walk(st, sc, 5)
    assert _shared_walk(st, sc, 5, world, store) == alone  # walked, then stored
    assert store.get_row(walk_key(sc, st, 5)) == alone
    assert _shared_walk(st, sc, 5, world, None) == alone  # no store: walked
    # read back: what the store holds, the walk not run again
    store.put_row(walk_key(sc, st, 5), {**alone, "captures": -1})
    assert _shared_walk(st, sc, 5, world, store)["captures"] == -1


def test_the_walk_key_tells_seeds_and_worlds_apart() -> None:
    sc = load_scenario(SCENARIOS / "transfer.yaml")
    st = sc.curriculum[0]
    key = walk_key(sc, st, 5)
    assert walk_key(sc, st, 6) != key
    assert walk_key(sc, sc.curriculum[1], 5) != key
    assert walk_key(sc, st.model_copy(update={"iterations": st.iterations + 1}), 5) != key
    other = load_scenario(SCENARIOS / "targets.yaml")
    assert walk_key(other, other.curriculum[0], 5) != key
