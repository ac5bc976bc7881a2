"""BrainParams: presets, validation, the scenario's `brain:` block, the configuration hash."""

from __future__ import annotations

import numpy as np
import pytest
from pydantic import ValidationError

from colornav.brain import PRESETS, Brain, BrainParams, config_hash, preset_params, switch_preset
from tests.helpers import ROOT


def test_literal_preset_is_the_paper() -> None:
    p = preset_params("literal")
    # Section IV values.
    assert (p.columns, p.neurons, p.e_max, p.gain, p.loss) == (25, 12, 2.0, 0.028, 0.013)
    assert (p.e0, p.u0, p.m0, p.alpha, p.phi_ar, p.phi_rr) == (0.06, 1.0, 50.0, 1.3, 1.1, 1.1)
    assert (p.eta, p.assoc_init_max, p.actuator_init_max, p.tanh_slope) == (0.4, 0.07, 0.07, 2.5)
    # Most literal reading of the open choices.
    assert p.directions == "paper" and p.pi_map_rate == 0.0 and p.reflex_hold == 0
    assert p.colour_learning == "contact" and p.repel_credit == p.attract_credit == "all_active"
    assert p.ci_reasoning == "argmin" and p.ci_silent == "never"


def test_default_preset_is_the_field_defaults() -> None:
    assert BrainParams() == preset_params("default") == BrainParams(preset="default")
    assert BrainParams().u0 == 0.0 and BrainParams().directions == "even"
    # The preset table only names real fields.
    for changes in PRESETS.values():
        assert set(changes) <= set(BrainParams.model_fields)


def test_explicit_fields_override_the_preset() -> None:
    p = BrainParams.model_validate({"preset": "literal", "eta": 0.2, "u0": 0.0})
    assert p.preset == "literal" and p.eta == 0.2 and p.u0 == 0.0 and p.directions == "paper"
    assert preset_params("literal", eta=0.2) == BrainParams(preset="literal", eta=0.2)


@pytest.mark.parametrize(
    "bad",
    [
        {"preset": "paper"},
        {"columns": 0},
        {"eta": 0.0},
        {"eta": 1.5},
        {"u0": 1.2},
        {"actuator_init_max": 1.0},
        {"directions": "uneven"},
        {"teacher": "hot"},
        {"unknown_field": 1},
        {"reflex_hold": -1},
        {"e0": 2.5},
    ],
)
def test_invalid_values_are_refused(bad: dict[str, object]) -> None:
    with pytest.raises(ValidationError):
        BrainParams.model_validate(bad)
    with pytest.raises((ValidationError, ValueError)):
        preset_params(
            str(bad.get("preset", "default")), **{k: v for k, v in bad.items() if k != "preset"}
        )


def test_scenario_brain_block_accepts_a_preset() -> None:
    scenario = pytest.importorskip("colornav.scenario")
    text = """
name: t
classes:
  wall: {hue: 0.667, behaviour: repulsive}
brain: {preset: literal, eta: 0.3}
curriculum:
  - name: s
    iterations: 10
    start: {x: 2, y: 2, heading: 0}
    world: {size: [10, 10], walls: wall, objects: []}
"""
    s = scenario.parse_scenario(text, "t.yaml")
    assert s.brain == preset_params("literal", eta=0.3)


def test_config_hash_covers_params_and_geometry() -> None:
    rng = np.random.default_rng(0)
    b = Brain(BrainParams(), 67, 15.0, rng)
    h = b.config_hash()
    assert len(h) == 64 and h == config_hash(BrainParams(), 67, 15.0, 180.0)
    assert h == Brain(BrainParams(), 67, 15.0, np.random.default_rng(9)).config_hash()
    others = {
        config_hash(BrainParams(eta=0.3), 67, 15.0),
        config_hash(preset_params("literal"), 67, 15.0),
        config_hash(BrainParams(), 65, 15.0),
        config_hash(BrainParams(), 67, 10.0),
        config_hash(BrainParams(), 67, 15.0, 120.0),
    }
    assert h not in others and len(others) == 5


def test_switch_preset_keeps_only_explicit_changes() -> None:
    # A dumped block lists every field; re-validating it with another preset name would keep
    # the old preset's values. switch_preset keeps only what differs from the old preset.
    p = BrainParams(eta=0.2)
    dumped = BrainParams.model_validate({**p.model_dump(), "preset": "literal"})
    assert dumped.u0 == 0.0  # the pitfall
    lit = switch_preset(p, "literal")
    assert lit == preset_params("literal", eta=0.2)
    assert switch_preset(lit, "default") == BrainParams(eta=0.2)
    with pytest.raises(ValueError, match="unknown brain preset"):
        switch_preset(p, "nope")


def test_every_field_is_documented_in_model_md() -> None:

    doc = (ROOT / "docs" / "model.md").read_text(encoding="utf-8")
    missing = [k for k in BrainParams.model_fields if f"| `{k}` |" not in doc]
    assert not missing, f"docs/model.md parameter table lacks {missing}"
