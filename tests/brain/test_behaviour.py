"""Behaviour under scripted stimuli: the three learned reactions, the reflex, frozen learning."""

from __future__ import annotations

import numpy as np
import pytest

from colornav.brain import Brain, BrainParams, preset_params
from colornav.brain.wiring import sensor_angles_deg

N = 67
ANGLES = sensor_angles_deg(N, 180.0)
BLUE, GREEN = 0.667, 0.333


def patch(side_deg: float, hue: float, dist: float = 0.05, half_width: float = 15.0):  # type: ignore[no-untyped-def]
    """An object filling the sensors within half_width of side_deg, nearest at its middle."""
    d = np.ones(N)
    h = np.full(N, -1.0)
    inside = np.abs(ANGLES - side_deg) <= half_width
    d[inside] = dist + 0.02 * np.abs(ANGLES[inside] - side_deg) / half_width
    h[inside] = hue
    contact = np.zeros(N)
    contact[int(np.argmin(np.abs(ANGLES - side_deg)))] = 1.0
    return d, h, contact


def probe(b: Brain, side_deg: float, hue: float) -> float:
    d, h, _ = patch(side_deg, hue)
    return b.step(d, h, np.zeros(N), 0, learn=False)


def teach(b: Brain, side_deg: float, hue: float, innate: int, contacts: int) -> list[float]:
    """`contacts` learning contacts, each followed by a probe; returns the probe turns."""
    d, h, c = patch(side_deg, hue)
    turns = []
    for _ in range(contacts):
        b.step(d, h, c, innate)
        turns.append(probe(b, side_deg, hue))
    return turns


VARIANTS = {
    "default": BrainParams(),
    "contact-credit": BrainParams(attract_credit="contact", colour_learning="contact"),
    "all-active-bump": BrainParams(repel_credit="all_active", teacher="bump", pi_map_rate=0.0),
}


@pytest.mark.parametrize("name", list(VARIANTS))
@pytest.mark.parametrize(("side", "innate", "sign"), [(45, -1, -1), (-45, -1, 1), (45, 1, 1)])
def test_contact_teaches_the_innate_direction(name: str, side: int, innate: int, sign: int) -> None:
    # Repulsive on the left -> turns right (-); on the right -> left (+); attractive left -> left.
    b = Brain(VARIANTS[name], N, 15.0, np.random.default_rng(3))
    assert probe(b, side, BLUE) == 0.0  # before any contact nothing reacts
    turns = teach(b, side, BLUE, innate, 12)
    acting = [t for t in turns if abs(t) > 1.0]
    assert acting, f"no reaction learned: {turns}"
    assert all(np.sign(t) == sign for t in acting), turns
    assert abs(turns[-1]) > 3.0


def test_literal_preset_learns_the_repulsive_direction_eventually() -> None:
    # The literal model (u(0) = 1, lopsided directions) reacts from the first contact, first to
    # the left-biased direction set, and turns right after a few more repulsive contacts.
    b = Brain(preset_params("literal"), N, 15.0, np.random.default_rng(3))
    turns = teach(b, 45, BLUE, -1, 12)
    assert turns[-1] < -1.0, turns


@pytest.mark.parametrize("name", list(VARIANTS))
def test_a_different_hue_does_not_trigger_the_learned_reaction(name: str) -> None:
    b = Brain(VARIANTS[name], N, 15.0, np.random.default_rng(5))
    teach(b, 45, BLUE, -1, 12)
    assert probe(b, 45, BLUE) < -3.0
    for other in (GREEN, 0.0, 0.95):
        assert abs(probe(b, 45, other)) < 0.5, other
        assert b.last.rr.max() == 0.0  # type: ignore[union-attr]
        # With phi_AR = 0.75 (D26) a hue never touched, seen as near as the taught contacts
        # (u near 1), may drive AR a little on proximity alone (u <= 1 plus an untaught CI
        # weight), never as a learned hue would (s up to 2); not enough to turn.
        p = VARIANTS[name]
        bound = max(p.alpha * (1.0 + p.assoc_init_max - p.phi_ar), 0.0)
        assert b.last.ar.max() <= bound  # type: ignore[union-attr]


@pytest.mark.parametrize(("hue_a", "hue_b"), [(BLUE, GREEN), (GREEN, BLUE), (0.05, 0.9)])
def test_discrimination_and_swapped_meanings(hue_a: float, hue_b: float) -> None:
    # hue_a repulsive and hue_b attractive, both met on the left: hue_a then turns right and
    # hue_b left. Swapping the meanings swaps the reactions: no hue is special.
    for rep_hue, att_hue in ((hue_a, hue_b), (hue_b, hue_a)):
        b = Brain(BrainParams(), N, 15.0, np.random.default_rng(11))
        for _ in range(3):
            teach(b, 45, rep_hue, -1, 4)
            teach(b, 45, att_hue, +1, 4)
        assert probe(b, 45, rep_hue) < -3.0
        assert probe(b, 45, att_hue) > 3.0


def test_reflex_replaces_the_learned_turn_and_is_recorded() -> None:
    b = Brain(BrainParams(), N, 15.0, np.random.default_rng(0))
    d, h, c = patch(45, BLUE)
    assert b.step(d, h, c, -1) == -15.0  # repulsive on the left: full turn right
    t = b.last
    assert t is not None and t.reflex and t.turn == -15.0 and t.contact_column == 18
    assert t.learning_columns.size >= 1 and 18 in t.learning_columns.tolist()
    d, h, c = patch(-30, GREEN)
    assert b.step(d, h, c, +1) == -15.0  # attractive at -30 degrees: towards it, clipped
    d, h, c = patch(6, GREEN)
    assert b.step(d, h, c, +1) == pytest.approx(180 * 35 / 66 - 90)  # sensor 35: in range
    # Learning off: the reflex still acts (it is innate), nothing is learned.
    assert b.step(*patch(-45, BLUE), -1, learn=False) == 15.0


def test_repulsive_hysteresis_keeps_the_first_direction() -> None:
    left, right = patch(45, BLUE), patch(-45, BLUE)
    free = (np.ones(N), np.full(N, -1.0), np.zeros(N))
    b = Brain(BrainParams(reflex_hold=1), N, 15.0, np.random.default_rng(0))
    assert b.step(*left, -1) == -15.0
    assert b.step(*right, -1) == -15.0  # back-to-back: keeps turning right
    b.step(*free, 0)
    assert b.step(*right, -1) == 15.0  # after a free step: away from the new contact
    b = Brain(BrainParams(reflex_hold=0), N, 15.0, np.random.default_rng(0))
    assert b.step(*left, -1) == -15.0
    assert b.step(*right, -1) == 15.0  # no hysteresis: flips at once


def test_head_on_contact_turns_towards_the_clearer_side() -> None:
    b = Brain(BrainParams(), N, 15.0, np.random.default_rng(0))
    d, h, c = patch(0, BLUE)
    d[ANGLES > 10] = 0.2  # something close on the left
    assert b.step(d, h, c, -1) == -15.0


def test_learning_off_freezes_everything_but_activity() -> None:
    b = Brain(BrainParams(), N, 15.0, np.random.default_rng(0))
    teach(b, 45, BLUE, -1, 3)
    before = b.state_dict()
    for side in (45, -45, 0):
        b.step(*patch(side, BLUE), -1, learn=False)
        b.step(*patch(side, GREEN)[:2], np.zeros(N), 0, learn=False)
    after = b.state_dict()
    for key in ("pi_w", "pi_u", "ci_w", "ci_m", "ar_w", "rr_w", "act_w"):
        assert np.array_equal(before[key], after[key]), key
    assert not np.array_equal(before["pi_e"], after["pi_e"])  # eq. (3) is reasoning


def test_bad_inputs_are_refused() -> None:
    b = Brain(BrainParams(), N, 15.0, np.random.default_rng(0))
    d, h, c = patch(45, BLUE)
    with pytest.raises(ValueError, match="shape"):
        b.step(d[:-1], h, c, 0)
    with pytest.raises(ValueError, match="innate"):
        b.step(d, h, c, 2)
    with pytest.raises(ValueError, match="no contact sensor"):
        b.step(d, h, np.zeros(N), -1)
    with pytest.raises(ValueError, match="window"):
        Brain(BrainParams(window=5), 3, 15.0, np.random.default_rng(0))
    with pytest.raises(ValueError, match="max_turn"):
        Brain(BrainParams(), N, 0.0, np.random.default_rng(0))
