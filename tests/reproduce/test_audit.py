"""The decision audit and the sensitivity analysis (issue 15, items 6 and 7).

The decision -> fields map must own every field of the literal preset; the paired statistics
and the outcomes are checked against values worked out by hand; the Latin hypercube stays in its
ranges; and a tiny audit and a tiny sensitivity run (a 60-iteration scenario, 2 seeds) write
their files and resume without computing anything again.
"""

from __future__ import annotations

import csv
import json
import math
from pathlib import Path

import pytest
from typer.testing import CliRunner

from colornav.brain import params
from colornav.cli.main import app
from colornav.reproduce import audit as audit_mod
from colornav.reproduce.outcomes import detected, outcomes, paired
from colornav.reproduce.plan import load_protocol
from colornav.reproduce.sensitivity import FACTORS, lhs_points, ranges
from colornav.reproduce.study import variants


def test_every_literal_field_belongs_to_exactly_one_decision() -> None:
    owned = audit_mod.field_map()  # raises if a field is claimed twice
    assert set(owned) == set(params.PRESETS["literal"])
    assert audit_mod.uncovered() == []
    assert [d.id for d in audit_mod.DECISIONS] == [f"D{i}" for i in range(1, 33)]
    mech = {d.id for d in audit_mod.DECISIONS if d.mechanism}
    assert {"D17", "D24", "D26"} <= mech


def test_a_new_literal_field_without_a_decision_is_refused(
    monkeypatch: pytest.MonkeyPatch, tmp_path: Path
) -> None:
    lit = {**params.PRESETS["literal"], "bump_width": 2.0}
    monkeypatch.setitem(params.PRESETS, "literal", lit)
    assert audit_mod.uncovered() == ["bump_width"]
    with pytest.raises(ValueError, match="bump_width belongs to no decision"):
        audit_mod.audit("1", tmp_path / "a", quick=True)


def test_toggles_move_only_the_decisions_fields() -> None:
    by = {d.id: d for d in audit_mod.DECISIONS}
    t = audit_mod.toggles(by["D17"])
    assert t == {
        "left_out": {"preset": "default", "colour_learning": "contact"},
        "added": {"preset": "literal", "colour_learning": "hue"},
    }
    t = audit_mod.toggles(by["D11"])
    assert t["left_out"] == {
        "preset": "default",
        "repel_credit": "all_active",
        "attract_credit": "all_active",
    }
    # pi_map_rate is 0 in both presets: toggling D23 builds the baseline again, so it is not run
    assert audit_mod.toggles(by["D23"]) == {}
    assert audit_mod.toggles(by["D1"]) == {}
    with pytest.raises(ValueError, match="unknown decision D99"):
        audit_mod.select("D17,D99")


def test_paired_by_hand() -> None:
    # every difference +1: median 1, degenerate interval; exact signed-rank p = 2 / 2^5
    p = paired([1, 2, 3, 4, 5], [2, 3, 4, 5, 6])
    assert (p.n, p.diff, p.ci_low, p.ci_high) == (5, 1.0, 1.0, 1.0)
    assert p.p == pytest.approx(2 / 32) and not p.identical
    assert detected(p)  # by the interval (p cannot reach 0.05 with 5 seeds)
    p6 = paired([0] * 6, [1, 2, 3, 4, 5, 6])
    assert p6.p == pytest.approx(2 / 64) and detected(p6)
    assert p6.diff == 3.5 and p6.ci_low <= 3.5 <= p6.ci_high and p6.ci_low >= 1
    assert not detected(paired([0.0, 0.0], [1.0, 2.0]))  # two seeds decide nothing
    same = paired([1.0, 2.0], [1.0, 2.0])
    assert same.identical and same.p == 1.0 and same.diff == 0.0
    # a NaN seed is left out of the pairs, and then the series are not called identical
    part = paired([1.0, math.nan, 3.0], [1.0, 5.0, 3.0])
    assert part.n == 2 and part.diff == 0.0 and not part.identical
    # mixed signs: the interval covers 0
    mixed = paired([0, 0, 0, 0], [1, -1, 2, -2])
    assert mixed.ci_low < 0 < mixed.ci_high and not detected(mixed)


def _row(collisions: int, captures: int, order: list[str], iterations: int = 1000) -> dict:
    return {
        "iterations": iterations,
        "collisions": collisions,
        "captures": captures,
        "capture_order": order,
    }


def test_outcomes_by_hand() -> None:
    rec = {
        "train": [
            {"scenario": "corridors", "iterations": 2000, "collisions": 10},
            {"scenario": "corridors", "iterations": 2000, "collisions": 3},
            {"scenario": "targets", "iterations": 1000, "collisions": 50},
        ],
        "tests": {
            "transfer": [
                {"trained": _row(2, 0, []), "control": _row(8, 0, [])},
                {"trained": _row(1, 0, []), "control": _row(4, 0, [])},
            ],
            "targets": [{"trained": _row(0, 4, [], 2000), "control": _row(0, 1, [], 2000)}],
            "spatial": [
                {"targets": 2, "nearest": "a", "trained": _row(0, 1, ["a"]), "control": {}},
                {"targets": 2, "nearest": "b", "trained": _row(0, 1, ["a"]), "control": {}},
                {"targets": 2, "nearest": "b", "trained": _row(0, 0, []), "control": {}},
                {"targets": 1, "nearest": "c", "trained": _row(0, 1, ["c"]), "control": {}},
            ],
        },
    }
    o = outcomes(rec)
    assert o["corridor_collisions"] == 1.5  # 3 in the last corridor pass of 2000
    assert o["transfer_ratio"] == 0.25  # (2 + 1) / (8 + 4)
    assert o["target_captures"] == 2.0  # 4 per 2000
    assert o["nearest_first"] == pytest.approx(1 / 3)  # the lone-target stage does not count
    rec["tests"] = {"transfer": [{"trained": _row(1, 0, []), "control": _row(0, 0, [])}]}
    o = outcomes(rec)
    assert math.isnan(o["transfer_ratio"]) and math.isnan(o["target_captures"])


def test_lhs_points_lie_in_their_ranges() -> None:
    main = {v.name: v for v in variants(protocol=load_protocol())}["main"]
    rs = ranges(main)
    assert rs["eta"].low == pytest.approx(0.2) and rs["eta"].high == pytest.approx(0.6)
    assert (rs["l"].low, rs["l"].high) == (6, 18)
    assert (rs["window"].low, rs["window"].high) == (3, 8)  # 2.5 and 7.5 rounded half up
    assert rs["radius"].low == 0.35  # 0.25 would be below the speed
    pts = lhs_points(rs, 50)
    assert len(pts) == 50 and pts == lhs_points(rs, 50)  # seeded
    for f in FACTORS:
        xs = [p[f.name] for p in pts]
        assert all(rs[f.name].low <= x <= rs[f.name].high for x in xs), f.name
        if f.integer:
            assert all(x == int(x) for x in xs)
        else:  # Latin: one point in each of the 50 strata of the range
            width = (rs[f.name].high - rs[f.name].low) / 50
            strata = sorted(int((x - rs[f.name].low) // width) for x in xs)
            assert strata == list(range(50)), f.name


TINY = """\
name: tiny
classes:
  wall: {hue: 0.667, behaviour: repulsive}
  food: {hue: 0.333, behaviour: attractive}
curriculum:
  - name: s1
    iterations: 60
    start: {x: 4, y: 4, heading: 45}
    world:
      size: [16, 16]
      walls: wall
      objects:
        - {id: b1, class: wall, rect: {min: [9, 2], max: [11, 6]}}
        - {id: t1, class: food, circle: {center: [8, 11], radius: 0.7}}
        - {id: t2, class: food, circle: {center: [12, 12], radius: 0.7}}
"""

PROTOCOL = """\
version: 1
seeds: {tuning: "0:40", confirmation: "100:140", retired: []}
bootstrap: {resamples: 200, seed: 1, confidence: 0.95}
repeats: {s1: 1}
variants:
  main:
    label: "{preset} preset"
    train: [tiny.yaml]
    tests: {transfer: tiny.yaml, targets: tiny.yaml, spatial: tiny.yaml}
  literal:
    label: literal
    brain: {preset: literal}
    inherit: false
    train: [tiny.yaml]
    tests: {transfer: tiny.yaml, targets: tiny.yaml, spatial: tiny.yaml}
claims:
  - id: "1b"
    group: "1"
    statement: few collisions
    metric: last_pass_collisions
    description: collisions per 1000 iterations in the last pass
    variant: main
    test: training
    threshold: 2.0
    direction: "<="
"""


@pytest.fixture(scope="module")
def protocol(tmp_path_factory: pytest.TempPathFactory) -> Path:
    root = tmp_path_factory.mktemp("tinyproto")
    (root / "tiny.yaml").write_text(TINY)
    (root / "protocol.yaml").write_text(PROTOCOL)
    return root / "protocol.yaml"


def _invoke(args: list[str]) -> str:
    res = CliRunner().invoke(app, args)
    assert res.exit_code == 0, res.output
    return res.output.strip().splitlines()[-1]


def test_tiny_audit_writes_its_files_and_resumes(protocol: Path, tmp_path: Path) -> None:
    out = tmp_path / "audit"
    args = ["audit", "--seeds", "2", "--only", "D17,D24,D23", "--workers", "0", "-q"]
    args += ["--out", str(out), "--protocol", str(protocol)]
    assert _invoke(args) == str(out / "audit.md")
    data = json.loads((out / "audit.json").read_text())
    assert data["seeds"] == [0, 1] and data["jobs"] == 12 and data["computed_jobs"] == 12
    # the folder's CPU: every job's own cpu_s, summed (what sizes the run elsewhere)
    cpu = [json.loads(f.read_text())["cpu_s"] for f in (out / "runs").glob("*/record.json")]
    assert data["cpu_s_measured_jobs"] == len(cpu) == 12
    assert data["cpu_s_total"] == pytest.approx(sum(cpu))
    assert f"{sum(cpu):.0f} CPU s over the 12 jobs" in (out / "audit.md").read_text()
    rows = {r["id"]: r for r in data["decisions"]}
    assert set(rows["D17"]["comparisons"]) == {"left_out", "added"}
    assert rows["D23"]["verdict"] == "not auditable"
    for cmp in rows["D24"]["comparisons"].values():
        assert set(cmp) == {
            "corridor_collisions",
            "transfer_ratio",
            "target_captures",
            "nearest_first",
        }
        assert all(p["n"] <= 2 for p in cmp.values())
    with (out / "audit.csv").open() as fh:
        assert len(list(csv.DictReader(fh))) == 2 * 2 * 4  # 2 decisions x 2 directions x 4
    text = (out / "audit.md").read_text()
    assert "| D17 | colour learning" in text and "**M**" in text
    assert (out / "command.txt").read_text().startswith("colornav ")  # as typed (sys.argv)
    assert json.loads((out / "config.json").read_text())["decisions"] == ["D17", "D24", "D23"]
    _invoke(args)  # resumes: nothing computed again, the same numbers
    again = json.loads((out / "audit.json").read_text())
    assert again["computed_jobs"] == 0 and again["decisions"] == data["decisions"]


def test_tiny_sensitivity_writes_its_files_and_resumes(protocol: Path, tmp_path: Path) -> None:
    out = tmp_path / "sens"
    args = ["sensitivity", "--oat-seeds", "2", "--lhs-points", "3", "--lhs-seeds", "1"]
    args += ["--factors", "eta,radius", "--workers", "0", "-q", "--out", str(out)]
    args += ["--protocol", str(protocol)]
    assert _invoke(args) == str(out / "sensitivity.md")
    data = json.loads((out / "sensitivity.json").read_text())
    # OAT: main + 2 factors x 2 levels, 2 seeds; LHS: 3 points x 1 seed
    assert data["jobs"] == 10 + 3 and data["computed_jobs"] == 13 and not data["failed"]
    cpu = [json.loads(f.read_text())["cpu_s"] for f in (out / "runs").glob("*/record.json")]
    assert len(cpu) == 13
    assert sum(data["cpu_s_total"].values()) == pytest.approx(sum(cpu))
    assert {r["factor"] for r in data["oat"]} == {"eta", "radius"}
    radius = [r for r in data["oat"] if r["factor"] == "radius" and r["level"] == "high"]
    assert radius[0]["value"] == 0.75 and radius[0]["n"] == 2
    for p in data["lhs_points"]:
        for name, f in data["factors"].items():
            assert f["low"] <= p[name] <= f["high"]
    with (out / "lhs.csv").open() as fh:
        assert len(list(csv.DictReader(fh))) == 3
    for name in ("tornado.png", "tornado.pdf", "oat.csv", "sensitivity.md", "config.json"):
        assert (out / name).stat().st_size > 100, name
    assert (out / "tornado.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    _invoke(args)
    again = json.loads((out / "sensitivity.json").read_text())
    assert again["computed_jobs"] == 0 and again["oat"] == data["oat"]


def test_bad_input_is_one_line(protocol: Path, tmp_path: Path) -> None:
    res = CliRunner().invoke(app, ["audit", "--only", "D99", "--out", str(tmp_path / "x")])
    assert res.exit_code == 2 and "unknown decision D99" in res.output
    res = CliRunner().invoke(app, ["sensitivity", "--factors", "zeta", "--out", str(tmp_path)])
    assert res.exit_code == 2 and "unknown factor zeta" in res.output


def test_too_few_seeds_is_no_candidate_to_drop() -> None:
    """Below MIN_SEEDS pairs no interval can call an effect: such a decision is not "none
    detected" (a candidate to drop) but "too few seeds"; identical behaviour still stands."""
    two = paired([0.0, 1.0], [5.0, 9.0])  # a large difference, on 2 seeds
    same = paired([1.0, 2.0], [1.0, 2.0])
    assert two.n == 2 and not detected(two)
    verdict = audit_mod._verdict
    assert verdict({"left_out": {"o": two}}, {"left_out": False}) == "too few seeds (< 3)"
    assert verdict({"left_out": {"o": same}}, {"left_out": True}) == "identical behaviour"
    three = paired([0.0, 1.0, 2.0], [0.5, 1.0, 1.5])  # differences +0.5, 0, -0.5
    assert verdict({"added": {"o": three}}, {"added": False}) == "none detected"
    assert "too few seeds (< 3)" not in audit_mod.QUIET
