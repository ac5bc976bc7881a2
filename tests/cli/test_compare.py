"""`colornav compare RUN` and `eval --checkpoint RUN --untrained` (issue 17): the trained brain
and the untrained control of its seed, in the run's own (scaled) worlds, learning off."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from typer.testing import CliRunner

from colornav.cli.main import app
from colornav.run import rundir, training
from colornav.run.checkpoint import read_checkpoint
from colornav.run.compare import compare
from colornav.run.evaluate import evaluate
from colornav.run.training import untrained_brain
from colornav.scenario import Scenario, load_scenario

SCALE = 0.2  # the run's own scenario is the scaled one: 260, 260 and 340 iterations


@pytest.fixture(scope="module")
def run(tmp_path_factory: pytest.TempPathFactory, multi: Scenario) -> Path:
    out = tmp_path_factory.mktemp("compare") / "run"
    return training.train(multi, None, out, iterations_scale=SCALE, checkpoint_every=0)


def _json(*args: str | Path) -> dict:
    r = CliRunner().invoke(app, [str(a) for a in args])
    assert r.exit_code == 0, r.output
    return json.loads(r.stdout)


def test_compare_json_is_eval_of_both(run: Path) -> None:
    got = _json("compare", run, "--json")
    assert set(got) == {"trained", "control", "ratio"}
    # The trained side is `eval --checkpoint RUN --passes 1`; the control is the untrained
    # brain of the run's seed, which `eval --checkpoint RUN --untrained` now runs.
    assert got["trained"] == _json("eval", "--checkpoint", run, "--passes", "1", "--json")
    assert got["control"] == _json(
        "eval", "--checkpoint", run, "--untrained", "--passes", "1", "--json"
    )
    own = load_scenario(run / rundir.CONFIG)
    assert got["control"] == evaluate(own, None, seed=5, passes=1)  # what train started from
    # One row per stage, in the scaled worlds.
    assert [(e["name"], e["pass"], e["iterations"]) for e in got["trained"]["stages"]] == [
        ("box", 1, 260),
        ("open", 1, 340),
    ]
    t, c, r = (got[k]["total"] for k in ("trained", "control", "ratio"))
    assert list(r) == list(t) and r["name"] == "total" and r["capture_order"] is None
    for key in ("collisions", "repulsive_contacts", "cells_visited"):
        assert r[key] == (t[key] / c[key] if c[key] else None), key
    for name, cls in r["by_class"].items():
        assert (cls["behaviour"], cls["hue"]) == (
            t["by_class"][name]["behaviour"],
            t["by_class"][name]["hue"],
        )
        for key in rundir.CLASS_COUNTS:
            a, b = t["by_class"][name][key], c["by_class"][name][key]
            assert cls[key] == (a / b if b else None)
    assert c["repulsive_contacts"] > 0  # the control touches things: ratios are not all None


def test_compare_in_another_scenario_and_table(run: Path, tmp_path: Path) -> None:
    ck = read_checkpoint(run / rundir.FINAL_CHECKPOINT)
    assert ck.scenario is not None
    other = ck.scenario.model_copy(update={"curriculum": ck.scenario.curriculum[1:]})
    got = compare(other, ck.brain, untrained_brain(ck.scenario, 5))
    assert [e["name"] for e in got["trained"]["stages"]] == ["open"]
    r = CliRunner().invoke(app, ["compare", str(run)])
    assert r.exit_code == 0, r.output
    assert "against its untrained control" in r.stdout and "by class" in r.stdout
    assert max(len(line) for line in r.stdout.splitlines()) <= 80
    r = CliRunner().invoke(app, ["compare", str(tmp_path / "nothing")])
    assert r.exit_code == 2 and len(r.output.strip().splitlines()) == 1
