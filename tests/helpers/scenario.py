"""Shared text and helpers of the scenario tests: a valid base scenario with known line numbers."""

from __future__ import annotations

import pytest

from colornav.scenario import Scenario, ScenarioError, parse_scenario

# Line numbers (1-based) matter: the tests assert them.
BASE = """\
name: t
classes:
  wall: {hue: 0.667, behaviour: repulsive}
  food: {hue: 0.333, behaviour: attractive}
curriculum:
  - name: s1
    iterations: 100
    start: {x: 2, y: 2, heading: 90}
    world:
      size: [40, 30]
      walls: wall
      objects:
        - {id: c1, class: wall, polygon: [[10, 0], [12, 0], [12, 20], [10, 20]]}
        - {id: t1, class: food, circle: {center: [30, 20], radius: 1.0}}
        - {id: b1, class: wall, rect: {min: [5, 5], max: [8, 9]}}
"""


def edit(old: str, new: str, text: str = BASE) -> str:
    """`text` with the one occurrence of `old` replaced by `new` (fails if not exactly one)."""
    assert text.count(old) == 1, f"{old!r} occurs {text.count(old)} times"
    return text.replace(old, new)


def parse(text: str) -> Scenario:
    return parse_scenario(text, source="x.yaml")


def problems(text: str) -> list[str]:
    with pytest.raises(ScenarioError) as info:
        parse(text)
    assert info.value.problems, "a ScenarioError must carry problems"
    assert str(info.value) == "\n".join(info.value.problems)
    return info.value.problems


def one_problem(text: str) -> str:
    found = problems(text)
    assert len(found) == 1, found
    return found[0]
