"""The training loop and evaluation as a library: folder contents, numbers that agree with each
other, determinism, checkpoint contents, resume refusals, the hand-worked corridor."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from colornav.brain.checkpoint import load_checkpoint
from colornav.run import rundir, training
from colornav.run.checkpoint import read_checkpoint
from colornav.run.evaluate import KEYS, evaluate
from colornav.scenario import Scenario, parse_scenario
from colornav.store import npz
from colornav.store.npz import CheckpointError, load_npz
from tests.helpers.run import (
    CORRIDOR,
    CORRIDOR_CELLS,
    CORRIDOR_FIRST_CONTACT,
    assert_same_run,
)


@pytest.fixture(scope="module")
def run(tmp_path_factory: pytest.TempPathFactory, multi: Scenario) -> Path:
    out = tmp_path_factory.mktemp("runs") / "a"
    return training.train(multi, None, out, checkpoint_every=1000, window=400)


def test_folder_contents_and_meta(run: Path, multi: Scenario) -> None:
    names = {str(p.relative_to(run)) for p in run.rglob("*") if p.is_file()}
    assert names == {
        "config.yaml",
        "command.txt",
        "meta.json",
        "metrics.csv",
        "events.csv",
        "checkpoint.npz",
        "DONE",
        "trajectories/box_p1.npz",
        "trajectories/box_p2.npz",
        "trajectories/open_p1.npz",
        "checkpoints/ckpt_4000.npz",  # 4300 iterations: periodic ones kept are the last two
        "checkpoints/ckpt_3000.npz",
    }
    meta = json.loads((run / "meta.json").read_text())
    assert meta["status"] == "complete" and meta["seed"] == 5 and meta["seed_source"] == "scenario"
    assert meta["iterations_done"] == 4300 and meta["ended"] is not None
    for lib in ("colornav", "numpy", "shapely", "pydantic", "python"):
        assert meta["environment"][lib]
    assert parse_scenario((run / "config.yaml").read_text()) == multi


def test_metrics_events_and_trajectories_agree(run: Path) -> None:
    rows = rundir.read_csv(run / rundir.METRICS)
    events = rundir.read_csv(run / rundir.EVENTS)
    passes = [r for r in rows if r["kind"] == "pass"]
    assert [(r["stage"], r["pass"], r["iterations"]) for r in passes] == [
        ("box", "1", "1300"),
        ("box", "2", "1300"),
        ("open", "1", "1700"),
    ]
    for p in passes:
        windows = [
            r
            for r in rows
            if r["kind"] == "window" and r["stage"] == p["stage"] and r["pass"] == p["pass"]
        ]
        assert [int(w["iterations"]) for w in windows][:3] == [400, 400, 400]
        for key in ("iterations", "collisions", "captures", "repulsive_contacts"):
            assert sum(int(w[key]) for w in windows) == int(p[key])
        assert sum(float(w["distance"]) for w in windows) == pytest.approx(float(p["distance"]))
        mine = [e for e in events if (e["stage"], e["pass"]) == (p["stage"], p["pass"])]
        contacts = int(p["attractive_contacts"]) + int(p["repulsive_contacts"])
        assert len(mine) == contacts
        assert sum(int(e["collision"]) for e in mine) == int(p["collisions"])
        traj = load_npz(run / "trajectories" / f"{p['stage']}_p{p['pass']}.npz")
        n = int(p["iterations"])
        assert traj["x"].dtype == np.float32 and traj["x"].shape == (n + 1,)
        assert list(traj["collision_iterations"]) == [
            int(e["iteration"]) for e in mine if e["collision"] == "1"
        ]
        assert len(traj["capture_ids"]) == int(p["captures"])
        # Per-class columns, recounted from events.csv (one row per contact step).
        for name in ("wall", "food"):
            of = [e for e in mine if e["class"] == name]
            episodes = sum(e["collision"] == "1" or e["captured"] == "1" for e in of)
            assert (
                int(p[f"contacts[{name}]"]),
                int(p[f"episodes[{name}]"]),
                int(p[f"captures[{name}]"]),
                int(p[f"objects[{name}]"]),
            ) == (
                len(of),
                episodes,
                sum(e["captured"] == "1" for e in of),
                len({e["object"] for e in of}),
            )
        steps = np.hypot(np.diff(traj["x"]), np.diff(traj["y"]))
        assert steps.sum() == pytest.approx(float(p["distance"]), rel=1e-5)
    assert [int(e["global_iteration"]) for e in events] == sorted(
        int(e["global_iteration"]) for e in events
    )


def test_eval_with_learning_reproduces_training(run: Path, multi: Scenario) -> None:
    """The untrained brain of the same seed, learning through the same passes, is the training."""
    result = evaluate(multi, None, learn=True, seed=5)
    passes = [r for r in rundir.read_csv(run / rundir.METRICS) if r["kind"] == "pass"]
    assert len(result["stages"]) == len(passes)
    for e, p in zip(result["stages"], passes, strict=True):
        assert set(e) == set(KEYS)
        for key in (
            "iterations",
            "collisions",
            "captures",
            "attractive_contacts",
            "repulsive_contacts",
            "cells_visited",
        ):
            assert e[key] == int(p[key]), key
        for name, c in e["by_class"].items():
            for key in rundir.CLASS_COUNTS:
                assert c[key] == int(p[f"{key}[{name}]"]), (name, key)
    # The final brain is the final checkpoint's.
    final = load_checkpoint(run / rundir.FINAL_CHECKPOINT)[0]
    trained = read_checkpoint(run / rundir.FINAL_CHECKPOINT).brain
    for k, v in final.state_dict().items():
        assert np.array_equal(v, trained.state_dict()[k])


def test_same_seed_same_bytes_other_seed_differs(
    tmp_path: Path, run: Path, multi: Scenario
) -> None:
    again = training.train(multi, 5, tmp_path / "b", checkpoint_every=1000, window=400)
    assert_same_run(run, again)
    other = training.train(multi, 6, tmp_path / "c", checkpoint_every=1000, window=400)
    assert (other / "metrics.csv").read_bytes() != (run / "metrics.csv").read_bytes()
    assert json.loads((other / "meta.json").read_text())["seed_source"] == "--seed"


def test_checkpoint_holds_the_exact_state(run: Path, multi: Scenario) -> None:
    ck = read_checkpoint(run / "checkpoints" / "ckpt_3000.npz")
    assert ck.scenario == multi and ck.state is not None and not ck.finished
    c = ck.state["cursor"]
    # 3000 = 2 x 1300 (box) + 400 into `open`.
    assert (c["stage_index"], c["pass_no"], c["iteration"], c["global_iteration"]) == (
        1,
        1,
        400,
        3000,
    )
    size, rows = ck.state["logs"]["metrics"]
    text = (run / rundir.METRICS).read_bytes()[:size].decode()
    assert text.count("\n") == rows + 1 and text.endswith("\n")
    assert ck.state["trajectory_bytes"] == 401 * 3 * 4  # start pose + 400 poses, float32 x 3
    assert set(ck.arrays) >= {"world/pose", "world/alive", "run/state_json", "run/scenario_yaml"}
    assert read_checkpoint(run / rundir.FINAL_CHECKPOINT).finished


def test_resume_refuses_complete_and_changed_runs(
    tmp_path: Path, run: Path, multi: Scenario
) -> None:
    with pytest.raises(rundir.RunDirError, match="already complete"):
        training.resume(run)
    partial = tmp_path / "p"
    training.train(multi, 5, partial, checkpoint_every=1000)
    (partial / rundir.DONE).unlink()  # as if killed after the last checkpoint
    (partial / rundir.FINAL_CHECKPOINT).unlink()
    cfg = partial / rundir.CONFIG
    cfg.write_text(cfg.read_text().replace("iterations: 1700", "iterations: 1701"))
    with pytest.raises(rundir.RunDirError, match="scenario changed"):
        training.resume(partial)


def test_iterations_scale_and_overrides_are_recorded(tmp_path: Path, multi: Scenario) -> None:
    out = training.train(
        multi,
        1,
        tmp_path / "s",
        iterations_scale=0.1,
        overrides={"curriculum[1].repeat": 2},
        checkpoint_every=0,
    )
    done = parse_scenario((out / "config.yaml").read_text())
    assert [(st.iterations, st.repeat) for st in done.curriculum] == [(130, 2), (170, 2)]
    meta = json.loads((out / "meta.json").read_text())
    assert meta["iterations_scale"] == 0.1 and meta["overrides"] == {"curriculum[1].repeat": 2}
    assert not list((out / "checkpoints").iterdir())


def test_hand_worked_corridor() -> None:
    s = parse_scenario(CORRIDOR, "corridor.yaml")
    r = evaluate(s, None)
    (e,) = r["stages"]
    assert (e["collisions"], e["repulsive_contacts"], e["cells_visited"]) == (1, 1, CORRIDOR_CELLS)
    assert e["collisions_per_1000"] == pytest.approx(1000 / 79)
    assert r["total"] == {**e, "name": "total", "pass": 1}
    # One iteration less and the wall is never touched.
    short = s.model_copy(
        update={"curriculum": [s.curriculum[0].model_copy(update={"iterations": 78})]}
    )
    assert evaluate(short, None)["total"]["collisions"] == 0


def test_corridor_first_contact_in_events(tmp_path: Path) -> None:
    s = parse_scenario(CORRIDOR, "corridor.yaml")
    out = training.train(s, 0, tmp_path / "c", checkpoint_every=0)
    (event,) = rundir.read_csv(out / rundir.EVENTS)
    assert int(event["iteration"]) == CORRIDOR_FIRST_CONTACT
    assert (event["object"], event["behaviour"], event["collision"]) == ("<walls>", "-1", "1")
    assert float(event["x"]) == pytest.approx(29.5, abs=1e-6)
    assert int(event["sensor"]) == 33  # straight ahead: the middle one of 67


@pytest.mark.parametrize(
    ("edit", "message"),
    [
        (lambda st: st["cursor"].update(stage_index=9), "cursor: stage 9"),
        (lambda st: st["logs"].update(metrics=[-1, 2]), "logs"),
        (lambda st: st.pop("rng"), "rng"),
        (lambda st: st.update(scenario_hash="0" * 64), "does not match its recorded hash"),
    ],
)
def test_tampered_run_state_is_refused(
    tmp_path: Path, run: Path, edit: object, message: str
) -> None:
    arrays = load_npz(run / "checkpoints" / "ckpt_3000.npz")
    state = json.loads(str(arrays["run/state_json"]))
    edit(state)  # type: ignore[operator]
    arrays["run/state_json"] = np.array(json.dumps(state))
    bad = tmp_path / "bad.npz"
    npz.save_npz_reproducible(bad, arrays)
    with pytest.raises(CheckpointError, match=message):
        read_checkpoint(bad)
