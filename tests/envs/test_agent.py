"""`colornav.load_agent` (issue 17): a trained brain as a Gymnasium agent whose rollout of a
stage counts exactly what `colornav eval` counts for it."""

from __future__ import annotations

import copy
from collections import Counter
from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest

import colornav
from colornav.run import rundir, training
from colornav.run.evaluate import evaluate
from colornav.scenario import Scenario
from colornav.store.npz import CheckpointError


@pytest.fixture(scope="module")
def run(tmp_path_factory: pytest.TempPathFactory, multi: Scenario) -> Path:
    out = tmp_path_factory.mktemp("agent") / "run"
    return training.train(multi, None, out, iterations_scale=0.3, checkpoint_every=0)


def _rollout(agent: colornav.BrainAgent, stage: str) -> tuple[int, Counter[str]]:
    env = gym.make(colornav.ENV_ID, scenario=agent.scenario, stage=stage)
    obs, info = env.reset(seed=0)
    n, counts = 0, Counter[str]()
    while True:
        obs, _, terminated, truncated, info = env.step(np.array([agent.act(obs, info)]))
        n += 1
        name = info["class"]
        if name is not None:
            counts[f"contacts[{name}]"] += 1
            counts[f"episodes[{name}]"] += int(info["collision"] or info["captured"] >= 0)
            counts[f"captures[{name}]"] += int(info["captured"] >= 0)
            counts[f"object {info['object']}"] = 1
        counts["collisions"] += int(info["collision"])
        counts["captures"] += int(info["captured"] >= 0)
        counts["attractive_contacts"] += int(info["behaviour"] > 0)
        counts["repulsive_contacts"] += int(info["behaviour"] < 0)
        if terminated or truncated:
            return n, counts


@pytest.mark.parametrize(("stage", "learn"), [("open", False), ("open", True)])
def test_rollout_counts_are_evals(run: Path, stage: str, learn: bool) -> None:
    agent = colornav.load_agent(run / rundir.FINAL_CHECKPOINT, learn=learn)
    start = copy.deepcopy(agent.brain)
    n, counts = _rollout(agent, stage)
    # eval of the same brain over the episode's steps (an episode ends early once every target
    # is captured; eval runs the stage's whole length).
    sc = agent.scenario
    i = next(k for k, st in enumerate(sc.curriculum) if st.name == stage)
    cut = sc.model_copy(
        update={
            "curriculum": [
                *sc.curriculum[:i],
                sc.curriculum[i].model_copy(update={"iterations": n}),
                *sc.curriculum[i + 1 :],
            ]
        }
    )
    (e,) = evaluate(cut, start, [stage], learn=learn, passes=1)["stages"]
    for key in ("collisions", "captures", "attractive_contacts", "repulsive_contacts"):
        assert counts[key] == e[key], key
    for name, c in e["by_class"].items():
        for key in ("contacts", "episodes", "captures"):
            assert counts[f"{key}[{name}]"] == c[key], (name, key)
    assert sum(1 for k in counts if k.startswith("object ")) == sum(
        c["objects"] for c in e["by_class"].values()
    )
    assert e["repulsive_contacts"] + e["attractive_contacts"] > 0  # something happened


def test_load_agent_leaves_the_brain_and_refuses_junk(run: Path, tmp_path: Path) -> None:
    agent = colornav.load_agent(run)  # a run folder: its final checkpoint
    before = agent.brain.ar_weights.copy()
    _rollout(agent, "box")
    assert np.array_equal(agent.brain.ar_weights, before)  # learn=False: nothing learnt
    junk = tmp_path / "junk.npz"
    junk.write_bytes(b"no")
    with pytest.raises(CheckpointError):
        colornav.load_agent(junk)
