"""What a valid scenario may still get wrong: warnings, not errors (the run is allowed).

`scenario_warnings(s)` lists, one line each, pairs of classes with opposite behaviours whose
hues the brain cannot tell apart: their difference is below `brain.hue_match_tol`. The brain
compares hues as plain numbers (the distance |h1 - h2| of eqs. (2), (4) and (11), not around
the colour circle; docs/scenarios.md), so such a pair is one colour to it, to be both sought
and avoided.
"""

from __future__ import annotations

from itertools import combinations

from colornav.scenario.schema import Scenario


def scenario_warnings(s: Scenario) -> list[str]:
    """One line per problem that does not stop a run (see the module)."""
    tol = float(s.brain.hue_match_tol)
    out = []
    for (a, ca), (b, cb) in combinations(s.classes.items(), 2):
        if ca.behaviour != cb.behaviour and abs(float(ca.hue) - float(cb.hue)) <= tol:
            out.append(
                f"classes.{a}, classes.{b}: hues {float(ca.hue):g} and {float(cb.hue):g} are "
                f"within brain.hue_match_tol ({tol:g}) but one is {ca.behaviour} and the other "
                f"{cb.behaviour}: the brain cannot tell them apart"
            )
    return out
