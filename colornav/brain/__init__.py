"""The paper's modular navigation network (section III): PI, CI, AR, RR, actuator, innate."""

from colornav.brain.params import BrainParams

__all__ = ["BrainParams"]
