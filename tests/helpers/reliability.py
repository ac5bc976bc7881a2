"""Shared helpers of the reliability tests (tests/reliability/).

Sizes: every loop has a CI size and a full size; `COLORNAV_RELIABILITY=full` (set by
`make reliability`) selects the full ones. Figures: when `COLORNAV_RELIABILITY_REPORT` names a
file, each test appends one JSON line with what it did (cases fuzzed, kill points survived, ...),
which is where the numbers in docs/reliability.md come from.
"""

from __future__ import annotations

import csv
import json
import os
import resource
import subprocess
import sys
import threading
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from colornav.run import rundir
from colornav.store.npz import load_npz
from tests.helpers import ROOT

FULL = os.environ.get("COLORNAV_RELIABILITY") == "full"


def size(ci: int, full: int) -> int:
    """The loop size for this run: `ci` in the normal suite, `full` under make reliability."""
    return full if FULL else ci


def record(test: str, **figures: Any) -> None:
    """Append the figures of one test to $COLORNAV_RELIABILITY_REPORT (if set)."""
    target = os.environ.get("COLORNAV_RELIABILITY_REPORT")
    if not target:
        return
    path = Path(target)
    path.parent.mkdir(parents=True, exist_ok=True)
    line = json.dumps({"test": test, "full": FULL, **figures}, sort_keys=True)
    with open(path, "a", encoding="utf-8") as f:
        f.write(line + "\n")


def env() -> dict[str, str]:
    """Environment for a colornav subprocess: this checkout importable, no colour codes."""
    e = dict(os.environ)
    e["PYTHONPATH"] = str(ROOT) + os.pathsep + e.get("PYTHONPATH", "")
    e["NO_COLOR"] = "1"
    e["TERM"] = "dumb"
    e["COLUMNS"] = "200"
    return e


@dataclass
class Finished:
    """A colornav subprocess that ran to its end: status, output, wall time, peak memory."""

    returncode: int
    stdout: str
    stderr: str
    seconds: float
    max_rss_mb: float


def _limit_memory(limit_bytes: int) -> Any:
    def apply() -> None:
        resource.setrlimit(resource.RLIMIT_AS, (limit_bytes, limit_bytes))

    return apply


def run_colornav(
    args: list[str],
    *,
    cwd: Path | None = None,
    timeout: float = 120.0,
    memory_mb: int | None = None,
) -> Finished:
    """Run `python -m colornav ARGS` to completion, optionally under an address-space limit.

    The child is reaped with os.wait4, so its peak memory is its own. A child still running after
    `timeout` seconds is killed and the test fails: a hang is a bug.
    """
    t0 = time.perf_counter()
    proc = subprocess.Popen(
        [sys.executable, "-m", "colornav", *args],
        cwd=cwd or ROOT,
        env=env(),
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        preexec_fn=_limit_memory(memory_mb << 20) if memory_mb else None,
    )
    chunks: dict[str, bytes] = {}

    def drain(name: str, stream: Any) -> None:
        chunks[name] = stream.read()

    readers = [
        threading.Thread(target=drain, args=("out", proc.stdout)),
        threading.Thread(target=drain, args=("err", proc.stderr)),
    ]
    for t in readers:
        t.start()
    killer = threading.Timer(timeout, proc.kill)
    killer.start()
    try:
        _, status, usage = os.wait4(proc.pid, 0)
    finally:
        killer.cancel()
    proc.returncode = os.waitstatus_to_exitcode(status)  # reaped here, not by Popen
    for t in readers:
        t.join()
    seconds = time.perf_counter() - t0
    assert seconds < timeout, f"colornav {' '.join(args)} still running after {timeout} s"
    return Finished(
        proc.returncode,
        chunks["out"].decode("utf-8", "replace"),
        chunks["err"].decode("utf-8", "replace"),
        seconds,
        usage.ru_maxrss / 1024.0,
    )


def assert_clean_refusal(stderr: str, names: list[str]) -> list[str]:
    """stderr of a refused input: non-empty, no traceback, every line names one of `names`."""
    assert "Traceback" not in stderr, stderr
    lines = [ln for ln in stderr.split("\n") if ln]
    assert lines, "refused without saying why"
    for ln in lines:
        assert "\r" not in ln and "\x1b" not in ln, repr(ln)
        assert len(ln) < 4000, f"a problem line of {len(ln)} characters"
        assert any(ln.startswith(n) or f"included from {n}" in ln for n in names), (ln, names)
    return lines


def folder_bytes(folder: Path) -> dict[str, bytes]:
    """Every file under `folder` (relative path -> bytes): to prove nothing was touched."""
    return {
        str(p.relative_to(folder)): p.read_bytes() for p in sorted(folder.rglob("*")) if p.is_file()
    }


def results(run: Path) -> dict[str, bytes]:
    """What must be identical to the uninterrupted run (meta.json and command.txt hold times)."""
    out = {
        name: (run / name).read_bytes() for name in (rundir.CONFIG, rundir.METRICS, rundir.EVENTS)
    }
    out[rundir.FINAL_CHECKPOINT] = (run / rundir.FINAL_CHECKPOINT).read_bytes()
    for sub in (rundir.TRAJECTORIES, rundir.CHECKPOINTS):
        for p in sorted((run / sub).iterdir()):
            out[f"{sub}/{p.name}"] = p.read_bytes()
    return out


def assert_same_results(run: Path, reference: Path) -> None:
    got, want = results(run), results(reference)
    assert sorted(got) == sorted(want)
    for name in want:
        assert got[name] == want[name], f"{name} differs from the uninterrupted run"
    a, b = load_npz(run / rundir.FINAL_CHECKPOINT), load_npz(reference / rundir.FINAL_CHECKPOINT)
    assert sorted(a) == sorted(b) and all(np.array_equal(a[k], b[k]) for k in a)
    with open(run / rundir.METRICS, encoding="utf-8", newline="") as f:
        rows = [(r["kind"], r["stage"], r["pass"], r["iteration"]) for r in csv.DictReader(f)]
    assert len(rows) == len(set(rows)), "a metrics row is duplicated"
