"""The two PPO agents: `ppo` (SB3 defaults) and `ppo-tuned` (one fixed rl-zoo-style setting).

The settings and the option parsing are checked everywhere; training runs only where
Stable-Baselines3 is installed (the `rl` extra), as in test_baselines.py.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

import pytest
import typer
from typer.testing import CliRunner

from colornav.baselines import ppo as ppo_mod
from colornav.baselines.agents import AGENTS, PPO_AGENTS
from colornav.baselines.compare import run_baselines
from colornav.cli.baselines import _pairs
from colornav.cli.main import app
from colornav.run import rundir
from colornav.scenario import Scenario, parse_scenario
from tests.helpers import ROOT

TINY = ROOT / "scenarios" / "tiny.yaml"
RING = """
name: ring
classes:
  rock: {hue: 0.6, behaviour: repulsive}
robot: {sensors: {count: 9}}
curriculum:
  - name: ring
    iterations: 100
    start: {x: 2, y: 8, heading: 90}
    world:
      size: [16, 16]
      walls: rock
      objects:
        - {id: island, class: rock, rect: {min: [4, 4], max: [12, 12]}}
"""
QUICK = {"n_steps": 64, "batch_size": 32, "n_epochs": 1}  # a few seconds of training


@pytest.fixture(scope="module")
def ring() -> Scenario:
    return parse_scenario(RING, "ring.yaml")


def test_every_ppo_agent_has_a_setting_and_the_tuned_one_is_the_documented_one() -> None:
    assert set(PPO_AGENTS) == set(ppo_mod.PPO_SETTINGS) and set(PPO_AGENTS) <= set(AGENTS)
    assert ppo_mod.ppo_setting("ppo") == {"kwargs": {}, "normalize_observations": False}
    assert ppo_mod.ppo_setting("ppo-tuned") == {
        "kwargs": {
            "n_steps": 1024,
            "batch_size": 64,
            "n_epochs": 10,
            "gamma": 0.995,
            "gae_lambda": 0.95,
            "ent_coef": 0.01,
            "learning_rate": 3e-4,
        },
        "normalize_observations": True,
    }
    # 1024 is a multiple of 64: every minibatch is full (SB3 warns otherwise).
    tuned = ppo_mod.PPO_SETTINGS["ppo-tuned"].kwargs
    assert tuned["n_steps"] % tuned["batch_size"] == 0


def test_ppo_option_values_are_read_as_yaml_scalars() -> None:
    got = _pairs(
        ["n_steps=512", "ent_coef=0.01", " gamma =0.99", "normalize_advantage=false"], "--ppo"
    )
    assert got == {"n_steps": 512, "ent_coef": 0.01, "gamma": 0.99, "normalize_advantage": False}
    assert isinstance(got["n_steps"], int) and isinstance(got["ent_coef"], float)
    with pytest.raises(typer.Exit) as exc:
        _pairs(["n_steps"], "--ppo")
    assert exc.value.exit_code == 2


def test_ppo_tuned_without_the_extra_exits_2_with_the_hint(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, ring: Scenario
) -> None:
    monkeypatch.setitem(sys.modules, "stable_baselines3", None)  # import now raises ImportError
    r = CliRunner().invoke(app, ["baseline", str(TINY), "-a", "ppo-tuned", "--out", str(tmp_path)])
    assert r.exit_code == 2 and 'pip install "colornav[rl]"' in r.output
    r = CliRunner().invoke(app, ["baseline", str(TINY), "--ppo", "n_steps", "--out", str(tmp_path)])
    assert r.exit_code == 2 and "--ppo n_steps: expected KEY=VALUE" in r.output
    with pytest.raises(ppo_mod.MissingExtra):
        run_baselines(ring, ["random", "ppo-tuned"], [0], 50, 10, tmp_path)
    assert list(tmp_path.iterdir()) == []  # refused before any work


def test_ppo_tuned_trains_seeded_and_the_folder_records_both_settings(
    ring: Scenario, tmp_path: Path
) -> None:
    pytest.importorskip("stable_baselines3")
    ppo_mod.check_ppo_kwargs(ppo_mod.PPO_SETTINGS["ppo-tuned"].kwargs)  # all PPO arguments
    rows = ppo_mod.run_ppo(ring, 0, 150, 50, ppo_kwargs=QUICK, agent="ppo-tuned")
    assert [r["step"] for r in rows] == [50, 100, 150] and rows[0]["agent"] == "ppo-tuned"
    assert rows == ppo_mod.run_ppo(ring, 0, 150, 50, ppo_kwargs=QUICK, agent="ppo-tuned")
    assert sum(r["episodes"] for r in rows) == 1  # episodes of 100 steps: one ended
    with pytest.raises(ValueError, match="unknown PPO agent 'ppo-fast'"):
        ppo_mod.run_ppo(ring, 0, 10, 10, agent="ppo-fast")
    path = run_baselines(ring, ["ppo", "ppo-tuned"], [0], 100, 50, tmp_path, ppo_kwargs=QUICK)
    meta = json.loads((path / rundir.META).read_text())
    assert meta["ppo_kwargs"] == QUICK
    assert meta["ppo_settings"]["ppo"] == ppo_mod.ppo_setting("ppo")
    assert meta["ppo_settings"]["ppo-tuned"] == ppo_mod.ppo_setting("ppo-tuned")
    assert {r["agent"] for r in rundir.read_csv(path / "curves.csv")} == {"ppo", "ppo-tuned"}
