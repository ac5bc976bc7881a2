"""Conventions every layer shares, defined once below all of them (no colornav imports).

The brain and the world both speak these values, so they live here rather than in either:
the brain never imports the world, and the scenario schema never imports physics.
"""

NO_HUE = -1.0
"""The hue a sensor reports when it sees nothing: outside every valid hue [0, 1]."""

CONTACT_EPS = 1e-9
"""A blocked move stops this far (along the path) short of the exact first-touch distance, so the
disc never overlaps an object through rounding of the touching position."""

CONTACT_TOL = 1e-6
"""A disc whose centre lies within `radius + CONTACT_TOL` of an object's boundary touches it.
Well above CONTACT_EPS, so a robot stopped by a blocked move always registers the contact."""
