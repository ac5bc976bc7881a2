"""CPU time of one `colornav reproduce` job per variant, with and without the quiet spans.

    python benchmarks/repro_job.py [--seed 1] [--variants main,literal] [--repeats 1]

Runs `reproduce.protocol.run_protocol` (the whole job: training passes, trained and control tests)
in a temporary folder, first with `colornav.run.fastloop` (the default) and then step by step
(`fastloop.available` patched to False), in the same process, and prints CPU microseconds per
iteration for both (medians over --repeats) and the load average. Both runs must return the
same record (the script checks it): the spans change the cost, never the result.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from colornav.reproduce.protocol import run_protocol  # noqa: E402
from colornav.reproduce.study import variant_spec, variants  # noqa: E402
from colornav.run import fastloop  # noqa: E402
from colornav.scenario import parse_scenario  # noqa: E402


def protocol(name: str) -> dict[str, Any]:
    v = next(v for v in variants() if v.name == name)
    spec = variant_spec(v, quick=False)
    return {
        "brain": spec["brain"],
        "train": [parse_scenario(t, f"{name}:train") for t in spec["train"]],
        "tests": {r: parse_scenario(t, f"{name}:{r}") for r, t in spec["tests"].items()},
    }


def iterations(rec: dict[str, Any]) -> int:
    n = sum(p["iterations"] for p in rec["train"])
    for entries in rec["tests"].values():
        n += sum(e["trained"]["iterations"] + e["control"]["iterations"] for e in entries)
    return n


def run(proto: dict[str, Any], seed: int, spans: bool) -> tuple[float, dict[str, Any]]:
    real = fastloop.available
    if not spans:
        fastloop.available = lambda brain, world: False
    try:
        with tempfile.TemporaryDirectory() as tmp:
            t0 = time.process_time()
            rec = run_protocol(proto, seed, Path(tmp), lambda *_: False)
            return time.process_time() - t0, rec
    finally:
        fastloop.available = real


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--variants", default=",".join(v.name for v in variants()))
    ap.add_argument("--repeats", type=int, default=1)
    ap.add_argument("--no-steps", action="store_true", help="skip the step-by-step run")
    args = ap.parse_args()
    warm = protocol("main")
    warm["train"] = warm["train"][:1]
    run(warm, 0, True)  # load the compiled kernels once
    print(f"load average {os.getloadavg()}")
    print(f"{'variant':<14}{'iterations':>11}{'spans us/it':>13}{'steps us/it':>13}{'ratio':>7}")
    for name in args.variants.split(","):
        proto = protocol(name)
        fast, slow = [], []
        for _ in range(args.repeats):
            cpu, rec = run(proto, args.seed, True)
            fast.append(cpu)
            if not args.no_steps:
                cpu_s, rec_s = run(proto, args.seed, False)
                slow.append(cpu_s)
                if json.dumps(rec, sort_keys=True) != json.dumps(rec_s, sort_keys=True):
                    raise SystemExit(f"{name}: the spans changed the record")
        n = iterations(rec)
        f_us = statistics.median(fast) / n * 1e6
        s_us = statistics.median(slow) / n * 1e6 if slow else float("nan")
        print(f"{name:<14}{n:>11}{f_us:>13.1f}{s_us:>13.1f}{s_us / f_us:>7.2f}")
    print(f"load average {os.getloadavg()}")


if __name__ == "__main__":
    main()
