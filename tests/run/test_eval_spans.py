"""Contact iterations inside the compiled spans (learning off: `eval`, a frozen brain's passes).

With learning off, `fastloop.run_span` runs contact iterations too: the brain's contact step
(`compiled_contact.decide` / `apply`), the world's contact resolution and captures
(`arena.settle_jit`). Each pass here is driven three ways through the pass driver: with the
spans, step by step with the compiled kernels (`fastloop.available` off), and step by step with
the NumPy reference (COLORNAV_KERNEL=numpy); every run of the driver (cut at uneven lengths, so
spans start and end inside contact episodes) is compared trace for trace: poses, turns, moved
distances, behaviours, AR bits, every contact's StepResult, the counts, the world's state, the
brain's last step and whole state, the next reflex signal.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest

from colornav.jit import ENV_VAR, HAVE_NUMBA
from colornav.reproduce.protocol import make_brain
from colornav.run import fastloop
from colornav.run.driver import Driver
from colornav.run.evaluate import evaluate
from colornav.scenario import Scenario, StageSpec, load_scenario
from colornav.world.arena import World
from tests.helpers import SCENARIOS

pytestmark = pytest.mark.skipif(not HAVE_NUMBA, reason="numba not installed")

MODES = ("spans", "steps", "numpy")
CUTS = (1, 37, 256, 3, 500, 129, 74)  # 1,000 iterations in uneven runs


def _stage(sc: Scenario, index: int, walls: bool) -> StageSpec:
    stage = sc.curriculum[index]
    if walls:
        return stage
    return stage.model_copy(update={"world": stage.world.model_copy(update={"walls": None})})


def _drive(
    sc: Scenario, stage: StageSpec, block: dict[str, Any], seed: int, mode: str, spans: list
) -> list[dict[str, Any]]:
    """The untrained brain of `seed` with the brain options `block`, learning off, driven
    through `stage` in `mode`; one record per driver run."""
    with pytest.MonkeyPatch.context() as mp:
        kernel = "numpy" if mode == "numpy" else "numba"
        mp.setenv(ENV_VAR, kernel)
        if mode == "steps":
            mp.setattr(fastloop, "available", lambda brain, world: False)
        real = fastloop.run_span

        def counting(*args: Any) -> fastloop.Span:
            span = real(*args)
            spans.append((args[6], span.t - args[3], span.status))  # (innate, ran, status)
            return span

        mp.setattr(fastloop, "run_span", counting)
        brain = make_brain(sc, block, seed)  # the untrained brain of `train`'s seed
        world = World(stage, sc.classes, sc.robot, kernel=kernel)
        bits = np.left_shift(np.int64(1), np.arange(brain.params.columns, dtype=np.int64))
        driver = Driver(brain, world, False, max(CUTS), bits)
        world.reset()
        driver.begin()
        out = []
        for n in CUTS:
            tr = driver.run(n)
            last = brain.last
            assert tr.n == n and last is not None
            out.append(
                {
                    "poses": tr.poses[: n + 1].copy(),
                    "turns": tr.turns[:n].copy(),
                    "moved": tr.moved[:n].copy(),
                    "behaviour": tr.behaviour[:n].copy(),
                    "attract": tr.attract[:n].copy(),
                    "contacts": list(tr.contacts),
                    "counts": (tr.collisions, tr.captures, driver.innate, brain.steps),
                    "world": world.get_state(),
                    "last": vars(last),
                    "brain": brain.state_dict(),
                }
            )
    return out


def _same(a: list[dict[str, Any]], b: list[dict[str, Any]]) -> None:
    for ra, rb in zip(a, b, strict=True):
        for key in ("poses", "turns", "moved", "behaviour", "attract"):
            assert np.array_equal(ra[key], rb[key]), key
        assert ra["contacts"] == rb["contacts"]
        assert ra["counts"] == rb["counts"]
        for part in ("world", "last", "brain"):
            assert ra[part].keys() == rb[part].keys()
            for key in ra[part]:
                assert np.array_equal(ra[part][key], rb[part][key]), (part, key)


CASES = [
    ("corridors", 0, True, {}, 0),  # walls: head-on contacts, runs of repulsive contacts
    ("targets", 0, True, {}, 1),  # captures inside the spans
    ("targets", 0, False, {}, 2),  # no walls: the invisible barrier (moved < speed)
    ("paper", 2, True, {"ablation": "hue_blind"}, 3),
    ("spatial", 0, True, {"preset": "literal"}, 4),
]


@pytest.mark.parametrize(("name", "index", "walls", "block", "seed"), CASES)
def test_contact_spans_are_the_step_by_step_and_numpy_traces(
    name: str, index: int, walls: bool, block: dict[str, Any], seed: int
) -> None:
    sc = load_scenario(SCENARIOS / f"{name}.yaml")
    stage = _stage(sc, index, walls)
    spans: list[tuple[int, int, int]] = []
    fast = _drive(sc, stage, block, seed, "spans", spans)
    _same(fast, _drive(sc, stage, block, seed, "steps", []))
    _same(fast, _drive(sc, stage, block, seed, "numpy", []))
    total = sum(CUTS)
    contacts = sum(len(r["contacts"]) for r in fast)
    if not walls:
        moved = np.concatenate([r["moved"] for r in fast])
        assert (moved < 0.5 * sc.robot.speed).any()  # the barrier was reached
        return
    assert contacts >= 0.01 * total  # contact-heavy indeed
    assert all(status != fastloop.CONTACT for *_, status in spans)  # none handed a contact back
    step_by_step = total - sum(ran for _, ran, _ in spans)
    # contact iterations (after a step that touched) outnumber those not run in spans
    behaviour = np.concatenate([r["behaviour"] for r in fast])
    assert np.count_nonzero(behaviour[:-1]) > 2 * step_by_step
    if name == "targets":
        assert sum(r["counts"][1] for r in fast) > 0  # captures ran inside the spans


def test_eval_untrained_json_is_the_reference() -> None:
    """`colornav eval --untrained`'s result object, every stage cut to 400 iterations."""
    sc = load_scenario(SCENARIOS / "corridors.yaml")
    short = [st.model_copy(update={"iterations": 400}) for st in sc.curriculum]
    sc = sc.model_copy(update={"curriculum": short})
    got = {}
    for mode in MODES:
        with pytest.MonkeyPatch.context() as mp:
            mp.setenv(ENV_VAR, "numpy" if mode == "numpy" else "numba")
            if mode == "steps":
                mp.setattr(fastloop, "available", lambda brain, world: False)
            got[mode] = evaluate(sc, None, seed=5)
    assert got["spans"] == got["steps"] == got["numpy"]
    assert got["spans"]["total"]["repulsive_contacts"] > 0
