"""Smoke test of `colornav reproduce`: a 2-seed quick run writes a well-formed report.

The claims' thresholds are not asserted here (a quick run is far too short to learn); the test
checks that every artefact exists and follows issue 5's schema, that a rerun reuses every job,
and the per-capture 'reactive seeking' metric on hand-made trajectories.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest
from shapely.geometry import Point
from typer.testing import CliRunner

from colornav.cli.main import app
from colornav.reproduce.claims import bootstrap, contacts_before_seeking, reactive_capture

KEYS = ["ci_high", "ci_low", "id", "metric", "passed", "statement", "threshold", "value"]


@pytest.fixture(scope="module")
def run(tmp_path_factory: pytest.TempPathFactory) -> Path:
    out = tmp_path_factory.mktemp("repro")
    args = ["reproduce", "--seeds", "2", "--quick", "--workers", "0", "--out", str(out), "-q"]
    res = CliRunner().invoke(app, args)
    assert res.exit_code == 0, res.output
    assert res.output.strip().splitlines()[-1] == str(out / "report.md")
    return out


def test_claims_json_schema(run: Path) -> None:
    data = json.loads((run / "claims.json").read_text())
    assert sorted(data) == ["claims", "colornav_version", "seeds"]
    assert data["seeds"] == 2
    ids = [c["id"] for c in data["claims"]]
    for want in ("1a", "1b", "1c", "2", "3a", "3b", "4", "4-swapped", "6a", "6a-distance", "6b"):
        assert want in ids
    assert sum(i.startswith("5-") for i in ids) == 4  # the four spatial stages
    for c in data["claims"]:
        assert sorted(c) == KEYS
        assert isinstance(c["passed"], bool)
        assert isinstance(c["threshold"], float)
        if c["value"] is not None:
            assert c["ci_low"] is None or c["ci_low"] <= c["value"] + 1e-12
            assert c["ci_high"] is None or c["value"] <= c["ci_high"] + 1e-12
    lit = json.loads((run / "claims_literal.json").read_text())
    assert sorted(lit) == ["claims", "colornav_version", "seeds"]


def test_report_sections_and_figures(run: Path) -> None:
    text = (run / "report.md").read_text()
    data = json.loads((run / "claims.json").read_text())
    for c in data["claims"]:
        verdict = "PASS" if c["passed"] else "FAIL"
        assert f"### Claim {c['id']}: {verdict}" in text
    assert "Quick mode" in text and "literal" in text and "Wall time" in text
    figs = [line.split("](")[1].rstrip(")") for line in text.splitlines() if line.startswith("![")]
    assert len(figs) >= len(data["claims"]) + 3
    for f in figs:
        png = (run / f).read_bytes()
        assert png[:8] == b"\x89PNG\r\n\x1a\n" and len(png) > 2000


def test_rerun_reuses_every_job(run: Path) -> None:
    args = ["reproduce", "--seeds", "2", "--quick", "--workers", "0", "--out", str(run), "-q"]
    res = CliRunner().invoke(app, args)
    assert res.exit_code == 0, res.output
    assert "Wall time" in (run / "report.md").read_text()
    assert "0 of 12 jobs computed now" in (run / "report.md").read_text()


def _straight(n: int, heading: float = 90.0) -> tuple[np.ndarray, np.ndarray]:
    poses = np.zeros((n + 1, 3))
    poses[:, 1] = np.arange(n + 1) * 0.35
    poses[:, 2] = heading
    return poses, np.zeros(n)


def test_reactive_capture_needs_a_turn_towards_the_target_from_afar() -> None:
    n = 20
    poses, turns = _straight(n)
    target = Point(0.0, n * 0.35 + 1.2).buffer(0.7)
    contact = np.zeros(n, dtype=np.int8)
    contact[-1] = 1
    # Straight ahead, no turn: not reactive (the control's way of capturing).
    assert not reactive_capture(poses, turns, contact, n - 1, target, 0.5, 10.0)
    # The same approach with the target off to the left and turns to the left: reactive.
    target = Point(-1.0, n * 0.35 + 1.0).buffer(0.7)
    turns[:] = 2.0
    assert reactive_capture(poses, turns, contact, n - 1, target, 0.5, 10.0)
    # Turning away from it: not reactive.
    turns[:] = -2.0
    assert not reactive_capture(poses, turns, contact, n - 1, target, 0.5, 10.0)
    # A repulsive contact just before the capture: the approach is too short to count.
    turns[:] = 2.0
    contact[n - 3] = -1
    assert not reactive_capture(poses, turns, contact, n - 1, target, 0.5, 10.0)


def test_contacts_before_seeking_and_bootstrap() -> None:
    passes = [{"reactive": [False, False]}, {"reactive": [False, True, True]}]
    assert contacts_before_seeking(passes) == 3.0
    assert math.isinf(contacts_before_seeking([{"reactive": [False]}]))
    med, lo, hi = bootstrap([1.0, 2.0, 3.0, 4.0, 100.0], rng=np.random.default_rng(1))
    assert med == 3.0 and lo <= med <= hi
    assert bootstrap([2.0, 2.0]) == (2.0, 2.0, 2.0)


def test_reactive_capture_counts_only_turns_made_while_attraction_is_active() -> None:
    n = 20
    poses, turns = _straight(n)
    turns[:] = 2.0
    target = Point(-1.0, n * 0.35 + 1.0).buffer(0.7)
    contact = np.zeros(n, dtype=np.int8)
    contact[-1] = 1
    angles = np.linspace(-90.0, 90.0, 25)
    off = np.zeros(n, dtype=np.int64)
    assert not reactive_capture(poses, turns, contact, n - 1, target, 0.5, 10.0, (off, angles))
    # AR active only in the rightmost column (-90 degrees): attraction to something else.
    right = np.ones(n, dtype=np.int64)
    assert not reactive_capture(poses, turns, contact, n - 1, target, 0.5, 10.0, (right, angles))
    every = np.full(n, (1 << 25) - 1, dtype=np.int64)
    assert reactive_capture(poses, turns, contact, n - 1, target, 0.5, 10.0, (every, angles))
