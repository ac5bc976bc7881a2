"""Faults during a run: SIGKILL `colornav train` (a real subprocess) at many random moments.

After each kill the run folder is either complete, or clearly incomplete (no DONE marker; `eval`
refuses it) and then either resumable from its last checkpoint or, when killed before its set-up
was written, refused by `resume` with one line. `colornav resume` then finishes it with results
byte-identical to an uninterrupted run: metrics.csv, events.csv, every trajectory, the final
checkpoint and the checkpoints kept. Some resumes are themselves killed and resumed again.

CI runs a dozen kill points; `make reliability` runs a hundred.
"""

from __future__ import annotations

import json
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

from colornav.run import rundir
from colornav.scenario import load_scenario
from colornav.store.npz import load_npz
from tests.helpers import ROOT, SCENARIOS
from tests.helpers.reliability import (
    assert_clean_refusal,
    assert_same_results,
    env,
    record,
    run_colornav,
    size,
)

KILL_POINTS = size(12, 100)

SCENARIO = (
    (SCENARIOS / "tiny.yaml")
    .read_text(encoding="utf-8")
    .replace("iterations: 200", "iterations: 300\n    repeat: 2")
    + """  - name: again
    iterations: 250
    start: {x: 3, y: 2, heading: 10}
    world:
      size: [20, 5]
      walls: wall
      objects:
        - {id: target, class: food, circle: {center: [15, 3], radius: 0.6}}
"""
)
TRAIN_ARGS = ["--seed", "5", "--checkpoint-every", "100", "--window", "40", "--quiet"]


def _start_train(scenario: Path, out: Path) -> subprocess.Popen[bytes]:
    return subprocess.Popen(
        [sys.executable, "-m", "colornav", "train", str(scenario), "--out", str(out), *TRAIN_ARGS],
        cwd=ROOT,
        env=env(),
        stdout=subprocess.DEVNULL,
        stderr=subprocess.PIPE,
    )


def _start_resume(run: Path) -> subprocess.Popen[bytes]:
    return subprocess.Popen(
        [sys.executable, "-m", "colornav", "resume", str(run), "-q"],
        cwd=ROOT,
        env=env(),
        stdout=subprocess.DEVNULL,
        stderr=subprocess.PIPE,
    )


def _kill_after(proc: subprocess.Popen[bytes], delay: float) -> bool:
    """SIGKILL `proc` after `delay` seconds; False if it had already finished by then."""
    try:
        proc.wait(timeout=delay)
        return False
    except subprocess.TimeoutExpired:
        proc.send_signal(signal.SIGKILL)
        proc.wait()
        return True


def _wait_for(path: Path, proc: subprocess.Popen[bytes], limit: float = 30.0) -> None:
    t0 = time.perf_counter()
    while not path.exists() and proc.poll() is None and time.perf_counter() - t0 < limit:
        time.sleep(0.002)


def assert_no_half_files(run: Path) -> None:
    """Atomic writes: whatever moment the kill came, every file that exists under its own name is
    whole (temp files `.NAME.*.tmp` may be left; resume deletes them)."""
    json.loads((run / rundir.META).read_text(encoding="utf-8"))
    load_scenario(run / rundir.CONFIG)
    for p in [
        *(run / rundir.CHECKPOINTS).glob("*.npz"),
        *(run / rundir.TRAJECTORIES).glob("*.npz"),
    ]:
        load_npz(p)


@pytest.fixture(scope="module")
def reference(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, Path, float, float]:
    """(scenario file, uninterrupted run, seconds until meta.json appears, total seconds)."""
    base = tmp_path_factory.mktemp("kill")
    scenario = base / "killme.yaml"
    scenario.write_text(SCENARIO, encoding="utf-8")
    run = base / "reference"
    t0 = time.perf_counter()
    proc = _start_train(scenario, run)
    _wait_for(run / rundir.META, proc)
    t_meta = time.perf_counter() - t0
    assert proc.wait(timeout=120) == 0, proc.stderr.read() if proc.stderr else ""
    total = time.perf_counter() - t0
    assert rundir.is_complete(run)
    return scenario, run, t_meta, total


def test_sigkill_at_random_moments_then_resume_gives_identical_results(
    reference: tuple[Path, Path, float, float], tmp_path: Path
) -> None:
    scenario, ref, t_meta, total = reference
    rng = np.random.default_rng(20240601)
    tally = dict.fromkeys(
        ("killed", "finished_first", "after_done", "before_setup", "resumed", "double_kill"), 0
    )
    for k in range(KILL_POINTS):
        run = tmp_path / f"run{k}"
        proc = _start_train(scenario, run)
        if rng.random() < 0.15:  # anywhere, start-up included
            killed = _kill_after(proc, float(rng.uniform(0.0, total)))
        else:  # while training: after the folder's set-up, anywhere in the loop
            _wait_for(run / rundir.META, proc)
            killed = _kill_after(proc, float(rng.uniform(0.0, 0.9 * max(total - t_meta, 0.05))))
        if not killed:
            tally["finished_first"] += 1
            assert proc.returncode == 0
            assert_same_results(run, ref)
            continue
        tally["killed"] += 1
        if rundir.is_complete(run):  # killed after its last write (DONE), while exiting
            tally["after_done"] += 1
            assert_same_results(run, ref)
            continue
        if not (run / rundir.META).is_file() or not (run / rundir.CONFIG).is_file():
            # Killed before the set-up was written: clearly not a run; resume says so.
            tally["before_setup"] += 1
            if run.exists():
                done = run_colornav(["resume", str(run), "-q"], timeout=60)
                assert done.returncode == 2
                assert len(assert_clean_refusal(done.stderr, [str(run)])) == 1
            continue
        assert_no_half_files(run)
        refused = run_colornav(["eval", "--checkpoint", str(run), "--json"], timeout=60)
        assert refused.returncode == 2 and "incomplete" in refused.stderr, refused.stderr
        if k % 3 == 2:  # kill the resume too, then resume again
            again = _start_resume(run)
            if _kill_after(again, float(rng.uniform(0.0, total))):
                tally["double_kill"] += 1  # complete only if killed after writing DONE
        if not rundir.is_complete(run):
            done = run_colornav(["resume", str(run), "-q"], timeout=120)
            assert done.returncode == 0, done.stderr
            assert done.stdout.strip().splitlines()[-1] == str(run)
        tally["resumed"] += 1
        assert rundir.is_complete(run)
        assert_same_results(run, ref)
    record("sigkill", points=KILL_POINTS, **tally)
    assert tally["killed"] >= KILL_POINTS // 2, tally  # the loop did test killed runs


def test_same_seed_same_bytes_in_separate_processes(
    reference: tuple[Path, Path, float, float], tmp_path: Path
) -> None:
    # Determinism across processes (the kill test relies on it): a second uninterrupted run with
    # the same seed gives the same bytes; another seed does not. The other seed is compared on
    # the final checkpoint (its random initial weights differ): on a short run the behaviour, and
    # so metrics.csv, can coincide, since with u(0) = 0 those weights act only after learning.
    scenario, ref, _, _ = reference
    again = tmp_path / "again"
    assert _start_train(scenario, again).wait(timeout=120) == 0
    assert_same_results(again, ref)
    other = tmp_path / "other"
    args = ["train", str(scenario), "--out", str(other), *TRAIN_ARGS[2:], "--seed", "6"]
    assert run_colornav(args, timeout=120).returncode == 0
    final = rundir.FINAL_CHECKPOINT
    assert (other / final).read_bytes() != (ref / final).read_bytes()
