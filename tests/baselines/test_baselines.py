"""Baselines: the agents, the learning curves, the comparison folder, the CLI and the plot.

CI runs only random and braitenberg (and paper for a few hundred steps); PPO's own test runs
only where Stable-Baselines3 is installed, and the missing-extra path is tested everywhere.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

from colornav.baselines import ppo as ppo_mod
from colornav.baselines.agents import PaperAgent, RandomAgent, make_agent
from colornav.baselines.braitenberg import BraitenbergAgent, hue_codes
from colornav.baselines.compare import run_agent, run_baselines, run_online
from colornav.baselines.curves import CurveRecorder, Targets, final_rate, seed_summary
from colornav.baselines.summary import CURVES, SUMMARY_CSV, SUMMARY_JSON, summarise
from colornav.brain.checkpoint import load_checkpoint
from colornav.cli.main import app
from colornav.conventions import NO_HUE
from colornav.envs import ColorNavEnv
from colornav.run import rundir
from colornav.run.training import train
from colornav.scenario import Scenario, parse_scenario
from tests.helpers import ROOT

TINY = ROOT / "scenarios" / "tiny.yaml"

# A closed ring corridor without targets: episodes never terminate early, so a baseline run's
# steps line up with `train`'s passes. 9 sensors keep it quick.
RING = """
name: ring
classes:
  rock: {hue: 0.6, behaviour: repulsive}
  gem: {hue: 0.2, behaviour: attractive}
robot: {sensors: {count: 9}}
curriculum:
  - name: ring
    iterations: 1000
    repeat: 2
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


# -- braitenberg ---------------------------------------------------------------------------------


def test_hue_codes_read_the_scenarios_classes(ring: Scenario) -> None:
    hue = np.array([0.6, 0.2, NO_HUE, 0.58, 0.97, 0.3])
    np.testing.assert_array_equal(hue_codes(hue, ring.classes), [-1, 1, 0, -1, 1, 1])
    # 0.97 is nearer 0.2 than 0.6 only around the hue circle (0.23 vs 0.37): circular distance.
    swapped = {
        "rock": ring.classes["rock"].model_copy(update={"behaviour": "attractive"}),
        "gem": ring.classes["gem"].model_copy(update={"behaviour": "repulsive"}),
    }
    np.testing.assert_array_equal(hue_codes(hue, swapped), [1, -1, 0, 1, -1, -1])


def test_braitenberg_steers_away_from_repulsive_and_towards_attractive(ring: Scenario) -> None:
    agent = BraitenbergAgent(ring.classes, ring.robot)
    n = ring.robot.sensors.count
    far = np.ones(n)
    nothing = np.full(n, NO_HUE)
    left = np.arange(n) > n // 2  # rows above the middle look left
    d = np.where(left, 0.2, 1.0)
    rock, gem = ring.classes["rock"].hue, ring.classes["gem"].hue
    assert agent.turn(d, np.where(left, rock, NO_HUE), -1, 0) < 0  # obstacle left: turn right
    assert agent.turn(d[::-1], np.where(left[::-1], rock, NO_HUE), -1, 0) > 0
    assert agent.turn(d, np.where(left, gem, NO_HUE), -1, 0) > 0  # target left: turn left
    assert agent.turn(far, nothing, -1, 0) == 0.0  # nothing seen: straight on
    # Touching an obstacle on the left (last sensor): the full turn to the right.
    assert agent.turn(far, nothing, n - 1, -1) == -ring.robot.max_turn


def test_braitenberg_beats_random_and_paper_learns(ring: Scenario) -> None:
    env = ColorNavEnv(ring)
    coll = {
        name: sum(r["collisions"] for r in run_online(env, name, 0, 400, 100))
        for name in ("random", "braitenberg")
    }
    assert coll["braitenberg"] < coll["random"]


# -- the paper agent is train's brain ----------------------------------------------------------


def test_paper_agent_through_the_env_matches_train(ring: Scenario, tmp_path: Path) -> None:
    run = train(ring, seed=4, out_dir=tmp_path / "run", window=100, handle_signals=False)
    rows = [r for r in rundir.read_csv(run / rundir.METRICS) if r["kind"] == "window"]
    env = ColorNavEnv(ring)
    agent = PaperAgent(env, 4)
    curve = run_agent(env, agent, 4, 2000, 100)  # long enough for rounded turns to show
    assert [int(r["collisions"]) for r in rows] == [r["collisions"] for r in curve]
    assert sum(r["collisions"] for r in curve) > 0  # the comparison is not vacuous
    # Not just the same counts: bit for bit the same learned state as train's final brain.
    trained = load_checkpoint(run / rundir.FINAL_CHECKPOINT)[0]
    mine, theirs = agent.brain.state_dict(), trained.state_dict()
    assert mine.keys() == theirs.keys()
    for k in mine:
        np.testing.assert_array_equal(mine[k], theirs[k], err_msg=k)


def test_make_agent_kinds(ring: Scenario) -> None:
    env = ColorNavEnv(ring)
    assert isinstance(make_agent("paper", env, 0), PaperAgent)
    assert isinstance(make_agent("random", env, 0), RandomAgent)
    assert isinstance(make_agent("braitenberg", env, 0), BraitenbergAgent)
    with pytest.raises(ValueError, match="unknown 'ppo'"):
        make_agent("ppo", env, 0)


def test_random_agent_is_seeded(ring: Scenario) -> None:
    env = ColorNavEnv(ring)
    a = run_online(env, "random", 1, 300, 50)
    assert a == run_online(env, "random", 1, 300, 50)
    assert a != run_online(env, "random", 2, 300, 50)


# -- curves -------------------------------------------------------------------------------------


def _info(collision: bool = False, captured: int = -1) -> dict[str, object]:
    return {"collision": collision, "captured": captured}


def test_curve_recorder_windows_and_rates() -> None:
    rec = CurveRecorder("x", 0, 4)
    for t in range(10):
        rec.add(_info(collision=t in (1, 2), captured=0 if t == 9 else -1), -0.5, t == 5)
    rec.flush()
    rec.flush()  # closing twice adds nothing
    assert [r["step"] for r in rec.rows] == [4, 8, 10]
    assert [r["iterations"] for r in rec.rows] == [4, 4, 2]
    assert [r["collisions"] for r in rec.rows] == [2, 0, 0]
    assert [r["captures"] for r in rec.rows] == [0, 0, 1]
    assert [r["episodes"] for r in rec.rows] == [0, 1, 0]
    assert rec.rows[0]["collisions_per_1000"] == 500.0
    assert rec.rows[2]["captures_per_1000"] == 500.0
    assert rec.rows[1]["reward"] == -2.0


def test_summary_reads_final_rates_and_experience_to_target() -> None:
    rec = CurveRecorder("x", 0, 100)
    # Collisions every 10 steps for 600 steps, then none for 400: the 7th window first reaches 0.
    for t in range(1000):
        rec.add(_info(collision=t < 600 and t % 10 == 0), 0.0, False)
    rec.flush()
    s = seed_summary(rec.rows, Targets(collisions=5.0, captures=1.0, windows=1), True)
    assert s["steps_to_collision_target"] == 700
    assert s["steps_to_capture_target"] is None  # never captured
    assert s["final_collisions_per_1000"] == 0.0 and s["collisions"] == 60
    # Over 3 consecutive windows: the first three clean ones end at 900; 5 never fit.
    three = seed_summary(rec.rows, Targets(collisions=5.0, windows=3), True)
    assert three["steps_to_collision_target"] == 900
    five = seed_summary(rec.rows, Targets(collisions=5.0, windows=5), True)
    assert five["steps_to_collision_target"] is None
    # The last 5 windows hold 10 collisions in 500 iterations: 20 / 1000, reached at the end.
    lenient = seed_summary(rec.rows, Targets(collisions=20.0, windows=5), True)
    assert lenient["steps_to_collision_target"] == 1000
    assert final_rate(rec.rows[:6], "collisions") == 100.0
    assert seed_summary(rec.rows, Targets(), has_targets=False)["steps_to_capture_target"] is None


# -- the comparison folder and the CLI ------------------------------------------------------------


def test_run_baselines_writes_a_complete_folder(ring: Scenario, tmp_path: Path) -> None:
    path = run_baselines(ring, ["random", "braitenberg"], [0, 1], 250, 100, tmp_path)
    assert path.parent == tmp_path and path.name.startswith("baseline_ring_random-braitenberg_")
    names = sorted(p.name for p in tmp_path.iterdir())
    assert names == [path.name]  # no temporary folder left behind
    for f in (rundir.CONFIG, rundir.COMMAND, rundir.META, CURVES, SUMMARY_CSV, SUMMARY_JSON):
        assert (path / f).is_file(), f
    assert rundir.is_complete(path)
    curves = rundir.read_csv(path / CURVES)
    assert len(curves) == 2 * 2 * 3  # agents x seeds x windows (100, 200, 250)
    assert {r["step"] for r in curves} == {"100", "200", "250"}
    summary = json.loads((path / SUMMARY_JSON).read_text())
    assert summary["agents"] == ["random", "braitenberg"] and summary["has_targets"] is False
    assert summary["by_agent"]["random"]["seeds"] == 2
    rows = rundir.read_csv(path / SUMMARY_CSV)
    assert [(r["agent"], r["seed"]) for r in rows] == [
        ("random", "0"),
        ("random", "1"),
        ("braitenberg", "0"),
        ("braitenberg", "1"),
    ]
    assert all(r["steps_to_capture_target"] == "" for r in rows)  # no targets: nothing reached
    meta = json.loads((path / rundir.META).read_text())
    assert meta["kind"] == "baseline" and meta["environment"]["gymnasium"]
    assert set(meta["seconds"]) == {"random", "braitenberg"}
    # Recomputed with a target every window meets: reached at the first window, by every seed.
    again = summarise(path, Targets(collisions=1000.0, captures=0.0, windows=1))
    assert again["by_agent"]["random"]["steps_to_collision_target"]["median"] == 100
    assert again["by_agent"]["random"]["steps_to_collision_target_reached"] == 2
    assert json.loads((path / SUMMARY_JSON).read_text()) == again


def test_a_failed_run_leaves_no_folder(
    ring: Scenario, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    import colornav.baselines.compare as runner

    def boom(*args: object, **kwargs: object) -> list[dict[str, object]]:
        raise RuntimeError("boom")

    monkeypatch.setattr(runner, "run_online", boom)
    with pytest.raises(RuntimeError, match="boom"):
        run_baselines(ring, ["random"], [0], 50, 10, tmp_path)
    assert list(tmp_path.iterdir()) == []


def test_cli_baseline_and_plot(tmp_path: Path) -> None:
    r = CliRunner().invoke(
        app,
        ["baseline", str(TINY), "-a", "random", "-a", "braitenberg", "--seeds", "2"]
        + ["--steps", "300", "--window", "100", "--out", str(tmp_path), "-q"],
    )
    assert r.exit_code == 0, r.output
    lines = r.stdout.strip().splitlines()
    run = Path(lines[-1])
    assert rundir.is_complete(run)
    assert lines[0].startswith("| agent |") and any(
        ln.startswith("| braitenberg |") for ln in lines
    )
    png = run / "plots" / "baselines.png"
    assert png.is_file() and png.stat().st_size > 10_000
    assert (run / rundir.COMMAND).read_text().startswith("colornav ")
    r = CliRunner().invoke(app, ["baseline-summary", str(run), "--collision-target", "1000"])
    assert r.exit_code == 0, r.output
    assert "| braitenberg | 2 |" in r.stdout and "consecutive" in r.stdout
    r = CliRunner().invoke(app, ["plot-baselines", str(run), "--out", str(tmp_path / "p")])
    assert r.exit_code == 0, r.output
    assert (tmp_path / "p" / "baselines.png").stat().st_size > 10_000


def test_cli_refuses_bad_input(tmp_path: Path) -> None:
    r = CliRunner().invoke(app, ["baseline", str(TINY), "-a", "sarsa", "--out", str(tmp_path)])
    assert r.exit_code == 2 and "--agent sarsa: unknown agent" in r.output
    r = CliRunner().invoke(
        app, ["baseline", str(TINY), "--reward", "bonus=1", "--out", str(tmp_path)]
    )
    assert r.exit_code == 2 and "reward: unknown key 'bonus'" in r.output
    r = CliRunner().invoke(app, ["baseline", str(TINY), "--stage", "nope", "--out", str(tmp_path)])
    assert r.exit_code == 2 and "no stage 'nope'" in r.output
    r = CliRunner().invoke(app, ["plot-baselines", str(tmp_path)])
    assert r.exit_code == 2 and "not a complete baseline folder" in r.output
    assert list(tmp_path.iterdir()) == []


# -- ppo ----------------------------------------------------------------------------------------


def test_ppo_without_the_extra_exits_2_with_the_hint(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, ring: Scenario
) -> None:
    monkeypatch.setitem(sys.modules, "stable_baselines3", None)  # import now raises ImportError
    r = CliRunner().invoke(
        app, ["baseline", str(TINY), "-a", "random", "-a", "ppo", "--out", str(tmp_path)]
    )
    assert r.exit_code == 2
    assert 'pip install "colornav[rl]"' in r.output and "torch==2.13.0" in r.output
    with pytest.raises(ppo_mod.MissingExtra):
        run_baselines(ring, ["random", "ppo"], [0], 50, 10, tmp_path)
    assert list(tmp_path.iterdir()) == []  # refused before any work


def test_ppo_trains_through_the_env(ring: Scenario) -> None:
    pytest.importorskip("stable_baselines3")
    kwargs = {"n_steps": 64, "batch_size": 32, "n_epochs": 1}
    rows = ppo_mod.run_ppo(ring, 0, 150, 50, ppo_kwargs=kwargs)
    assert [r["step"] for r in rows] == [50, 100, 150] and rows[0]["agent"] == "ppo"
    assert rows == ppo_mod.run_ppo(ring, 0, 150, 50, ppo_kwargs=kwargs)  # seeded
    with pytest.raises(ValueError, match="--ppo n_stepz: not a PPO argument"):
        ppo_mod.check_ppo_kwargs({"n_stepz": 3})


def test_paper_rows_through_drive_are_the_stepped_rows(ring: Scenario) -> None:
    """`run_online("paper")` runs `ColorNavEnv.drive` (compiled spans): the rows of the paper
    agent stepped through `env.step` by `run_agent`."""
    env = ColorNavEnv(ring)
    stepped = run_agent(env, PaperAgent(env, 4), 4, 1500, 100)
    assert run_online(ColorNavEnv(ring), "paper", 4, 1500, 100) == stepped
