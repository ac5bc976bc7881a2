"""`eval --untrained`'s pass on IR-SIM's benchmark world, alone: CPU per iteration and the trace.

For before/after comparisons of the compiled loop: run it on two checkouts in turn (--tree:
the checkout whose colornav and benchmarks/bench.py are timed; default this one), several
times, alternating. It prints the median and best CPU microseconds per iteration over --passes
passes of 2,000 iterations (`bench.EvalPass`, the pass `bench.py --irsim` times against IR-SIM)
and a hash of the pass's trace (poses, turns, distances moved, behaviours): two trees that give
the same bits print the same hash.

    .venv/bin/python benchmarks/eval_pass.py [--tree DIR] [--passes 15]
"""

from __future__ import annotations

import argparse
import hashlib
import importlib
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
STEPS = 2000


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--tree", type=Path, default=ROOT, help="the checkout to time")
    parser.add_argument("--passes", type=int, default=15)
    args = parser.parse_args(argv)
    tree, passes = args.tree.resolve(), args.passes
    sys.path.insert(0, str(tree))  # that checkout's colornav and benchmarks, not this one's
    bench = importlib.import_module("benchmarks.bench")
    worlds = importlib.import_module("benchmarks.worlds")
    ev = bench.EvalPass(worlds.random_stage(400, "constant"), STEPS)
    tr = ev.driver.trace
    digest = hashlib.sha1()
    for a in (tr.poses[: tr.n + 1], tr.turns[: tr.n], tr.moved[: tr.n], tr.behaviour[: tr.n]):
        digest.update(np.ascontiguousarray(a).tobytes())
    us = sorted(ev.timed()[0] / STEPS * 1e6 for _ in range(passes))
    med = float(np.median(us))
    print(
        f"{tree}: median {med:.2f} us/iteration ({1e6 / med:,.0f}"
        f" steps/s), best {us[0]:.2f}, {passes} passes; trace {digest.hexdigest()[:12]}"
    )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
