"""Profile a real training run: `python benchmarks/profile_train.py [SCENARIO] [--scale S]
[--kernel numba|numpy] [--top N]` prints cProfile's top lines by own time.

A short `tiny` run first loads numba and the compiled kernels, so the profile shows the steady
state rather than the one-off start-up (about 0.5 s of import and cache loading per process).
`--kernel numpy` profiles the NumPy reference path: the code as it was before the fast path.
"""

from __future__ import annotations

import argparse
import cProfile
import io
import os
import pstats
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("scenario", nargs="?", default=str(ROOT / "scenarios" / "corridors.yaml"))
    ap.add_argument("--scale", type=float, default=0.34, help="iterations scale of the run")
    ap.add_argument("--kernel", choices=("numba", "numpy"), default="numba")
    ap.add_argument("--top", type=int, default=15)
    args = ap.parse_args(argv)
    os.environ["COLORNAV_KERNEL"] = args.kernel

    from colornav.run.training import train
    from colornav.scenario import load_scenario

    sc = load_scenario(args.scenario)
    with tempfile.TemporaryDirectory() as tmp:
        train(
            load_scenario(ROOT / "scenarios" / "tiny.yaml"),
            out_dir=Path(tmp) / "warm",
            handle_signals=False,
        )
        # CPU time, not wall: on a shared machine the wall clock also counts other processes.
        prof = cProfile.Profile(time.thread_time)
        c, w = time.process_time(), time.perf_counter()
        prof.enable()
        train(sc, out_dir=Path(tmp) / "run", iterations_scale=args.scale, handle_signals=False)
        prof.disable()
        cpu, wall = time.process_time() - c, time.perf_counter() - w
    n = sum(max(1, round(st.iterations * args.scale)) * st.repeat for st in sc.curriculum)
    print(
        f"{sc.name}, kernel {args.kernel}: {n} iterations, {cpu:.2f} s CPU "
        f"({cpu / n * 1e6:.0f} us/iteration under the profiler), {wall:.2f} s wall"
    )
    out = io.StringIO()
    pstats.Stats(prof, stream=out).sort_stats("tottime").print_stats(args.top)
    text = out.getvalue()
    print(text[text.index("   ncalls") :].rstrip())
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
