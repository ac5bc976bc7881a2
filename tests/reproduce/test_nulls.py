"""The nulls of issue 15 item 3: the hue-blind brain, the random walk, the hue-blind avoider.

Each null must really lack what it stands for: the hue-blind brain acts identically in two
worlds that differ only in hue; the random walk is a fixed function of its seed; the avoider
turns away from what it sees, whatever the hue. The protocol's `agent` field is checked like
every other field (one `FILE:LINE: field: message` per problem).
"""

from __future__ import annotations

import json
from typing import Any, get_args

import numpy as np
import pytest

from colornav.baselines.braitenberg import BraitenbergAgent
from colornav.brain.network import BLIND_HUE
from colornav.conventions import NO_HUE
from colornav.jit import HAVE_NUMBA
from colornav.reproduce import null_agents
from colornav.reproduce.plan import PROTOCOL, ProtocolError, VariantSpec, parse_protocol
from colornav.reproduce.protocol import agent_trace, make_brain, run_pass
from colornav.scenario import ClassSpec, Scenario, StageSpec, load_scenario
from colornav.world.arena import Observation, World
from tests.helpers import SCENARIOS

SHIPPED = PROTOCOL.read_text(encoding="utf-8")
BLIND = {"ablation": "hue_blind"}


def _stage(sc: Scenario, iterations: int) -> StageSpec:
    st = sc.curriculum[-1]
    return st.model_copy(update={"iterations": min(st.iterations, iterations)})


def _rehued(sc: Scenario, shift: float) -> dict[str, ClassSpec]:
    """The scenario's classes with every hue moved round the circle by `shift` (meanings kept)."""
    return {
        k: c.model_copy(update={"hue": round((c.hue + shift) % 1.0, 6)})
        for k, c in sc.classes.items()
    }


def _two_worlds(block: dict[str, Any], seed: int) -> list[dict[str, Any]]:
    """A learning pass then a test pass of targets.yaml's last stage, in the shipped hues and in
    hues shifted by 0.29, from the same seed's brain; the rows, turns and final weights."""
    sc = load_scenario(SCENARIOS / "targets.yaml")
    st = _stage(sc, 1500)
    out = []
    for classes in (sc.classes, _rehued(sc, 0.29)):
        brain = make_brain(sc, block, seed)
        world = World(st, classes, sc.robot)
        passes = [run_pass(brain, world, st.iterations, learn) for learn in (True, False)]
        out.append(
            {
                # a test pass's per-object record names each object's hue (claim 4's views):
                # the world's, not what the brain saw; the rest of the row must be identical
                "rows": [
                    json.dumps({k: v for k, v in p["row"].items() if k != "views"}) for p in passes
                ],
                "x": [p["traj"]["x"] for p in passes],
                "state": brain.state_dict(),
            }
        )
    return out


def test_read_hue_maps_every_seen_hue_to_one_and_keeps_nothing_seen() -> None:
    sc = load_scenario(SCENARIOS / "targets.yaml")
    hue = np.array([0.0, 0.333, 0.667, 0.999, NO_HUE, np.nan])
    blind = make_brain(sc, BLIND, 0).read_hue(hue)
    assert blind[:4].tolist() == [BLIND_HUE] * 4
    assert blind[4] == NO_HUE and np.isnan(blind[5])  # NaN still refused by brain.step
    assert make_brain(sc, BLIND, 0).hue_blind
    normal = make_brain(sc, {}, 0)
    assert not normal.hue_blind and normal.read_hue(hue) is hue


def test_hue_blind_brain_acts_identically_in_worlds_that_differ_only_in_hue() -> None:
    a, b = _two_worlds(BLIND, 5)
    assert a["rows"] == b["rows"]
    for pa, pb in zip(a["x"], b["x"], strict=True):
        assert np.array_equal(pa, pb)
    for key in a["state"]:
        assert np.array_equal(a["state"][key], b["state"][key]), key
    # the test can fail: the brain that sees hues learns a different brain in the other hues
    # (its random CI prototypes sit at different distances from the two hue sets)
    c, d = _two_worlds({}, 5)
    assert any(not np.array_equal(c["state"][k], d["state"][k]) for k in c["state"])


@pytest.mark.skipif(not HAVE_NUMBA, reason="numba not installed")
@pytest.mark.parametrize(
    ("name", "seed", "iterations"), [("targets", 7, 1200), ("corridors", 3, 900)]
)
def test_hue_blind_spans_steps_and_numpy_agree(name: str, seed: int, iterations: int) -> None:
    # the hue is mapped in the world's hue table for the compiled spans and in brain.step for
    # the steps: both the compiled and the NumPy path must give the same bits (D37)
    from tests.run.test_fastloop import _passes, _same

    sc = load_scenario(SCENARIOS / f"{name}.yaml")
    stage = _stage(sc, iterations)
    spans: list[Any] = []
    fast = _passes(sc, stage, BLIND, "spans", seed, spans)
    assert spans, "the hue-blind brain must keep the compiled spans"
    _same(fast, _passes(sc, stage, BLIND, "steps", seed, []))
    _same(fast, _passes(sc, stage, BLIND, "numpy", seed, []))


def _obs(distance: np.ndarray, hue: np.ndarray, contact_sensor: int = -1) -> Observation:
    contact = np.zeros(distance.size)
    if contact_sensor >= 0:
        contact[contact_sensor] = 1.0
    return Observation(distance=distance, hue=hue, contact=contact)


def test_random_walk_is_a_fixed_function_of_its_seed() -> None:
    sc = load_scenario(SCENARIOS / "corridors.yaml")
    mt = sc.robot.max_turn

    def turns(seed: int) -> list[float]:
        w = null_agents.make_null_agent("random", sc.robot, seed)
        return [w.turn(None, 0) for _ in range(500)]

    assert turns(3) == turns(3)
    assert turns(3) != turns(4)
    t = np.array(turns(3))
    assert t.min() >= -mt and t.max() <= mt
    # uniform on [-max_turn, max_turn]: mean near 0, about a quarter in each quarter of the range
    assert abs(t.mean()) < 0.1 * mt
    counts = np.histogram(t, bins=4, range=(-mt, mt))[0]
    assert counts.min() > 90
    # the stream is the one `colornav baseline --agent random` uses, apart from the brain's
    want = np.random.default_rng(np.random.SeedSequence([3, 1])).uniform(-mt, mt, 500)
    assert np.array_equal(t, want)
    # a whole pass is reproducible
    st = _stage(sc, 400)
    trs = []
    for _ in range(2):
        world = World(st, sc.classes, sc.robot)
        trs.append(agent_trace(null_agents.make_null_agent("random", sc.robot, 3), world, 400))
    assert np.array_equal(trs[0].poses, trs[1].poses)
    assert len(trs[0].contacts) == len(trs[1].contacts)


def test_avoider_turns_away_from_the_nearer_side_whatever_the_hue() -> None:
    sc = load_scenario(SCENARIOS / "corridors.yaml")
    robot = sc.robot
    n, mt = robot.sensors.count, robot.max_turn
    av = null_agents.make_null_agent("avoider", robot, 0)
    far = np.ones(n)
    left = far.copy()
    left[-10:] = 0.2  # sensor 0 is the rightmost: something near on the left
    for hue in (0.1, 0.6):
        h = np.where(left < 1.0, hue, NO_HUE)
        assert av.turn(_obs(left, h), 0) < 0.0  # turns right, away from it
        assert av.turn(_obs(left[::-1].copy(), h[::-1].copy()), 0) > 0.0  # mirrored: left
    assert av.turn(_obs(far, np.full(n, NO_HUE)), 0) == 0.0  # nothing seen: straight on
    # any contact is a bump: full turn away from the touched side, attractive or not
    h = np.full(n, NO_HUE)
    assert av.turn(_obs(far, h, n - 1), +1) == -mt
    assert av.turn(_obs(far, h, 0), -1) == mt


def test_avoider_is_braitenberg_told_every_object_is_repulsive() -> None:
    sc = load_scenario(SCENARIOS / "targets.yaml")
    robot = sc.robot
    n = robot.sensors.count
    av = null_agents.make_null_agent("avoider", robot, 0)
    one = {"object": ClassSpec(hue=0.0, behaviour="repulsive")}
    ref = BraitenbergAgent(one, robot)
    rng = np.random.default_rng(11)
    for _ in range(200):
        d = np.where(rng.random(n) < 0.5, rng.random(n), 1.0)
        h = np.where(d < 1.0, rng.random(n), NO_HUE)
        assert av.turn(_obs(d, h), 0) == pytest.approx(ref.turn(d, h, -1, 0), abs=1e-9)
        s = int(rng.integers(n))
        assert av.turn(_obs(d, h, s), -1) == ref.turn(d, h, s, -1)


def test_an_agent_pass_has_the_rows_of_a_brain_pass() -> None:
    sc = load_scenario(SCENARIOS / "targets.yaml")
    st = _stage(sc, 300)
    brain_row = run_pass(make_brain(sc, {}, 0), World(st, sc.classes, sc.robot), 300, True)
    for kind in ("random", "avoider"):
        agent = null_agents.make_null_agent(kind, sc.robot, 0)
        res = run_pass(agent, World(st, sc.classes, sc.robot), 300, True)
        assert sorted(res["row"]) == sorted(brain_row["row"])
        assert sorted(res["traj"]) == sorted(brain_row["traj"])
        assert res["row"]["iterations"] == 300


def test_agent_kinds_match_the_protocol_schema() -> None:
    assert get_args(VariantSpec.model_fields["agent"].annotation) == null_agents.AGENTS
    with pytest.raises(ValueError, match="agent: unknown 'walker'"):
        null_agents.make_null_agent("walker", load_scenario(SCENARIOS / "tiny.yaml").robot, 0)


def _problems(text: str) -> list[str]:
    with pytest.raises(ProtocolError) as err:
        parse_protocol(text, "p.yaml")
    return err.value.problems


def _line_of(text: str, needle: str) -> int:
    return next(i for i, t in enumerate(text.splitlines(), 1) if needle in t)


@pytest.mark.parametrize(
    ("old", "new", "field", "message"),
    [
        ("    agent: random\n", "    agent: walker\n", "variants.random.agent", "'brain'"),
        (
            "    agent: avoider\n",
            "    agent: avoider\n    brain: {eta: 0.5}\n",
            "variants.avoider.brain",
            "takes no brain block",
        ),
        (
            "  main:\n",
            "  main:\n    agent: random\n",
            "variants.main.agent",
            "the main variant is the brain",
        ),
        ("side_by_side: literal", "side_by_side: random", "side_by_side", "is not a brain"),
    ],
)
def test_a_bad_agent_is_file_line_field_message(
    old: str, new: str, field: str, message: str
) -> None:
    assert old in SHIPPED
    text = SHIPPED.replace(old, new, 1)
    line = _line_of(text, new.strip().splitlines()[-1])
    (problem,) = _problems(text)
    assert problem.startswith(f"p.yaml:{line}: {field}: "), problem
    assert message in problem


def test_every_claim_stands_beside_the_shipped_nulls_of_issue_15() -> None:
    plan = parse_protocol(SHIPPED, str(PROTOCOL))
    spec = plan.spec
    by_id = {c.id: c for c in spec.claims}
    agents = {"random", "avoider"}
    for cid in ("1a", "3a", "3b", "4", "5", "5-alone"):
        assert agents <= set(by_id[cid].nulls), cid
    # the avoidance-level claims: the avoider has their ability (it avoids by construction), so
    # it stands beside them as a reference, the random walk as a null (D42)
    for cid in ("1b", "1c", "2", "heldout-avoidance"):
        assert "random" in by_id[cid].nulls and by_id[cid].references == ["avoider"], cid
    for cid in ("3a", "3b", "4"):
        assert "hue-blind" in by_id[cid].nulls, cid
    for cid in ("3b-swapped", "4-swapped"):
        assert set(by_id[cid].nulls) >= {"hue-blind-swapped", "random-swapped", "avoider-swapped"}
    # a swapped null runs the swapped world, like the claim's own variant
    for name in ("hue-blind-swapped", "random-swapped", "avoider-swapped"):
        assert spec.variants[name].train == spec.variants["swapped"].train
        assert spec.variants[name].tests == spec.variants["swapped"].tests
    assert spec.variants["hue-blind"].brain == BLIND


def test_the_summary_cell_groups_nulls_by_verdict_those_that_pass_first() -> None:
    from types import SimpleNamespace

    from colornav.reproduce.claims import Null
    from colornav.reproduce.report import _nulls_cell

    def null(name: str, value: float, verdict: str) -> Null:
        return Null(name, name, value, value - 0.5, value + 0.5, verdict, [value])

    c = SimpleNamespace(
        nulls=[
            null("control", 1.0, "fail"),
            null("avoider", 4.0, "pass"),
            null("random", 2.0, "inconclusive"),
            null("literal", 0.25, "fail"),
        ]
    )
    assert _nulls_cell(c) == (  # type: ignore[arg-type]
        "**pass: avoider 4 [3.5, 4.5]** · inconclusive: random 2 [1.5, 2.5] · "
        "fail: control 1 [0.5, 1.5]; literal 0.25 [-0.25, 0.75]"
    )
    assert _nulls_cell(SimpleNamespace(nulls=[])) == "-"  # type: ignore[arg-type]
