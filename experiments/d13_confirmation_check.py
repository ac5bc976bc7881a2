"""D13 on a confirmation run's seeds: does the dropped hysteresis change the default brain there?

Usage: .venv/bin/python experiments/d13_confirmation_check.py RUN_DIR [--out DIR] [--workers 2]

Runs the reproduction's `main` variant with `reflex_hold: 1` (the value before D13 was dropped)
on RUN_DIR's seeds as ordinary reproduce jobs (OUT/runs/, resumable), and compares each seed's
behaviour digest (every pass of every test: colornav.reproduce.outcomes.behaviour_digest) with
RUN_DIR's own `main` jobs. Prints how many seeds behaved identically. Cited in
docs/reproduction.md (the third confirmation run).
"""

from __future__ import annotations

import argparse
import dataclasses
import json
from pathlib import Path

from colornav.reproduce.outcomes import DIGEST, Sweep, behaviour_digest, run_variants
from colornav.reproduce.plan import load_protocol
from colornav.reproduce.study import variants


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("run_dir", type=Path, help="a finished `colornav reproduce` folder")
    ap.add_argument("--out", type=Path, default=Path("results/d13-check"))
    ap.add_argument("--workers", type=int, default=2)
    args = ap.parse_args()
    ref: dict[int, str] = {}
    for rec in sorted(args.run_dir.glob("runs/reproduce-main-s*/record.json")):
        r = json.loads(rec.read_text(encoding="utf-8"))
        ref[int(r["seed"])] = behaviour_digest(r)
    seeds = sorted(ref)
    main_v = {v.name: v for v in variants("default", None, load_protocol())}["main"]
    hold = dataclasses.replace(
        main_v, name="d13-hold1", label="D13 hold 1", brain={"preset": "default", "reflex_hold": 1}
    )
    table, _ = run_variants([hold], seeds, args.out, False, Sweep(args.workers, None, False))
    mine = {s: row[DIGEST] for s, row in table.get("d13-hold1", {}).items()}
    differ = [s for s in seeds if mine.get(s) != ref[s]]
    print(f"{len(seeds) - len(differ)} of {len(seeds)} seeds identical; differ: {differ}")


if __name__ == "__main__":
    main()
