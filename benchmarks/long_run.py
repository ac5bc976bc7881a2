"""A long training run (10 million iterations by default) that checks what long runs need.

    python benchmarks/long_run.py --iterations 10000000 --out results/long-run   # make long-run

It trains a shipped stage as one run of many passes, in a `colornav train` subprocess, and every
few seconds samples the process's resident memory (/proc/PID/status) and the run folder's
metrics.csv (rows, last global iteration). At the end it checks, and exits 1 unless all hold:

- the run finished (exit 0, DONE written) with every metrics row present, none repeated;
- memory stayed flat: after warm-up, resident memory grows by less than MAX_GROWTH_MB (and the
  fitted slope is below MAX_SLOPE_MB per million iterations);
- metrics were written incrementally: new rows kept reaching metrics.csv during the run (they come
  in bursts, at least at every checkpoint), never a wait of more than a quarter of the run.

Writes samples.csv (time, iteration, rss_mb, metrics_rows) and summary.json next to the run.
"""

from __future__ import annotations

import argparse
import csv
import json
import math
import os
import subprocess
import sys
import time
from pathlib import Path
from typing import Any

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from colornav.scenario import dump_scenario_yaml, load_scenario  # noqa: E402

MAX_GROWTH_MB = 25.0  # resident memory may grow by this much after warm-up (allocator noise)
MAX_SLOPE_MB = 2.0  # ... and by at most this much per million iterations (fitted)
WINDOW = 5000  # iterations per metrics.csv window row
CHECKPOINT_EVERY = 100_000


def rss_mb(pid: int) -> float | None:
    """Resident memory of `pid` in MB, or None once it has gone."""
    try:
        with open(f"/proc/{pid}/status", encoding="ascii") as f:
            for line in f:
                if line.startswith("VmRSS:"):
                    return int(line.split()[1]) / 1024.0
    except OSError:
        return None
    return None


def metrics_progress(path: Path) -> tuple[int, int]:
    """(data rows, last global_iteration) of a growing metrics.csv (a partial last line ignored)."""
    try:
        data = path.read_bytes()
    except OSError:
        return 0, 0
    lines = data.split(b"\n")[1:-1]  # header off; the last piece may be an unfinished row
    if not lines:
        return 0, 0
    return len(lines), int(lines[-1].split(b",")[4])


def write_scenario(source: Path, stage: str, iterations: int, pass_length: int, out: Path) -> int:
    """One stage of `source`, run as ceil(iterations / pass_length) passes; returns the passes."""
    s = load_scenario(source)
    st = s.stage(stage)
    passes = max(1, math.ceil(iterations / pass_length))
    st = st.model_copy(update={"iterations": min(pass_length, iterations), "repeat": passes})
    s = s.model_copy(update={"name": "long-run", "curriculum": [st]})
    out.write_text(dump_scenario_yaml(s), encoding="utf-8")
    return passes


def check(
    samples: list[dict[str, float]], total: int, rows: list[dict[str, str]]
) -> dict[str, Any]:
    """The verdicts (see the module docstring) from the samples and the final metrics rows."""
    sec = np.array([s["seconds"] for s in samples], dtype=float)
    mem = np.array([s["rss_mb"] for s in samples], dtype=float)
    grow = np.array([s["metrics_rows"] for s in samples], dtype=float)
    # Progress in iterations, from time (the rows on disk say it only in bursts).
    it = sec / sec[-1] * total if samples else sec
    warm = it >= 0.1 * total  # after the first tenth: imports, first checkpoints, caches
    growth = slope = float("nan")
    if warm.sum() >= 3:
        base = float(np.median(mem[warm][: max(3, warm.sum() // 5)]))
        growth = float(mem[warm].max() - base)
        slope = float(np.polyfit(it[warm] / 1e6, mem[warm], 1)[0])
    # Rows reach the disk in bursts (the log is buffered and synced at every checkpoint), so
    # "incremental" means: new rows keep appearing, with no wait longer than a quarter of the run.
    t = np.array([0.0] + [s["seconds"] for s in samples])
    seen = np.concatenate([[0.0], grow])
    arrivals = t[1:][np.diff(seen) > 0]
    waits = np.diff(np.concatenate([[0.0], arrivals, t[-1:]]))
    longest = float(waits.max() / t[-1]) if t[-1] > 0 else 1.0
    keys = [(r["kind"], r["stage"], r["pass"], r["iteration"]) for r in rows]
    last = int(rows[-1]["global_iteration"]) if rows else 0
    return {
        "memory_growth_mb": round(growth, 2),
        "memory_slope_mb_per_million": round(slope, 3),
        "memory_flat": bool(growth < MAX_GROWTH_MB and slope < MAX_SLOPE_MB),
        "times_new_rows_appeared": int(arrivals.size),
        "longest_wait_for_new_rows": round(longest, 3),  # as a fraction of the run's time
        "metrics_incremental": bool(arrivals.size >= 3 and longest < 0.25),
        "metrics_rows": len(rows),
        "metrics_complete": bool(last == total and len(keys) == len(set(keys))),
    }


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("--iterations", type=int, default=10_000_000)
    ap.add_argument("--pass-length", type=int, default=1_000_000, help="iterations per pass")
    ap.add_argument("--scenario", type=Path, default=ROOT / "scenarios" / "corridors.yaml")
    ap.add_argument("--stage", default="wide-ring")
    ap.add_argument("--sample-seconds", type=float, default=10.0)
    ap.add_argument("--out", type=Path, default=ROOT / "results" / "long-run")
    args = ap.parse_args(argv)
    if args.iterations < 1 or args.pass_length < 1:
        ap.error("--iterations and --pass-length must be >= 1")

    args.out.mkdir(parents=True, exist_ok=True)
    run = args.out / "run"
    if run.exists():
        ap.error(f"{run} exists: remove it or pick another --out")
    scenario = args.out / "long-run.yaml"
    passes = write_scenario(args.scenario, args.stage, args.iterations, args.pass_length, scenario)
    total = min(args.pass_length, args.iterations) * passes
    cmd = [sys.executable, "-m", "colornav", "train", str(scenario), "--out", str(run), "--quiet"]
    cmd += ["--seed", "1", "--window", str(WINDOW), "--checkpoint-every", str(CHECKPOINT_EVERY)]
    env = {**os.environ, "PYTHONPATH": str(ROOT) + os.pathsep + os.environ.get("PYTHONPATH", "")}
    t0 = time.perf_counter()
    proc = subprocess.Popen(cmd, cwd=ROOT, env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    samples: list[dict[str, float]] = []
    print(f"long run: {total:,} iterations ({passes} passes), pid {proc.pid}", flush=True)
    while proc.poll() is None:
        time.sleep(args.sample_seconds)
        mem = rss_mb(proc.pid)
        if mem is None:
            break
        n_rows, iteration = metrics_progress(run / "metrics.csv")
        s = {"seconds": time.perf_counter() - t0, "iteration": iteration, "rss_mb": mem}
        samples.append({**s, "metrics_rows": n_rows})
        rate = iteration / max(s["seconds"], 1e-9)
        print(
            f"{s['seconds']:8.0f} s  {iteration:>11,} it  {mem:7.1f} MB  {n_rows:6d} rows  "
            f"{rate:6.0f} it/s",
            flush=True,
        )
    out, err = proc.communicate()
    seconds = time.perf_counter() - t0
    with open(args.out / "samples.csv", "w", encoding="utf-8", newline="") as f:
        w = csv.DictWriter(f, ["seconds", "iteration", "rss_mb", "metrics_rows"])
        w.writeheader()
        w.writerows(samples)
    rows: list[dict[str, str]] = []
    if (run / "metrics.csv").is_file():
        with open(run / "metrics.csv", encoding="utf-8", newline="") as f:
            rows = list(csv.DictReader(f))
    verdict = check(samples, total, rows)
    summary = {
        "iterations": total,
        "passes": passes,
        "seconds": round(seconds, 1),
        "iterations_per_second": round(total / seconds, 1),
        "exit_status": proc.returncode,
        "complete": (run / "DONE").is_file(),
        "samples": len(samples),
        "peak_rss_mb": round(max((s["rss_mb"] for s in samples), default=float("nan")), 1),
        **verdict,
    }
    (args.out / "summary.json").write_text(json.dumps(summary, indent=2) + "\n", encoding="utf-8")
    print(json.dumps(summary, indent=2))
    if proc.returncode != 0:
        print(err.decode(errors="replace")[-2000:], file=sys.stderr)
    ok = summary["complete"] and proc.returncode == 0
    ok = ok and verdict["memory_flat"] and verdict["metrics_incremental"]
    return 0 if ok and verdict["metrics_complete"] else 1


if __name__ == "__main__":
    raise SystemExit(main())
