"""The paper's modular navigation network (section III): PI, CI, AR, RR, actuator, innate."""

from colornav.brain.network import Brain, StepTrace
from colornav.brain.params import PRESETS, BrainParams, preset_params, switch_preset
from colornav.brain.state import config_hash

__all__ = [
    "PRESETS",
    "Brain",
    "BrainParams",
    "StepTrace",
    "config_hash",
    "preset_params",
    "switch_preset",
]
