"""Claims 4, 5, 6a, 6b measured fairly (issue 15, hue): the test worlds, the recolouring, the
in-view test and the metrics on fixed inputs worked out by hand."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from colornav.reproduce.claims import Resampling, estimate, verdict
from colornav.reproduce.claimset import METRICS
from colornav.reproduce.hueworld import behaviour_hues, in_view, recolour, views
from colornav.reproduce.metrics_hue import (
    angle_outcomes,
    contrast,
    hue_outcomes,
    seed_metrics_hue,
)
from colornav.reproduce.plan import load_protocol
from colornav.reproduce.protocol import make_brain, run_pass
from colornav.scenario import load_scenario, parse_scenario
from colornav.world.arena import World

ROOT = Path(__file__).resolve().parents[2] / "scenarios"
HOW = Resampling(resamples=1000, seed=1, confidence=0.95)


def _angle(start: tuple[float, float], centre: tuple[float, float], radius: float) -> float:
    """Half the angle a disc subtends from a point: asin(radius / distance to its centre)."""
    return math.asin(radius / math.dist(start, centre))


# --------------------------------------------------------------------------- the test worlds


def test_spatial_angle_far_target_subtends_the_near_ones_angle_or_more() -> None:
    s = load_scenario(ROOT / "reproduce" / "spatial-angle.yaml")
    names = [st.name for st in s.curriculum]
    assert names == ["equal-left", "equal-right", "larger-left", "larger-right"]
    for st in s.curriculum:
        start = (st.start.x, st.start.y)
        by_id = {o.id: o for o in st.world.objects}
        near, far = by_id["near"].circle, by_id["far"].circle
        a_near = _angle(start, tuple(near.center), near.radius)
        a_far = _angle(start, tuple(far.center), far.radius)
        # near: 4 units, radius 0.7 -> asin(0.175) = 10.08 degrees
        assert math.degrees(a_near) == pytest.approx(10.079, abs=1e-3)
        assert math.dist(start, tuple(far.center)) == pytest.approx(9.0, abs=1e-3)
        factor = 1.0 if st.name.startswith("equal") else 1.5
        assert a_far == pytest.approx(factor * a_near, rel=1e-3)
        # the far target is still the farther one (to its rim), on the other side
        assert math.dist(start, tuple(far.center)) - far.radius > 4.0 - near.radius
        side = -1 if st.name.endswith("left") else 1
        assert np.sign(near.center[0] - start[0]) == side
        assert np.sign(far.center[0] - start[0]) == -side


def test_hue_world_discs_are_identical_but_for_their_class_and_mirrored() -> None:
    s = load_scenario(ROOT / "reproduce" / "hue-only.yaml")
    places = {}
    for st in s.curriculum:
        objs = st.world.objects
        assert all(o.circle is not None and o.circle.radius == 0.7 for o in objs)
        # one class per stage (a mixed stage lets avoidance of one hue steer into the other)
        (cls,) = {o.class_ for o in objs}
        assert st.name.endswith(cls)
        centres = sorted(tuple(o.circle.center) for o in objs)
        # mirrored about the start's heading (up): every disc has its mirror image
        x0 = st.start.x
        for x, y in centres:
            assert any(math.dist((2 * x0 - x, y), c) < 1e-3 for c in centres)
        places.setdefault(st.name.split("-")[0], []).append(centres)
        assert st.world.walls == "wall" and (st.start.heading, x0) == (90, 15)
    # each layout once per class, at the same places
    assert sorted(places) == ["pair", "row"]
    assert all(len(v) == 2 and v[0] == v[1] for v in places.values())


# --------------------------------------------------------------------------- recolouring

_SOURCE = """
name: src
classes:
  border: {hue: 0.9, behaviour: repulsive}
  snack: {hue: 0.1, behaviour: attractive}
curriculum:
  - name: one
    iterations: 10
    start: {x: 5, y: 5, heading: 0}
    world: {size: [10, 10], walls: border, objects: []}
"""


def test_recolour_takes_hues_by_behaviour_and_swap_exchanges_the_objects_only() -> None:
    src = parse_scenario(_SOURCE, "src.yaml")
    assert behaviour_hues(src) == {"attractive": 0.1, "repulsive": 0.9}
    test = load_scenario(ROOT / "reproduce" / "hue-only.yaml")
    same = recolour(test, src, swap=False)
    assert {k: c.hue for k, c in same.classes.items()} == {
        "wall": 0.9,
        "attractive": 0.1,
        "repulsive": 0.9,
    }
    swapped = recolour(test, src, swap=True)
    assert {k: c.hue for k, c in swapped.classes.items()} == {
        "wall": 0.9,  # the walls keep the repulsive hue
        "attractive": 0.9,
        "repulsive": 0.1,
    }
    # behaviours and geometry untouched
    assert {k: c.behaviour for k, c in swapped.classes.items()} == {
        k: c.behaviour for k, c in test.classes.items()
    }
    assert swapped.curriculum == test.curriculum


def test_recolour_refuses_an_ambiguous_source_and_a_swap_of_the_walls_class() -> None:
    two = _SOURCE.replace("classes:\n", "classes:\n  cake: {hue: 0.3, behaviour: attractive}\n")
    with pytest.raises(ValueError, match="exactly one hue per behaviour"):
        behaviour_hues(parse_scenario(two, "two.yaml"))
    none = _SOURCE.replace("  snack: {hue: 0.1, behaviour: attractive}\n", "")
    with pytest.raises(ValueError, match="attractive"):
        behaviour_hues(parse_scenario(none, "none.yaml"))
    targets = load_scenario(ROOT / "targets.yaml")  # its walls and blocks share one class
    recolour(targets, parse_scenario(_SOURCE, "s"), swap=False)
    with pytest.raises(ValueError, match="cannot be swapped"):
        recolour(targets, parse_scenario(_SOURCE, "s"), swap=True)


def test_protocol_recolours_the_hue_worlds_with_the_trained_hues() -> None:
    from colornav.reproduce.study import variant_spec, variants

    vs = {v.name: v for v in variants(protocol=load_protocol())}
    targets = behaviour_hues(load_scenario(ROOT / "targets.yaml"))
    swapped = behaviour_hues(load_scenario(ROOT / "swapped.yaml"))
    spec = variant_spec(vs["main"], quick=True)
    hue = parse_scenario(spec["tests"]["hue"], "hue").classes
    inv = parse_scenario(spec["tests"]["hue-swapped"], "inv").classes
    assert hue["attractive"].hue == targets["attractive"] == inv["repulsive"].hue
    assert hue["repulsive"].hue == targets["repulsive"] == inv["attractive"].hue
    assert inv["wall"].hue == targets["repulsive"]
    own = parse_scenario(variant_spec(vs["swapped"], quick=True)["tests"]["hue"], "s").classes
    assert own["attractive"].hue == swapped["attractive"]


# --------------------------------------------------------------------------- in view


_VIEW = """
name: view
classes:
  wall: {hue: 0.6, behaviour: repulsive}
  food: {hue: 0.3, behaviour: attractive}
curriculum:
  - name: one
    iterations: 10
    start: {x: 20, y: 20, heading: 0}
    world:
      size: [40, 40]
      objects:
        - {id: ahead, class: food, circle: {center: [25, 20], radius: 0.5}}
        - {id: behind, class: food, circle: {center: [15, 20], radius: 0.5}}
        - {id: far, class: food, circle: {center: [31, 20], radius: 0.5}}
        - {id: rim, class: food, circle: {center: [20, 30.4], radius: 0.5}}
"""


def test_in_view_worked_by_hand() -> None:
    s = parse_scenario(_VIEW, "view.yaml")
    w = World(s.curriculum[0], s.classes, s.robot)
    # robot at (20, 20) heading east (0 degrees); range 10 from its rim: reach 10.5 from centre
    poses = np.array([[20.0, 20.0, 0.0], [20.0, 20.0, 180.0], [20.0, 20.0, 0.0]])
    alive = np.ones(3, dtype=bool)
    assert in_view(w, poses, 0, alive).tolist() == [True, False, True]  # 5 ahead; then behind
    assert in_view(w, poses, 1, alive).tolist() == [False, True, False]
    # 11 ahead: its rim at 10.5 = the reach (in), moved 0.1 further: out
    assert in_view(w, poses, 2, alive).tolist() == [True, False, True]
    assert not in_view(w, poses + [[-0.1, 0, 0]], 2, alive).any()
    # straight left (90 degrees off the heading, the edge ray of a 180-degree field): rim at 9.9
    assert in_view(w, poses, 3, alive).tolist() == [True, True, True]
    # a captured disc is invisible
    assert in_view(w, poses, 0, np.array([True, False, False])).tolist() == [True, False, False]


def test_views_first_seen_and_first_touched() -> None:
    s = parse_scenario(_VIEW, "view.yaml")
    w = World(s.curriculum[0], s.classes, s.robot)
    poses = np.array([[20.0, 20.0, 180.0], [20.0, 20.0, 0.0], [20.0, 20.0, 0.0]])
    v = views(w, poses, [(1, 0), (1, 0)])
    assert v["ids"] == ["ahead", "behind", "far", "rim"]
    assert v["seen"] == [1, 0, 1, 0]
    assert v["touched"] == [1, -1, -1, -1]
    assert v["behaviours"] == [1, 1, 1, 1]


def test_run_pass_records_views_in_test_passes_only() -> None:
    s = recolour(
        load_scenario(ROOT / "reproduce" / "hue-only.yaml"),
        load_scenario(ROOT / "targets.yaml"),
        swap=False,
    )
    brain = make_brain(s, {}, 3)
    w = World(s.curriculum[0], s.classes, s.robot)
    row = run_pass(brain, w, 60, learn=False)["row"]
    v = row["views"]
    assert v["ids"] == ["d1", "d2"] and v["behaviours"] == [1, 1]
    # heading up with the discs 35 degrees to either side, 5 away: both in view at once
    assert v["seen"] == [0, 0]
    captured = [
        v["ids"][i] for i, t in enumerate(v["touched"]) if t >= 0 and v["behaviours"][i] > 0
    ]
    assert captured == row["capture_order"]
    assert "views" not in run_pass(brain, w, 5, learn=True)["row"]


# --------------------------------------------------------------------------- the metrics


def _views(behaviours: list[int], seen: list[int], touched: list[int]) -> dict:  # type: ignore[type-arg]
    return {"trained": {"views": {"behaviours": behaviours, "seen": seen, "touched": touched}}}


def test_hue_outcomes_worked_by_hand() -> None:
    entries = [
        # attractive disc seen at 3 and touched at 10; repulsive seen, never touched
        _views([1, -1], [3, 4], [10, -1]),
        # repulsive touched at 5 before it was ever seen (blind bump: not an approach); an
        # attractive disc never seen
        _views([1, -1], [-1, 8], [-1, 5]),
        # both approached
        _views([1, -1], [0, 0], [20, 40]),
    ]
    got = hue_outcomes(entries)
    assert got["outcomes"] == [1.0, 1.0, 0.0]
    assert got["counts"] == {"seen+": 2, "approached+": 2, "seen-": 3, "approached-": 1}
    # P(approach | in view): 2 / 2 - 1 / 3
    assert contrast(got["counts"]) == pytest.approx(2 / 3)
    assert math.isnan(contrast({"seen+": 0, "approached+": 0, "seen-": 3, "approached-": 1}))


def _ms(per_seed: list[tuple[int, int, int, int]], role: str = "hue") -> list[dict]:  # type: ignore[type-arg]
    """Seeds from (seen+, approached+, seen-, approached-)."""
    out = []
    for seed, (sa, aa, sr, ar) in enumerate(per_seed):
        counts = {"seen+": sa, "approached+": aa, "seen-": sr, "approached-": ar}
        out.append({"seed": seed, role: {"outcomes": [1.0] * aa + [0.0] * ar, "counts": counts}})
    return out


def _judge(metric: str, ms: list[dict], threshold: float, direction: str) -> tuple[float, str]:  # type: ignore[type-arg]
    s = METRICS[metric](ms)
    if isinstance(s, dict):  # a per-condition metric: its one condition
        (s,) = s.values()
    value, lo, hi = estimate(s.per_seed, None, s.groups, HOW)
    return value, verdict(lo, hi, threshold, direction)


def test_claim4_passes_for_seeking_and_not_for_avoiding_chance_or_nothing() -> None:
    # 10 seeds approaching 5 of 6 attractive discs and 0 of 6 repulsive: 5/6 everywhere
    seeking = _ms([(6, 5, 6, 0)] * 10)
    assert _judge("hue_contrast", seeking, 0.5, ">=") == (pytest.approx(5 / 6), "pass")
    # a hue-blind approacher: 3 of 6 of each
    blind = _ms([(6, 3, 6, 3)] * 10)
    assert _judge("hue_contrast", blind, 0.5, ">=") == (0.0, "fail")
    # a pure avoider: never the repulsive discs, the others by chance (1 of 6): the old ratio
    # and a share of approached discs (1 / 1) read this as discrimination
    avoider = _ms([(6, 1, 6, 0)] * 10)
    assert _judge("hue_contrast", avoider, 0.5, ">=") == (pytest.approx(1 / 6), "fail")
    # touches nothing: 0, fails
    nothing = _ms([(6, 0, 6, 0)] * 10)
    assert _judge("hue_contrast", nothing, 0.5, ">=") == (0.0, "fail")
    s = METRICS["hue_contrast"](_ms([(6, 5, 6, 0), (6, 1, 6, 1)]))
    assert s.per_seed == [pytest.approx(5 / 6), 0.0]
    assert s.extra["P(approach | in view), attractive class"] == pytest.approx(6 / 12)
    assert s.extra["P(approach | in view), repulsive class"] == pytest.approx(1 / 12)


def test_claim6b_passes_at_chance_and_not_for_touching_nothing() -> None:
    blind = _ms([(6, 3, 6, 3)] * 10)
    assert _judge("hue_contrast_ablated", blind, 0.25, "<=") == (0.0, "pass")
    # touches nothing: each seed scores 1, fails (the old "1x" passed here)
    nothing = _ms([(6, 0, 6, 0)] * 10)
    assert _judge("hue_contrast_ablated", nothing, 0.25, "<=") == (1.0, "fail")
    seeking = _ms([(6, 5, 6, 0)] * 10)
    assert _judge("hue_contrast_ablated", seeking, 0.25, "<=")[1] == "fail"


def test_claim4_inverted_passes_when_the_preference_follows_the_hue() -> None:
    # hues exchanged: the brain now approaches the repulsive class (showing the attractive hue)
    follows = _ms([(6, 0, 6, 5)] * 10, role="hue-swapped")
    assert _judge("hue_contrast_swapped", follows, -0.5, "<=") == (pytest.approx(-5 / 6), "pass")
    # prefers the attractive class whatever its hue (impossible by hue alone): fails
    by_class = _ms([(6, 5, 6, 0)] * 10, role="hue-swapped")
    assert _judge("hue_contrast_swapped", by_class, -0.5, "<=")[1] == "fail"
    nothing = _ms([(6, 0, 6, 0)] * 10, role="hue-swapped")
    assert _judge("hue_contrast_swapped", nothing, -0.5, "<=") == (0.0, "fail")


def _angle_entry(stage: str, order: list[str], targets: int = 2) -> dict:  # type: ignore[type-arg]
    return {
        "stage": stage,
        "targets": targets,
        "nearest": "near",
        "trained": {"capture_order": order},
    }


def test_angle_outcomes_and_claim5_chance_worked_by_hand() -> None:
    entries = [
        _angle_entry("equal-left", ["near", "far"]),
        _angle_entry("equal-right", ["far"]),
        _angle_entry("larger-left", []),
        _angle_entry("alone", ["far"], targets=1),
    ]
    assert angle_outcomes(entries) == {
        "equal-left": {"nearest": 1.0, "any": True},
        "equal-right": {"nearest": 0.0, "any": True},
        "larger-left": {"nearest": 0.0, "any": False},
    }
    assert set(seed_metrics_hue({"angle": entries})) == {"angle"}
    # four seeds, (left, right): near first both; far first left, near right; nothing left,
    # near right; near left, far first right
    orders = [
        (["near"], ["near", "far"]),
        (["far", "near"], ["near"]),
        ([], ["near"]),
        (["near"], ["far"]),
    ]
    ms = [
        {
            "seed": i,
            **seed_metrics_hue(
                {"angle": [_angle_entry("equal-left", a), _angle_entry("equal-right", b)]}
            ),
        }
        for i, (a, b) in enumerate(orders)
    ]
    (s,) = METRICS["nearest_first_angle"](ms).values()
    assert s.groups == [[1.0, 1.0], [0.0, 1.0], [0.0, 1.0], [1.0, 0.0]]
    # pooled: 5 of 8; chance = half of the 7 of 8 arrangements with a capture
    assert estimate(s.per_seed, None, s.groups, HOW)[0] == pytest.approx(5 / 8)
    assert s.extra["chance"] == pytest.approx(0.5 * 7 / 8)
    assert s.extra["nearest first, equal-left"] == pytest.approx(2 / 4)
    assert s.extra["nearest first, equal-right"] == pytest.approx(3 / 4)
    assert list(METRICS["nearest_first_angle"](ms)) == ["equal"]
    # 6a: the captured arrangements only: 1, 1 | 0, 1 | 1 | 1, 0 -> 5 / 7
    pooled = METRICS["nearest_first_angle_captured"](ms)
    assert pooled.groups == [[1.0, 1.0], [0.0, 1.0], [1.0], [1.0, 0.0]]
    value, lo, hi = estimate(pooled.per_seed, None, pooled.groups, HOW)
    assert value == pytest.approx(5 / 7)
    assert pooled.extra["share of arrangements with a capture"] == pytest.approx(7 / 8)


def test_claim5_a_brain_that_always_turns_one_way_does_not_pass() -> None:
    # near target first on the right only (the trained brain's side bias in seeds 0-1): 0.5
    one_way = [
        {
            "seed": i,
            **seed_metrics_hue(
                {
                    "angle": [
                        _angle_entry("equal-left", ["far", "near"]),
                        _angle_entry("equal-right", ["near", "far"]),
                    ]
                }
            ),
        }
        for i in range(10)
    ]
    assert _judge("nearest_first_angle", one_way, 0.8, ">=") == (0.5, "fail")
    both = [
        {
            "seed": i,
            **seed_metrics_hue(
                {
                    "angle": [
                        _angle_entry("equal-left", ["near"]),
                        _angle_entry("equal-right", ["near"]),
                    ]
                }
            ),
        }
        for i in range(10)
    ]
    assert _judge("nearest_first_angle", both, 0.8, ">=") == (1.0, "pass")


def test_claim6a_fixed_inputs_pass_and_fail() -> None:
    def ms(groups: list[list[str]]) -> list[dict]:  # type: ignore[type-arg]
        return [
            {
                "seed": i,
                **seed_metrics_hue({"angle": [_angle_entry(f"s{k}", o) for k, o in enumerate(g)]}),
            }
            for i, g in enumerate(groups)
        ]

    at_chance = ms([[["near"], ["far"]]] * 10)  # every seed: one near-first, one far-first
    assert _judge("nearest_first_angle_captured", at_chance, 0.65, "<=") == (
        pytest.approx(0.5),
        "pass",
    )
    nearest = ms([[["near"], ["near"]]] * 10)
    assert _judge("nearest_first_angle_captured", nearest, 0.65, "<=") == (1.0, "fail")
    nothing = ms([[[], []]] * 10)  # a brain that captures nothing cannot be judged
    assert math.isnan(_judge("nearest_first_angle_captured", nothing, 0.65, "<=")[0])
    assert _judge("nearest_first_angle_captured", nothing, 0.65, "<=")[1] == "inconclusive"


def test_protocol_refuses_a_recolour_without_its_test_or_source() -> None:
    from colornav.reproduce.plan import PROTOCOL, ProtocolError, parse_protocol

    text = PROTOCOL.read_text()
    bad = text.replace(
        "      angle: {from: ../targets.yaml}\n  u-frozen:",
        "      angle: {from: ../targets.yaml}\n      nope: {from: ../nowhere.yaml}\n  u-frozen:",
    )
    assert bad != text
    with pytest.raises(ProtocolError) as err:
        parse_protocol(bad, str(PROTOCOL))
    msgs = [p.split(": ", 1)[1] for p in err.value.problems]
    assert "variants.main.recolour.nope.from: no scenario file ../nowhere.yaml" in msgs
    assert "variants.main.recolour.nope: no test 'nope' to recolour" in msgs
    assert all(p.startswith(f"{PROTOCOL}:") for p in err.value.problems)
