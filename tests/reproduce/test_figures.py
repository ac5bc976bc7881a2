"""The report's seed choice (median seed, six-seed gallery) and its figures, on made-up records."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from colornav.reproduce.claims import Claim, Null
from colornav.reproduce.figures import (
    claim_figure,
    gallery_seeds,
    learning_curves,
    rank_seeds,
)


def _record(seed: int, last_collisions: int, captures: int) -> dict:
    def p(stage: str, k: int, coll: int, caps: int = 0, sc: str = "corridors") -> dict:
        return {
            "scenario": sc,
            "stage": stage,
            "pass": k,
            "iterations": 1000,
            "collisions": coll,
            "captures": caps,
        }

    return {
        "seed": seed,
        "job_id": f"job-{seed}",
        "train": [
            p("ring", 1, 20),
            p("ring", 2, last_collisions),
            p("targets", 1, 3, 2, "targets"),
        ],
        "tests": {"targets": [{"stage": "targets", "trained": {"captures": captures}}]},
    }


def test_rank_seeds_orders_by_last_corridor_pass_then_captures() -> None:
    recs = [_record(0, 5, 1), _record(1, 1, 0), _record(2, 1, 3), _record(3, 9, 9)]
    # last corridor pass: seed 1 and 2 have 1 collision, seed 2 captured more -> first
    assert [r["seed"] for r in rank_seeds(recs)] == [2, 1, 0, 3]


def test_gallery_spreads_six_seeds_best_to_worst() -> None:
    recs = [_record(s, s, 0) for s in range(20)]  # seed s has s collisions: rank = seed
    picked = [r["seed"] for r in gallery_seeds(recs)]
    assert picked == [0, 4, 8, 11, 15, 19]  # round(linspace(0, 19, 6)), best and worst in
    assert [r["seed"] for r in gallery_seeds(recs[:4])] == [0, 1, 2, 3]


def test_learning_curves_and_claim_figure_with_nulls(tmp_path: Path) -> None:
    recs = {"main": [_record(s, s, 1) for s in range(5)]}
    path = learning_curves(tmp_path, recs, (0.1, 0.5, 0.1))
    assert path is not None and (tmp_path / path).stat().st_size > 1000
    null = Null("control", "the control", 1.0, 0.5, 1.5, "fail", [1.0, 1.0, 0.5])
    claim = Claim("4", "s", "m", 3.0, 2.0, 4.0, 2.5, "pass", ">=", [2.0, 3.0, 4.0], nulls=[null])
    fig = claim_figure(tmp_path, claim, (0.1, 0.5, 0.1))
    assert (tmp_path / fig).is_file()
    assert np.isfinite(claim.value)
