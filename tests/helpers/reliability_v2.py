"""Helpers of the issue-14 reliability tests (tests/reliability/test_v2_*.py): runs stopped at a
chosen iteration, as a kill would leave them, and the refusal checks those tests share."""

from __future__ import annotations

import signal
from pathlib import Path
from typing import Any

import pytest
from typer.testing import CliRunner

from colornav.cli.main import app
from colornav.run import rundir, training
from colornav.scenario import parse_scenario
from colornav.world.arena import World
from tests.helpers import SCENARIOS
from tests.helpers.reliability import assert_clean_refusal, folder_bytes

TINY = (SCENARIOS / "tiny.yaml").read_text(encoding="utf-8")
TWO_PASSES = TINY.replace("iterations: 200", "iterations: 120\n    repeat: 2")
CHECKPOINT_EVERY = 40


def train_stopped(out: Path, stop_at: int | None, text: str = TWO_PASSES) -> Path:
    """Train in-process; with `stop_at`, a SIGINT arrives during that iteration's world step
    (the run saves a checkpoint and stops, as after Ctrl-C); then, as if killed a little later,
    rows past the checkpoint are appended to both logs (a resume must cut them, so a refusal that
    came after the cut would show as changed bytes)."""
    scenario = parse_scenario(text, "tiny-test.yaml")
    if stop_at is None:
        return training.train(scenario, 3, out, checkpoint_every=CHECKPOINT_EVERY, window=25)
    original = World.step
    calls = {"n": 0}

    def step(self: World, turn: float) -> Any:
        calls["n"] += 1
        if calls["n"] == stop_at:
            signal.raise_signal(signal.SIGINT)
        return original(self, turn)

    World.step = step  # type: ignore[method-assign]
    try:
        with pytest.raises(training.Interrupted):
            training.train(scenario, 3, out, checkpoint_every=CHECKPOINT_EVERY, window=25)
    finally:
        World.step = original  # type: ignore[method-assign]
    for log in (rundir.METRICS, rundir.EVENTS):
        with open(out / log, "a", encoding="utf-8") as f:
            f.write("window,corridor,0,1,7")
    return out


def interrupted_run(out: Path) -> Path:
    """A two-pass run stopped in pass 1 (iteration 70, after the periodic checkpoint at 40)."""
    return train_stopped(out, 70)


def refuse_resume(run: Path, names: list[str] | None = None) -> str:
    """`colornav resume RUN` must exit 2 with one line naming a file in RUN and touch nothing."""
    before = folder_bytes(run)
    result = CliRunner().invoke(app, ["resume", str(run), "-q"])
    assert result.exit_code == 2, (result.exit_code, result.output)
    assert result.exception is None or isinstance(result.exception, SystemExit), result.exception
    (line,) = assert_clean_refusal(result.stderr, names or [str(run)])
    assert folder_bytes(run) == before, "a refused resume changed the folder"
    return line
