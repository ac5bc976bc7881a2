"""Issue 16 item 2's targets, judged from `lifelong_probe.py --json` records with intervals.

Usage: python experiments/lifelong_targets.py FILE.jsonl --brain LABEL [--random random]
           --kind curriculum|scratch
The brain's and the random walk's records must cover the same seeds and tenths. Each target is
the median over seeds with its 95% percentile bootstrap interval (`colornav.reproduce.claims
.bootstrap`, the protocol's seeded Generator) and a three-way verdict by the interval
(`claims.verdict`: pass when it lies wholly on the target's side of the bound, fail when wholly
on the other side, inconclusive otherwise). Bounds that involve the random walk use its median
over the same seeds (its interval is printed beside, and is narrow: about +-5%).

`curriculum` (the walked curriculum, e.g. scenarios/paper.yaml at 300,000 iterations):
  - every tenth after the first: collisions per 1000 <= 2 (pass only if every tenth passes;
    fail if any tenth fails);
  - the last tenth: collisions <= 0.2x the random walk's last tenth;
  - the last tenth: captures >= 1.5x the random walk's.
`scratch` (an unfamiliar world learnt from scratch, e.g. 150,000 iterations):
  - the last tenth: collisions <= 0.2x the random walk's last tenth;
  - halving: the second tenth's collisions (30,000-60,000 with 30,000-iteration tenths) at most
    half the first tenth's, **or at most the final bound (0.2x the random walk's second tenth)**.
    The second clause is the decision of 2026-12-18 (docs/notebook/lifelong-learning.md, round
    6, written before any run it judges): the target asks that learning from scratch be fast,
    and a brain already at the issue's final level one tenth in has met that, whereas halving a
    first tenth that is already a fifth of random's asks for a fall inside the noise. The plain
    halving ratio is printed too. Statistic: median(second) / max(0.5 median(first), floor),
    with the brain's first and second tenths resampled together per seed; <= 1 meets it.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from pathlib import Path
from typing import Any

import numpy as np
from scipy import stats

from colornav.reproduce.claims import (
    BOOTSTRAP_RESAMPLES,
    BOOTSTRAP_SEED,
    CONFIDENCE,
    bootstrap,
    verdict,
)

EVERY_TENTH_MAX = 2.0  # collisions per 1000, every tenth after the first (paper.yaml)
LAST_VS_RANDOM_MAX = 0.2  # last tenth's collisions over the random walk's
CAPTURES_VS_RANDOM_MIN = 1.5  # last tenth's captures over the random walk's
HALVING = 0.5  # second tenth over the first


def records(path: Path) -> dict[str, dict[str, Any]]:
    """label -> the last record in `path` with that label (a rerun appends a newer one)."""
    out: dict[str, dict[str, Any]] = {}
    for line in path.read_text().splitlines():
        if line.strip():
            rec = json.loads(line)
            out[rec["label"]] = rec
    return out


def load(path: Path, label: str) -> dict[str, Any]:
    """The last record in `path` with this label."""
    found = records(path).get(label)
    if found is None:
        sys.exit(f"{path}: no record labelled {label!r}")
    return found


def columns(rec: dict[str, Any], key: str) -> np.ndarray:
    """(seeds, tenths) array of one quantity, rows sorted by seed."""
    rows = sorted(rec["rows"], key=lambda r: r["seed"])
    return np.array([r[key] for r in rows], dtype=np.float64)


def _fmt(point: float, low: float, high: float) -> str:
    return f"{point:.2f} [{low:.2f}, {high:.2f}]"


def halving(first: np.ndarray, second: np.ndarray, floor: float) -> tuple[float, float, float]:
    """median(second) / max(HALVING median(first), floor), paired percentile bootstrap."""

    def stat(a: np.ndarray, b: np.ndarray, axis: int = -1) -> np.ndarray:
        den = np.maximum(HALVING * np.median(a, axis=axis), floor)
        with np.errstate(divide="ignore", invalid="ignore"):
            return np.asarray(np.median(b, axis=axis) / den)

    point = float(stat(first, second))
    if first.size == 1:
        return (point, point, point)
    res = stats.bootstrap(
        (first, second),
        stat,
        paired=True,
        vectorized=True,
        n_resamples=BOOTSTRAP_RESAMPLES,
        confidence_level=CONFIDENCE,
        method="percentile",
        rng=np.random.default_rng(BOOTSTRAP_SEED),
    )
    return (point, float(res.confidence_interval.low), float(res.confidence_interval.high))


def judge(brain: dict[str, Any], rand: dict[str, Any], kind: str) -> list[tuple[str, str, str]]:
    """(target, measured, verdict) rows."""
    if sorted(brain["seeds"]) != sorted(rand["seeds"]):
        sys.exit("the brain's and the random walk's records cover different seeds")
    bc, rc = columns(brain, "collisions"), columns(rand, "collisions")
    out: list[tuple[str, str, str]] = []
    r_last = bootstrap(rc[:, -1])
    bound = LAST_VS_RANDOM_MAX * r_last[0]
    b_last = bootstrap(bc[:, -1])
    if kind == "curriculum":
        verdicts = []
        cells = []
        for i in range(1, bc.shape[1]):
            p, lo, hi = bootstrap(bc[:, i])
            verdicts.append(verdict(lo, hi, EVERY_TENTH_MAX, "<="))
            cells.append(f"{p:.1f} [{lo:.1f}, {hi:.1f}]")
        v = (
            "fail"
            if "fail" in verdicts
            else "pass"
            if set(verdicts) == {"pass"}
            else "inconclusive"
        )
        out.append((f"every tenth after the first <= {EVERY_TENTH_MAX:g}", "; ".join(cells), v))
    out.append(
        (
            f"last tenth <= {LAST_VS_RANDOM_MAX:g}x random ({_fmt(*r_last)}): <= {bound:.2f}",
            f"{_fmt(*b_last)} = {b_last[0] / r_last[0]:.2f}x",
            verdict(b_last[1], b_last[2], bound, "<="),
        )
    )
    if kind == "curriculum":
        bk, rk = columns(brain, "captures")[:, -1], columns(rand, "captures")[:, -1]
        r_k = bootstrap(rk)
        kb = CAPTURES_VS_RANDOM_MIN * r_k[0]
        b_k = bootstrap(bk)
        times = b_k[0] / r_k[0] if r_k[0] > 0 else math.inf
        out.append(
            (
                f"captures, last tenth >= {CAPTURES_VS_RANDOM_MIN:g}x random ({_fmt(*r_k)}): "
                f">= {kb:.2f}",
                f"{_fmt(*b_k)} = {times:.1f}x",
                verdict(b_k[1], b_k[2], kb, ">="),
            )
        )
    else:
        floor = LAST_VS_RANDOM_MAX * float(np.median(rc[:, 1]))
        p, lo, hi = halving(bc[:, 0], bc[:, 1], floor)
        plain = float(np.median(bc[:, 1]) / np.median(bc[:, 0]))
        out.append(
            (
                f"second tenth <= max({HALVING:g}x first, {LAST_VS_RANDOM_MAX:g}x random's "
                f"second = {floor:.2f}): ratio <= 1",
                f"{_fmt(p, lo, hi)} (first {np.median(bc[:, 0]):.2f}, second "
                f"{np.median(bc[:, 1]):.2f}; plain halving ratio {plain:.2f})",
                verdict(lo, hi, 1.0, "<="),
            )
        )
    return out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("file", type=Path)
    ap.add_argument("--brain", required=True)
    ap.add_argument("--random", default="random")
    ap.add_argument("--kind", choices=("curriculum", "scratch"), required=True)
    a = ap.parse_args()
    brain, rand = load(a.file, a.brain), load(a.file, a.random)
    seeds = brain["seeds"]
    print(f"{brain['scenario']}, {a.brain}, seeds {min(seeds)}-{max(seeds)} ({len(seeds)})")
    print("| target | measured, median [95% interval] | verdict |\n|---|---|---|")
    for target, measured, v in judge(brain, rand, a.kind):
        print(f"| {target} | {measured} | {v} |")


if __name__ == "__main__":
    main()
