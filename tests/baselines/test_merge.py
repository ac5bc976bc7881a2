"""`colornav baseline-merge`, the level held after reaching a target and the per-block table."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from typer.testing import CliRunner

from colornav.baselines.compare import run_baselines
from colornav.baselines.curves import Targets, rate_after, seed_summary
from colornav.baselines.merge import merge_baselines
from colornav.baselines.summary import CURVES, SUMMARY_CSV, SUMMARY_JSON
from colornav.baselines.table import format_blocks, format_table
from colornav.cli.main import app
from colornav.run import rundir
from colornav.scenario import Scenario, parse_scenario

RING = """
name: ring
classes:
  rock: {hue: 0.6, behaviour: repulsive}
  gem: {hue: 0.2, behaviour: attractive}
robot: {sensors: {count: 9}}
curriculum:
  - name: ring
    iterations: 1000
    start: {x: 2, y: 8, heading: 90}
    world:
      size: [16, 16]
      walls: rock
      objects:
        - {id: island, class: rock, rect: {min: [4, 4], max: [12, 12]}}
"""


@pytest.fixture(scope="module")
def ring() -> Scenario:
    return parse_scenario(RING, "ring.yaml")


def _rows(collisions: list[int], captures: list[int], window: int = 100) -> list[dict[str, int]]:
    return [
        {
            "step": window * (i + 1),
            "iterations": window,
            "collisions": c,
            "captures": k,
            "episodes": 0,
        }
        for i, (c, k) in enumerate(zip(collisions, captures, strict=True))
    ]


def test_rate_after_is_the_rate_over_the_rest_of_the_experience() -> None:
    rows = _rows([9, 1, 0, 2, 1], [0, 0, 1, 1, 2])
    # After step 200: windows 3-5, 3 collisions in 300 iterations = 10 / 1000; captures 4 -> 13.3.
    assert rate_after(rows, "collisions", 200) == pytest.approx(10.0)
    assert rate_after(rows, "captures", 200) == pytest.approx(4000.0 / 300)
    assert rate_after(rows, "collisions", None) is None
    assert rate_after(rows, "collisions", 500) is None  # nothing follows the last window
    s = seed_summary(rows, Targets(collisions=10.0, captures=10.0, windows=1), True)
    # <= 10 / 1000 first at window 2 (1 collision in 100 = 10); >= 10 captures / 1000 at 300.
    assert s["steps_to_collision_target"] == 200 and s["steps_to_capture_target"] == 300
    assert s["collisions_after_collision_target"] == pytest.approx(10.0)
    assert s["captures_after_capture_target"] == pytest.approx(15.0)  # 3 in 200


def test_format_blocks_pools_each_seed_then_takes_the_median() -> None:
    rows = [
        {"agent": "a", "seed": seed, **r}
        for seed, cs in ((0, [1, 3, 0, 0]), (1, [3, 5, 2, 2]), (2, [5, 1, 4, 4]))
        for r in _rows(cs, [0, 0, 1, 1])
    ]
    text = format_blocks({"agents": ["a"], "has_targets": True}, rows, 200)
    # Block 0-200: seeds pool to 20, 40, 30 / 1000 -> median 30; block 200-400: 0, 20, 40 -> 20.
    assert "| agent | 0-0.2k | 0.2-0.4k |" in text
    assert "| a | 30.0 / 0.0 | 20.0 / 10.0 |" in text


def test_merged_folders_summarise_as_one_run(ring: Scenario, tmp_path: Path) -> None:
    whole = run_baselines(ring, ["random", "braitenberg"], [0, 1], 600, 100, tmp_path / "w")
    parts = [
        run_baselines(ring, ["random"], [0], 600, 100, tmp_path / "p"),
        run_baselines(ring, ["random", "braitenberg"], [1], 600, 100, tmp_path / "p"),
        run_baselines(ring, ["braitenberg"], [0], 600, 100, tmp_path / "p"),
    ]
    merged = merge_baselines(parts, tmp_path / "m", command="colornav baseline-merge ...")
    assert rundir.is_complete(merged) and [p.name for p in (tmp_path / "m").iterdir()] == [
        merged.name
    ]

    def key(row: dict[str, str]) -> tuple[str, str, int]:
        return row["agent"], row["seed"], int(row["window"])

    assert sorted(rundir.read_csv(merged / CURVES), key=key) == sorted(
        rundir.read_csv(whole / CURVES), key=key
    )

    def by_run(path: Path) -> dict[tuple[str, str], dict[str, str]]:
        rows = rundir.read_csv(path / SUMMARY_CSV)  # wall time (seconds) differs run to run
        return {
            (r["agent"], r["seed"]): {c: v for c, v in r.items() if c != "seconds"} for r in rows
        }

    assert by_run(merged) == by_run(whole)
    meta = json.loads((merged / rundir.META).read_text())
    assert meta["agent_seeds"] == {"random": [0, 1], "braitenberg": [0, 1]}
    assert len(meta["sources"]) == 3 and meta["seconds"]["braitenberg"].keys() == {"0", "1"}
    table = format_table(json.loads((merged / SUMMARY_JSON).read_text()))
    assert "| random | 2 |" in table and "after it" in table


def test_merge_keeps_an_agent_with_fewer_seeds(ring: Scenario, tmp_path: Path) -> None:
    parts = [
        run_baselines(ring, ["random"], [0, 1], 300, 100, tmp_path / "p"),
        run_baselines(ring, ["braitenberg"], [0], 300, 100, tmp_path / "p"),
    ]
    summary = json.loads((merge_baselines(parts, tmp_path / "m") / SUMMARY_JSON).read_text())
    assert summary["by_agent"]["random"]["seeds"] == 2
    assert summary["by_agent"]["braitenberg"]["seeds"] == 1


def test_merge_refuses_folders_of_different_comparisons(ring: Scenario, tmp_path: Path) -> None:
    a = run_baselines(ring, ["random"], [0], 300, 100, tmp_path / "p")
    longer = run_baselines(ring, ["random"], [1], 400, 100, tmp_path / "p")
    again = run_baselines(ring, ["random"], [0], 300, 100, tmp_path / "p")
    with pytest.raises(rundir.RunDirError, match="meta.json steps 400 differs"):
        merge_baselines([a, longer], tmp_path / "m")
    with pytest.raises(rundir.RunDirError, match="random seed 0 is in two folders"):
        merge_baselines([a, again], tmp_path / "m")
    (a / rundir.DONE).unlink()
    r = CliRunner().invoke(app, ["baseline-merge", str(a), "--out", str(tmp_path / "m")])
    assert r.exit_code == 2 and "not a complete baseline folder" in r.output
    assert not (tmp_path / "m").exists() or list((tmp_path / "m").iterdir()) == []


def test_cli_merge_and_blocks(ring: Scenario, tmp_path: Path) -> None:
    parts = [run_baselines(ring, ["random"], [s], 600, 100, tmp_path / "p") for s in (0, 1)]
    r = CliRunner().invoke(
        app, ["baseline-merge", *map(str, parts), "--out", str(tmp_path / "m"), "--no-plot"]
    )
    assert r.exit_code == 0, r.output
    run = Path(r.stdout.strip().splitlines()[-1])
    assert "| random | 2 |" in r.stdout and rundir.is_complete(run)
    r = CliRunner().invoke(app, ["baseline-summary", str(run), "--blocks", "300"])
    assert r.exit_code == 0, r.output
    assert "| agent | 0-0.3k | 0.3-0.6k |" in r.stdout
    r = CliRunner().invoke(app, ["baseline-summary", str(run), "--blocks", "0"])
    assert r.exit_code == 2 and "--blocks must be >= 1" in r.output
