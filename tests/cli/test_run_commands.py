"""The run commands end to end, each a real `python -m colornav` process: train's output and
folder, determinism, SIGINT/SIGTERM and SIGKILL then resume (identical to a run left alone),
refusals, and eval's JSON."""

from __future__ import annotations

import json
import signal
import subprocess
import time
from pathlib import Path

import numpy as np
import pytest

from colornav.run import rundir
from colornav.run.evaluate import KEYS
from colornav.run.state import unpack_json
from tests.helpers.run import (
    CORRIDOR,
    CORRIDOR_CELLS,
    MULTI,
    ROOT,
    assert_same_run,
    colornav_cmd,
    env,
    run_cli,
    write,
)

# MULTI scaled x6: passes of 7800, 7800 and 10200 iterations (25800 in all), a checkpoint every
# 4000: long enough that a run is caught between two checkpoints however fast its loop is.
SCALE, EVERY, TOTAL = 6, 4000, 25800
LONG = ("--iterations-scale", str(SCALE), "--checkpoint-every", str(EVERY), "--window", "300")


@pytest.fixture(scope="module")
def reference(tmp_path_factory: pytest.TempPathFactory, multi_yaml: Path) -> Path:
    """The MULTI run (scaled x6: 25800 iterations) left alone."""
    out = tmp_path_factory.mktemp("ref") / "run"
    run_cli("train", multi_yaml, "--out", out, "--quiet", *LONG)
    return out


def start_train(scenario: Path, out: Path) -> subprocess.Popen[str]:
    return subprocess.Popen(
        colornav_cmd("train", scenario, "--out", out, *LONG),
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        env=env(),
        cwd=ROOT,
    )


def wait_for(path: Path, proc: subprocess.Popen[str], timeout: float = 60.0) -> None:
    end = time.monotonic() + timeout
    while not path.exists():
        assert proc.poll() is None, f"run ended before {path.name} appeared: {proc.stderr}"
        assert time.monotonic() < end, f"{path} did not appear"
        time.sleep(0.01)


def events_recorded(run_dir: Path, global_iteration: int) -> int:
    """The byte size of events.csv that checkpoint `global_iteration` recorded."""
    path = run_dir / rundir.CHECKPOINTS / rundir.checkpoint_name(global_iteration)
    with np.load(path, allow_pickle=False) as z:
        return int(unpack_json(z["run/state_json"])["logs"]["events"][0])


def wait_past_checkpoint(run_dir: Path, proc: subprocess.Popen[str], timeout: float = 60) -> int:
    """Wait until events.csv on disk is longer than its newest checkpoint recorded (rows of
    iterations after it, flushed by the file's buffer); return that checkpoint's iteration."""
    end = time.monotonic() + timeout
    recorded: dict[int, int] = {}
    while True:
        assert proc.poll() is None, f"run ended before writing past a checkpoint: {proc.stderr}"
        assert time.monotonic() < end, "no rows past a checkpoint appeared"
        ckpts = rundir.list_checkpoints(run_dir)
        if ckpts:
            g = ckpts[-1][0]
            if g not in recorded:
                recorded[g] = events_recorded(run_dir, g)
            if (run_dir / rundir.EVENTS).stat().st_size > recorded[g]:
                return g
        time.sleep(0.005)


def test_train_prints_the_folder_and_is_deterministic(tmp_path: Path) -> None:
    tiny = ROOT / "scenarios" / "tiny.yaml"
    a = run_cli("train", tiny, "--out", tmp_path / "a", "--seed", "2")
    assert a.stdout == f"{tmp_path / 'a'}\n"  # not a terminal: no bar, only the path
    b = run_cli("train", tiny, "--out", tmp_path / "b", "--seed", "2")
    assert_same_run(tmp_path / "a", tmp_path / "b")
    meta = json.loads((tmp_path / "a" / "meta.json").read_text())
    assert (meta["seed"], meta["seed_source"], meta["status"]) == (2, "--seed", "complete")
    assert "train" in (tmp_path / "a" / "command.txt").read_text()
    # Not a terminal: no bar, but a plain progress line at the end of each pass (tiny: one).
    (line,) = b.stderr.splitlines()
    assert line.startswith("colornav: stage 1/1 ") and line.endswith(" it/s"), b.stderr
    q = run_cli("train", tiny, "--out", tmp_path / "q", "--seed", "2", "--quiet")
    assert q.stderr == ""
    # The default folder: RESULTS/<scenario>/<timestamp>_s<seed>/
    c = run_cli("train", tiny, "--results", tmp_path / "res")
    made = Path(c.stdout.strip())
    assert made.parent == tmp_path / "res" / "tiny" and made.name.endswith("_s1")
    assert rundir.is_complete(made)


@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGTERM])
def test_signal_then_resume_equals_uninterrupted(
    tmp_path: Path, multi_yaml: Path, reference: Path, sig: signal.Signals
) -> None:
    out = tmp_path / "run"
    proc = start_train(multi_yaml, out)
    wait_for(out / "checkpoints" / rundir.checkpoint_name(EVERY), proc)
    proc.send_signal(sig)
    stdout, stderr = proc.communicate(timeout=60)
    assert proc.returncode == 130, stderr
    assert stdout.splitlines()[-1] == str(out)
    assert "colornav resume" in stderr
    assert not rundir.is_complete(out)
    assert json.loads((out / "meta.json").read_text())["status"] == "interrupted"
    stopped_at = max(i for i, _ in rundir.list_checkpoints(out))
    assert EVERY <= stopped_at < TOTAL
    # Unfinished: eval and plot say so.
    for cmd in (("eval", "--checkpoint", out), ("plot", out)):
        r = run_cli(*cmd, check=False)
        assert r.returncode == 2 and "incomplete" in r.stderr and "Traceback" not in r.stderr
    r = run_cli("resume", out)
    assert r.stdout.splitlines()[-1] == str(out)
    assert_same_run(out, reference)
    meta = json.loads((out / "meta.json").read_text())
    assert meta["status"] == "complete" and meta["resumes"][0]["from_iteration"] == stopped_at


def test_sigkill_then_resume_loses_and_duplicates_nothing(
    tmp_path: Path, multi_yaml: Path, reference: Path
) -> None:
    """Killed as soon as events.csv holds rows written after the newest checkpoint: resuming
    from it must cut them back and write them again exactly once. No sleep: the kill follows
    what the run has written, not how fast it runs."""
    out = tmp_path / "run"
    proc = start_train(multi_yaml, out)
    wait_for(out / "checkpoints" / rundir.checkpoint_name(EVERY), proc)
    newest = wait_past_checkpoint(out, proc)
    proc.kill()
    proc.communicate(timeout=60)
    assert proc.returncode == -signal.SIGKILL
    assert not rundir.is_complete(out)
    # No checkpoint came between the trigger and the kill (the row buffer fills ~1,300
    # iterations after one, the next is 4000 later): the rows past it are still on disk.
    assert rundir.list_checkpoints(out)[-1][0] == newest < TOTAL
    assert (out / rundir.EVENTS).stat().st_size > events_recorded(out, newest)
    run_cli("resume", out)
    assert_same_run(out, reference)


def test_resume_and_train_refusals(tmp_path: Path, reference: Path, multi_yaml: Path) -> None:
    r = run_cli("resume", reference, check=False)
    assert r.returncode == 2 and "already complete" in r.stderr
    r = run_cli("train", multi_yaml, "--out", reference, check=False)
    assert r.returncode == 2 and "not empty" in r.stderr
    bad = write(tmp_path, "bad", MULTI.replace("iterations: 1300", "iterations: -3"))
    r = run_cli("train", bad, check=False)
    assert r.returncode == 2 and f"{bad}:" in r.stderr and "Traceback" not in r.stderr
    r = run_cli("train", multi_yaml, "--set", "brain.nope=1", check=False)
    assert r.returncode == 2 and "brain.nope" in r.stderr


def test_eval_json_schema_and_checkpoint_sources(tmp_path: Path, reference: Path) -> None:
    r = run_cli("eval", "--checkpoint", reference, "--json", "--stage", "open")
    result = json.loads(r.stdout)
    assert set(result) == {"stages", "total"}
    (entry,) = result["stages"]
    assert list(entry) == list(KEYS) and list(result["total"]) == list(KEYS)
    assert (entry["name"], entry["pass"], entry["iterations"], entry["targets"]) == (
        "open",
        1,
        1700 * SCALE,
        1,
    )
    assert entry["captures"] == len(entry["capture_order"]) <= 1
    # A periodic checkpoint file works too, and gives the same keys.
    ckpt = rundir.list_checkpoints(reference)[0][1]
    r = run_cli("eval", "--checkpoint", ckpt, "--json", "--passes", "1", "--stage", "box")
    assert [(e["name"], e["pass"]) for e in json.loads(r.stdout)["stages"]] == [("box", 1)]
    # The table (default output).
    r = run_cli("eval", "--checkpoint", reference, "--stage", "open")
    assert "open" in r.stdout and "total" in r.stdout and "capture order" in r.stdout
    # Broken inputs: one line on stderr, exit 2.
    junk = tmp_path / "junk.npz"
    junk.write_bytes(b"not a zip")
    for args in (
        ("eval", "--checkpoint", junk),
        ("eval", "--checkpoint", reference, "--stage", "nope"),
        ("eval",),
    ):
        r = run_cli(*args, check=False)
        assert r.returncode == 2 and len(r.stderr.strip().splitlines()) == 1, (args, r.stderr)


def test_eval_untrained_on_the_hand_worked_corridor(tmp_path: Path) -> None:
    corridor = write(tmp_path, "corridor", CORRIDOR)
    r = run_cli("eval", corridor, "--untrained", "--json")
    total = json.loads(r.stdout)["total"]
    assert (total["iterations"], total["collisions"], total["cells_visited"]) == (
        79,
        1,
        CORRIDOR_CELLS,
    )
    assert (total["captures"], total["targets"], total["capture_order"]) == (0, 0, [])
