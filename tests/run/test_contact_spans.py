"""Contact-heavy passes with the compiled contact step (colornav/brain/compiled_contact.py).

Each pass is run three ways: the default (quiet spans, contact iterations in the compiled
contact kernels; with learning off inside the compiled spans themselves), the same with the
contact iterations in the Python `Brain.step` (the kernels switched off), and the NumPy
reference (COLORNAV_KERNEL=numpy): trajectories, collision and capture iterations, the brain's
whole state identical. Two shapes: `eval --untrained` (the
untrained brain, learning off: a contact every few iterations) and a short lifelong run (one
brain learning across the whole curriculum, walked twice).
"""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest

from colornav.brain import compiled_contact as cc
from colornav.jit import ENV_VAR, HAVE_NUMBA
from colornav.reproduce.protocol import make_brain, run_pass
from colornav.run import fastloop
from colornav.scenario import load_scenario
from colornav.world.arena import World
from tests.helpers import SCENARIOS

pytestmark = pytest.mark.skipif(not HAVE_NUMBA, reason="numba not installed")

MODES = ("compiled", "python", "numpy")


@pytest.fixture(scope="module", autouse=True)
def _spans_compiled_first() -> None:
    """Compile the spans before any test swaps `cc.apply` for its counting wrapper: numba
    types a compiled caller against the `cc.apply` it finds when it first compiles, and on a
    cold cache that would be the Python wrapper (a TypingError, not a wrong number)."""
    sc = load_scenario(SCENARIOS / "targets.yaml")
    stage = sc.curriculum[0]
    brain = make_brain(sc, {}, 0)
    world = World(stage, sc.classes, sc.robot, kernel="numba")
    for learn in (True, False):
        run_pass(brain, world, 200, learn)


def _run(
    name: str, block: dict[str, Any], seed: int, plan: list[tuple[int, int, bool]], mode: str
) -> tuple[list[dict[str, np.ndarray]], dict[str, np.ndarray], int]:
    """Passes of `plan` (stage index, iterations, learn) with one brain; (trajectories, brain
    state, compiled contact steps run)."""
    sc = load_scenario(SCENARIOS / f"{name}.yaml")
    ran = []
    with pytest.MonkeyPatch.context() as mp:
        kernel = "numpy" if mode == "numpy" else "numba"
        mp.setenv(ENV_VAR, kernel)
        real = cc.apply

        def counting(*args: Any) -> int:
            status = int(real(*args))
            ran.append(status == cc.OK)
            return status

        mp.setattr(cc, "apply", counting)
        real_span = fastloop.run_span

        def spanning(*args: Any) -> fastloop.Span:
            # contact iterations run inside the span: those after a step that touched
            t0, record, innate = args[3], args[5], args[6]
            span = real_span(*args)
            if span.t > t0:
                before = np.concatenate(([innate], record.behaviour[t0 : span.t - 1]))
                ran.extend([True] * int(np.count_nonzero(before)))
            return span

        mp.setattr(fastloop, "run_span", spanning)
        brain = make_brain(sc, block, seed)
        if mode == "python":
            brain._contact_fast = False
        worlds: dict[int, World] = {}
        trajs = []
        for index, iterations, learn in plan:
            stage = sc.curriculum[index]
            if index not in worlds:
                worlds[index] = World(stage, sc.classes, sc.robot, kernel=kernel)
            trajs.append(run_pass(brain, worlds[index], iterations, learn)["traj"])
    return trajs, brain.state_dict(), sum(ran)


def _same_runs(a: tuple, b: tuple) -> None:
    (ta, sa, _), (tb, sb, _) = a, b
    for pa, pb in zip(ta, tb, strict=True):
        for key in pa:
            assert np.array_equal(pa[key], pb[key]), key
    assert sa.keys() == sb.keys()
    for key in sa:
        assert np.array_equal(sa[key], sb[key]), key


@pytest.mark.parametrize(("name", "seed"), [("corridors", 0), ("targets", 2)])
def test_eval_untrained_is_the_reference(name: str, seed: int) -> None:
    """The untrained control, learning off, in every stage: contact-heavy."""
    sc = load_scenario(SCENARIOS / f"{name}.yaml")
    plan = [(i, min(st.iterations, 500), False) for i, st in enumerate(sc.curriculum)]
    runs = {mode: _run(name, {}, seed, plan, mode) for mode in MODES}
    _same_runs(runs["compiled"], runs["python"])
    _same_runs(runs["compiled"], runs["numpy"])
    contacts = sum(len(t["collision_iterations"]) for t in runs["compiled"][0])
    assert contacts >= 0.01 * sum(n for _, n, _ in plan)  # contact-heavy indeed
    assert runs["compiled"][2] >= contacts  # and the compiled contact step ran them
    assert runs["python"][2] == 0


@pytest.mark.parametrize(
    ("block", "seed"),
    [
        ({}, 1),
        ({"surprise_turn": 0.5, "u_depression": 0.2, "pi_learning": "near"}, 3),
        ({"attract_pi_rate": 0.25, "u_depression": 0.2}, 1),
        ({"contact_width": 0.25, "rr_budget": 0.6, "u_depression": 0.2}, 2),
        (
            {
                "consolidation_contacts": 4,
                "contact_width": 0.15,
                "contact_run_lessons": 1,
                "surprise_turn": 0.5,
                "u_depression": 0.5,
                "attract_pi_rate": 0.0,
            },
            3,
        ),
    ],
)
def test_a_short_lifelong_run_is_the_reference(block: dict[str, Any], seed: int) -> None:
    """One brain learning across the paper curriculum, walked twice (stages cut short)."""
    sc = load_scenario(SCENARIOS / "paper.yaml")
    plan = [(i, 400, True) for i in range(len(sc.curriculum))] * 2
    runs = {mode: _run("paper", block, seed, plan, mode) for mode in MODES}
    _same_runs(runs["compiled"], runs["python"])
    _same_runs(runs["compiled"], runs["numpy"])
    assert runs["compiled"][2] > 100
