"""`train` with quiet iterations in compiled spans (colornav.run.fastloop) against the same run step
by step: every file of the run folder byte for byte, the progress bar's updates, and a stop
asked for during a span (checkpoint at the span's end, then resume to the run left alone)."""

from __future__ import annotations

import signal
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from colornav.jit import HAVE_NUMBA
from colornav.run import fastloop, rundir, training
from colornav.scenario import load_scenario
from tests.helpers.run import ROOT, assert_same_run

pytestmark = pytest.mark.skipif(not HAVE_NUMBA, reason="numba not installed")

# Window and checkpoint period off the progress tick (256), so spans end at all three kinds of
# boundary; the scales keep each run to 1,800-3,300 iterations.
OPTS: dict[str, Any] = {"checkpoint_every": 700, "window": 300}
CASES = [("corridors", 0.1, 3), ("targets", 0.2, 1)]


class Recorder:
    """Stands in for the rich Progress: keeps every call the loop makes."""

    def __init__(self) -> None:
        self.calls: list[tuple[Any, ...]] = []

    def add_task(self, description: str, **kw: Any) -> int:
        self.calls.append(("add_task", description, sorted(kw.items())))
        return len(self.calls)

    def update(self, task: int, **kw: Any) -> None:
        self.calls.append(("update", task, sorted(kw.items())))


def _train(
    mp: pytest.MonkeyPatch, name: str, scale: float, seed: int, out: Path, spans: bool
) -> tuple[list[tuple[int, int, int]], list[tuple[Any, ...]]]:
    """Train `name` into `out`, with or without spans; (the spans run, the progress calls)."""
    taken: list[tuple[int, int, int]] = []
    real = fastloop.run_span

    def counting(*args: Any) -> fastloop.Span:
        span = real(*args)
        taken.append((args[3], span.t, span.status))
        return span

    bar = Recorder()

    @contextmanager
    def progress_bar(enabled: bool) -> Iterator[Recorder]:
        yield bar

    with mp.context() as m:
        m.setattr(fastloop, "run_span", counting)
        m.setattr(training, "progress_bar", progress_bar)
        if not spans:
            m.setattr(fastloop, "available", lambda brain, world: False)
        sc = load_scenario(ROOT / "scenarios" / f"{name}.yaml")
        training.train(
            sc, seed, out, iterations_scale=scale, progress=True, handle_signals=False, **OPTS
        )
    return taken, bar.calls


@pytest.mark.parametrize(("name", "scale", "seed"), CASES)
def test_spans_give_the_step_by_step_run_folder(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, name: str, scale: float, seed: int
) -> None:
    fast, fast_bar = _train(monkeypatch, name, scale, seed, tmp_path / "spans", spans=True)
    slow, slow_bar = _train(monkeypatch, name, scale, seed, tmp_path / "steps", spans=False)
    assert slow == []
    assert_same_run(tmp_path / "spans", tmp_path / "steps")
    assert fast_bar == slow_bar and any(c[0] == "update" for c in fast_bar)
    total = training.scale_iterations(
        load_scenario(ROOT / "scenarios" / f"{name}.yaml"), scale
    ).total_iterations
    covered = sum(end for _, end, _ in fast)
    assert covered > total / 2  # most iterations ran in spans
    assert any(status == fastloop.CONTACT for *_, status in fast)
    assert max(end for _, end, _ in fast) <= training.PROGRESS_TICK
    run = tmp_path / "spans"
    rows = rundir.read_csv(run / rundir.METRICS)
    assert {r["kind"] for r in rows} == {"window", "pass"}
    assert len(rundir.list_checkpoints(run)) > 0
    if name == "targets":
        events = rundir.read_csv(run / rundir.EVENTS)
        assert sum(e["captured"] == "1" for e in events) >= 5  # spans ended at captures


def test_a_stop_during_a_span_checkpoints_its_end_and_resumes_exactly(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """SIGINT raised while the 20th span runs: the loop sees it when the span returns, saves a
    checkpoint at that iteration and stops; resuming gives the run never interrupted."""
    name, scale, seed = CASES[0]
    sc = training.scale_iterations(load_scenario(ROOT / "scenarios" / f"{name}.yaml"), scale)
    ref = tmp_path / "ref"
    training.train(sc, seed, ref, handle_signals=False, **OPTS)
    real = fastloop.run_span
    ends: list[int] = []

    def interrupting(*args: Any) -> fastloop.Span:
        span = real(*args)
        ends.append(span.t)
        if len(ends) == 20:
            signal.raise_signal(signal.SIGINT)  # caught by the loop's handler: a StopFlag
        return span

    out = tmp_path / "run"
    with monkeypatch.context() as m:
        m.setattr(fastloop, "run_span", interrupting)
        with pytest.raises(training.Interrupted) as info:
            training.train(sc, seed, out, handle_signals=True, **OPTS)
    stopped = info.value.global_iteration
    assert 0 < stopped < sc.total_iterations and stopped % OPTS["checkpoint_every"] != 0
    assert (out / rundir.CHECKPOINTS / rundir.checkpoint_name(stopped)).is_file()
    assert len(ends) == 20  # no span ran after the one that saw the signal
    training.resume(out, handle_signals=False)
    assert_same_run(out, ref)


def test_an_overridden_world_runs_every_iteration_through_its_methods(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """A patched World.step (instrumentation) must see every iteration: no span is taken."""
    from colornav.world.arena import World

    calls: list[float] = []
    real = World.step

    def counting(self: World, turn: float) -> Any:
        calls.append(turn)
        return real(self, turn)

    monkeypatch.setattr(World, "step", counting)
    sc = training.scale_iterations(load_scenario(ROOT / "scenarios" / "targets.yaml"), 0.05)
    run = training.train(sc, 1, tmp_path / "run", handle_signals=False)
    assert len(calls) == sc.total_iterations
    assert np.isfinite(calls).all() and rundir.is_complete(run)
