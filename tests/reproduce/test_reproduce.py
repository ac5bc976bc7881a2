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
from colornav.reproduce.plan import load_protocol
from colornav.reproduce.study import variants

KEYS = sorted(
    ["ci_high", "ci_low", "id", "metric", "passed", "statement", "threshold", "value"]
    + ["direction", "verdict", "nulls", "references", "group", "paper", "variant", "test", "seeds"]
)
NULL_KEYS = ["ci_high", "ci_low", "label", "name", "p", "paired_test", "value", "verdict"]
TOP = ["claims", "colornav_version", "git", "protocol", "seed_list", "seed_set", "seeds"]
# the stage lengths against the protocol's (issue 17 item 7); size_note only when not 1
TOP = sorted([*TOP, "quick", "iterations_scale", "protocol_size", "size_note"])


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
    assert sorted(data) == TOP
    # --seeds 2: the first two tuning seeds, never confirmation seeds
    assert data["seeds"] == 2 and data["seed_list"] == [0, 1] and data["seed_set"] == "tuning[:2]"
    # --quick: not the protocol's size, and claims.json says so
    assert data["quick"] is True and data["protocol_size"] is False
    assert data["iterations_scale"] == 1.0 and "not the protocol's size" in data["size_note"]
    shipped = load_protocol()
    assert data["protocol"] == {
        "path": "scenarios/reproduce/protocol.yaml",
        "sha256": shipped.sha256,
    }
    assert isinstance(data["git"]["dirty"], bool) and len(data["git"]["commit"]) == 40
    ids = [c["id"] for c in data["claims"]]
    for want in ("1a", "1b", "1c", "2", "3a", "3b", "4", "4-inverted", "4-swapped", "6a", "6b"):
        assert want in ids
    assert "6a-distance" in ids
    # the equal-visual-angle world's two conditions and the spatial world's two far-alone stages
    assert sum(i.startswith("5-") for i in ids) == 4
    for c in data["claims"]:
        assert sorted(c) == KEYS
        assert isinstance(c["passed"], bool)
        assert c["verdict"] in ("pass", "fail", "inconclusive")
        assert c["passed"] == (c["verdict"] == "pass")
        assert c["seeds"] == [0, 1]
        for n in c["nulls"] + c["references"]:
            assert sorted(n) == NULL_KEYS and n["verdict"] in ("pass", "fail", "inconclusive")
        assert isinstance(c["threshold"], float)
        if c["value"] is not None:
            assert c["ci_low"] is None or c["ci_low"] <= c["value"] + 1e-12
            assert c["ci_high"] is None or c["value"] <= c["ci_high"] + 1e-12
    # every claim of the trained brain has its nulls beside it
    by_id = {c["id"]: c for c in data["claims"]}
    agents = {"random", "avoider"}  # issue 15 item 3: the null agents beside every claim
    assert {n["name"] for n in by_id["4"]["nulls"]} == {
        "control",
        "no-colour",
        "corridors-only",
        "literal",
        "hue-blind",
    } | agents
    assert {n["name"] for n in by_id["5-equal"]["nulls"]} == {
        "control",
        "no-colour",
        "u-frozen",
        "corridors-only",
        "literal",
    } | agents
    assert {n["name"] for n in by_id["4-swapped"]["nulls"]} == {
        "control",
        "hue-blind-swapped",
        "random-swapped",
        "avoider-swapped",
    }
    lit = json.loads((run / "claims_literal.json").read_text())
    assert sorted(lit) == TOP


def test_report_sections_and_figures(run: Path) -> None:
    text = (run / "report.md").read_text()
    data = json.loads((run / "claims.json").read_text())
    for c in data["claims"]:
        assert f"### Claim {c['id']}: {c['verdict'].upper()}" in text
        for n in c["nulls"]:
            assert f"- Null `{n['name']}`" in text
    assert "Seeds: tuning[:2] (2 seeds: 0..1)" in text
    assert "**Development run** (seeds tuning[:2])" in text
    assert "| claim | median [95% CI] | threshold | verdict | nulls [95% CI] |" in text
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
    jobs = 2 * len(variants(protocol=load_protocol()))  # 2 seeds of every variant
    assert f"0 of {jobs} jobs computed now" in (run / "report.md").read_text()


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
    assert (med, lo, hi) == (3.0, 1.0, 100.0)  # worked out in tests/test_claimset.py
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


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (
            ["--seeds", "many"],
            "--seeds many: expected tuning, confirmation, N, A:B or a list like 0,3,7",
        ),
        (["--seeds", "5:5"], "--seeds 5:5: empty range 5:5 (A:B means A..B-1)"),
        (["--seeds", "41"], "--seeds 41: N must be 1..40 (the tuning set)"),
    ],
)
def test_bad_seeds_are_one_line_exit_2(tmp_path: Path, args: list[str], message: str) -> None:
    res = CliRunner().invoke(app, ["reproduce", *args, "--out", str(tmp_path / "o"), "-q"])
    assert res.exit_code == 2
    assert res.output.strip() == message  # `--seeds TEXT: problem`, as every command says it
    assert not (tmp_path / "o").exists()  # nothing written


def test_bad_protocol_is_file_line_field_message(tmp_path: Path) -> None:
    text = load_protocol().path
    bad = tmp_path / "protocol.yaml"
    src = Path(text).read_text().replace('direction: "<="', 'direction: "<"', 1)
    bad.write_text(src)
    line = next(i for i, t in enumerate(src.splitlines(), 1) if 'direction: "<"' in t)
    res = CliRunner().invoke(app, ["reproduce", "--protocol", str(bad), "-q"])
    assert res.exit_code == 2
    assert res.output.strip().startswith(f"{bad}:{line}: claims[0].direction: ")
    assert "Traceback" not in res.output
