"""`colornav baseline --checkpoint RUN` (issue 17): a trained brain joins the comparison as the
agent `trained`, learning off, and plays exactly what `colornav eval` plays."""

from __future__ import annotations

from pathlib import Path

import pytest
from typer.testing import CliRunner

from colornav.cli.baselines import stages_left_out
from colornav.cli.main import app
from colornav.run import rundir, training
from colornav.run.checkpoint import read_checkpoint
from colornav.run.evaluate import evaluate
from colornav.scenario import Scenario
from tests.helpers.run import MULTI


@pytest.fixture(scope="module")
def run(tmp_path_factory: pytest.TempPathFactory, multi: Scenario) -> Path:
    out = tmp_path_factory.mktemp("trained") / "run"
    return training.train(multi, None, out, iterations_scale=0.3, checkpoint_every=0)


def test_baseline_with_a_checkpoint(run: Path, tmp_path: Path) -> None:
    config = run / rundir.CONFIG
    steps = 510  # the scaled `open` stage: one whole episode (its target is not captured)
    args = ["baseline", str(config), "-a", "random", "--checkpoint", str(run), "--seeds", "2"]
    args += ["--steps", str(steps), "--window", str(steps), "--stage", "open", "--no-plot", "-q"]
    r = CliRunner().invoke(app, [*args, "--out", str(tmp_path)])
    assert r.exit_code == 0, r.output
    folder = Path(r.stdout.strip().splitlines()[-1])
    rows = rundir.read_csv(folder / "curves.csv")
    trained = [row for row in rows if row["agent"] == "trained"]
    assert [row["seed"] for row in trained] == ["0", "1"]
    meta = rundir.read_meta(folder)
    assert meta["agents"] == ["random", "trained"] and meta["trained"]["learn"] is False
    # The brain, learning off, in the deterministic world: each seed plays eval's pass.
    ck = read_checkpoint(run / rundir.FINAL_CHECKPOINT)
    assert ck.scenario is not None
    (e,) = evaluate(ck.scenario, ck.brain, ["open"], passes=1)["stages"]
    assert e["iterations"] == steps and e["captures"] == 0
    for row in trained:
        assert (int(row["collisions"]), int(row["captures"])) == (e["collisions"], 0)
    assert "trained" in r.stdout  # the summary table lists it


def test_baseline_refuses_a_bad_checkpoint(run: Path, tmp_path: Path) -> None:
    junk = tmp_path / "junk.npz"
    junk.write_bytes(b"no")
    r = CliRunner().invoke(
        app,
        ["baseline", str(run / rundir.CONFIG), "--checkpoint", str(junk), "--out", str(tmp_path)],
    )
    assert r.exit_code == 2 and len(r.output.strip().splitlines()) == 1, r.output


def test_baseline_warns_of_stages_left_out(tmp_path: Path, multi: Scenario) -> None:
    # MULTI: box 1300 x 2, then open 1700.
    assert stages_left_out(multi, 2600) == ["open"]
    assert stages_left_out(multi, 2601) == []
    assert stages_left_out(multi, 1) == ["open"]
    path = tmp_path / "multi.yaml"
    path.write_text(MULTI)
    args = ["baseline", str(path), "-a", "random", "--seeds", "1", "--steps", "200", "--window"]
    r = CliRunner().invoke(app, [*args, "100", "--no-plot", "--out", str(tmp_path)])
    assert r.exit_code == 0, r.output
    (line,) = [x for x in r.stderr.splitlines() if x.startswith("warning:")]
    assert line.endswith("stages left out: open") and "4300 steps" in line
