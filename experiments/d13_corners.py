"""D13 probe: does the repulsive reflex's hysteresis (`reflex_hold`) ever change a run?

Usage: .venv/bin/python experiments/d13_corners.py [--seeds 0:8] [--out DIR]

Trains the default brain (learning on, from scratch) in two worlds built to make a robot meet
walls on both sides back to back, a 45-degree wedge it drives into and a 1.6-wide dead-end slot
it starts in (experiments/worlds/d13-*.yaml), once with `reflex_hold: 0` (the paper) and once
with 1, and compares the two runs of each seed array by array: metrics.csv and every trajectory
array. Prints one line per (world, seed): identical or the first difference, and collisions.
Cited in docs/notebook/decisions.md (D13).
"""

from __future__ import annotations

import argparse
import csv
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np

WORLDS = Path(__file__).resolve().parent / "worlds"


def _train(scenario: Path, seed: int, hold: int, out: Path) -> Path:
    run = out / f"{scenario.stem}-s{seed}-h{hold}"
    cmd = [sys.executable, "-m", "colornav", "train", str(scenario), "--seed", str(seed)]
    cmd += ["--set", f"brain.reflex_hold={hold}", "--out", str(run), "-q"]
    subprocess.run(cmd, check=True, capture_output=True)
    return run


def _difference(a: Path, b: Path) -> str | None:
    """None when the two runs measured the same, else what differs first."""
    if (a / "metrics.csv").read_text() != (b / "metrics.csv").read_text():
        return "metrics.csv"
    for fa in sorted((a / "trajectories").glob("*.npz")):
        with (
            np.load(fa, allow_pickle=False) as za,
            np.load(b / "trajectories" / fa.name, allow_pickle=False) as zb,
        ):
            for k in za.files:
                if not np.array_equal(za[k], zb[k]):
                    return f"{fa.name}:{k}"
    return None


def _collisions(run: Path) -> int:
    rows = [r for r in csv.DictReader((run / "metrics.csv").open()) if r["kind"] == "window"]
    return sum(int(r["collisions"]) for r in rows)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", default="0:8", help="START:STOP (tuning seeds)")
    ap.add_argument("--out", type=Path, default=None, help="keep the runs here")
    args = ap.parse_args()
    lo, hi = (int(x) for x in args.seeds.split(":"))
    with tempfile.TemporaryDirectory() as tmp:
        out = args.out or Path(tmp)
        out.mkdir(parents=True, exist_ok=True)
        same = total = 0
        for world in sorted(WORLDS.glob("d13-*.yaml")):
            for seed in range(lo, hi):
                r0, r1 = (_train(world, seed, h, out) for h in (0, 1))
                diff = _difference(r0, r1)
                total += 1
                same += diff is None
                verdict = "identical" if diff is None else "differs: " + diff
                print(
                    f"{world.stem} seed {seed}: {verdict}; collisions {_collisions(r0)} (hold 0)"
                    f" / {_collisions(r1)} (hold 1)"
                )
        print(f"{same} of {total} runs identical")


if __name__ == "__main__":
    main()
