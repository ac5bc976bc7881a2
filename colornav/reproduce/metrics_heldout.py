"""Per-seed numbers of the held-out claims (issue 15, item 5).

The held-out worlds are named only by the protocol (scenarios/reproduce/protocol.yaml, and the
README of its held-out folder); no code names them, so that nothing can default to them. A brain
is tested there with learning off, beside its untrained control, on the worlds' target stages
(the test role `heldout`): the brain trained on the shipped curriculum on their geometry with the
shipped hue meanings, a brain that learnt one held-out world from scratch on that world with its
own hues. The quantities are those of claims 2 and 3b, so the held-out claims reuse their
thresholds:

- `heldout_collision_ratio`: (collisions trained + 1) / (collisions control + 1), summed over
  the role's stages (claim 2's `transfer_ratio`);
- `heldout_capture_ratio`: captures per iteration with a target left, trained over control,
  with one pseudo-capture on each side (claim 3b's `capture_ratio`, `claims._available`).
"""

from __future__ import annotations

from typing import Any

from colornav.reproduce.claims import _available, _rate, _sum, ratio

HELDOUT = "heldout"  # the test role of the held-out worlds


def heldout_seed_metrics(record: dict[str, Any]) -> dict[str, Any]:
    """The held-out numbers of one `run_protocol` record ({} without a `heldout` test)."""
    t = record["tests"].get(HELDOUT)
    if not t:
        return {}
    it = _sum(t, "trained", "iterations")
    rt, rc = _sum(t, "trained", "collisions"), _sum(t, "control", "collisions")
    ct, cc = _sum(t, "trained", "captures"), _sum(t, "control", "captures")
    at, ac = _available(t, "trained"), _available(t, "control")
    return {
        "heldout_trained_collisions_per_1000": _rate(rt, it),
        "heldout_control_collisions_per_1000": _rate(rc, it),
        "heldout_collision_ratio": ratio(rt, rc),
        "heldout_trained_captures_per_1000": _rate(ct, it),
        "heldout_control_captures_per_1000": _rate(cc, it),
        "heldout_capture_count_ratio": ratio(ct, cc),
        "heldout_capture_ratio": ((ct + 1.0) / at) / ((cc + 1.0) / ac),
    }
