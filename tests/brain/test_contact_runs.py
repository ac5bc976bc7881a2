"""contact_run_lessons (D30): a run of consecutive repulsive contacts teaches only its first N."""

from __future__ import annotations

import numpy as np
import pytest

from colornav.brain import Brain, BrainParams
from colornav.brain.wiring import sensor_angles_deg

N = 67
ANGLES = sensor_angles_deg(N, 180.0)
WALL = 0.667


def pressed(sensor: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """A wall filling the view at distance 0.05, touched at `sensor`."""
    contact = np.zeros(N)
    contact[sensor] = 1.0
    return np.full(N, 0.05), np.full(N, WALL), contact


def snapshot(b: Brain) -> list[np.ndarray]:
    return [b.pi_u, b.pi_weights, b.ci_weights, b.rr_weights, b.actuator_weights]


def changed(before: list[np.ndarray], b: Brain) -> bool:
    return any(not np.array_equal(x, y) for x, y in zip(before, snapshot(b), strict=True))


def run_of_contacts(b: Brain, sensors: list[int]) -> list[bool]:
    """Consecutive repulsive contacts (the robot turning on the spot); which of them learned."""
    learned = []
    for s in sensors:
        before = snapshot(b)
        b.step(*pressed(s), -1)
        learned.append(changed(before, b))
    return learned


SWEEP = [33, 28, 22, 17, 11, 6, 0]  # the contact point sweeps right as the robot turns left


@pytest.mark.parametrize("lessons", [1, 2, 5])
def test_only_the_first_contacts_of_a_run_learn(lessons: int) -> None:
    b = Brain(BrainParams(contact_run_lessons=lessons), N, 15.0, np.random.default_rng(0))
    assert run_of_contacts(b, SWEEP) == [k < lessons for k in range(len(SWEEP))]
    # the reflex still acts on every contact of the run
    assert b.last is not None and b.last.reflex and b.last.turn != 0.0
    # one iteration without contact ends the run: the next contact learns again
    b.step(np.ones(N), np.full(N, -1.0), np.zeros(N), 0)
    assert run_of_contacts(b, [40])[0]


def test_default_caps_a_run_at_a_quarter_turn_of_the_reflex() -> None:
    assert BrainParams().contact_run_lessons == 6  # 90 degrees / max_turn 15 (D30)
    b = Brain(BrainParams(), N, 15.0, np.random.default_rng(0))
    assert run_of_contacts(b, SWEEP) == [k < 6 for k in range(len(SWEEP))]


def test_zero_learns_at_every_contact_of_a_run() -> None:
    unlimited = Brain(BrainParams(contact_run_lessons=0), N, 15.0, np.random.default_rng(0))
    assert all(run_of_contacts(unlimited, SWEEP))
    assert BrainParams(preset="literal").contact_run_lessons == 0


def test_run_length_is_checkpointed() -> None:
    p = BrainParams(contact_run_lessons=3)
    a = Brain(p, N, 15.0, np.random.default_rng(1))
    run_of_contacts(a, SWEEP[:2])
    state = a.state_dict()
    assert int(state["run_length"]) == 2
    b = Brain(p, N, 15.0, np.random.default_rng(2))
    b.load_state_dict(state)
    # the third contact of the run still learns in both, the fourth in neither
    assert run_of_contacts(a, SWEEP[2:4]) == run_of_contacts(b, SWEEP[2:4]) == [True, False]
    for k, v in a.state_dict().items():
        assert np.array_equal(v, b.state_dict()[k]), k
    plain = Brain(BrainParams(contact_run_lessons=0), N, 15.0, np.random.default_rng(0))
    assert "run_length" not in plain.state_dict()
