"""Per-seed numbers of the held-out claims (issue 15, item 5).

The held-out worlds are named only by the protocol (scenarios/reproduce/protocol.yaml, and the
README of its held-out folder); no code names them, so that nothing can default to them. A brain
is tested there with learning off, beside its untrained control, on the worlds' target stages
(the test role `heldout`): the brain trained on the shipped curriculum on their geometry with the
shipped hue meanings, a brain that learnt one held-out world from scratch on that world with its
own hues. The quantities are those of claims 2 and 3b, so the held-out claims reuse their
thresholds:

- `heldout_collision_ratio`: (collisions trained + 1) / (collisions control + 1), summed over
  the role's stages (claim 2's `transfer_ratio`): shown, no longer a claim's metric (a null
  passed it: the untrained control drives straight into walls, so anything that turns beats it);
- `heldout_collision_vs_walk`: (collisions trained + 1) / (collisions random walk + 1), summed
  over the role's stages, where the random walk is that of the same seed in the same worlds
  (`WALK`, run by `colornav.reproduce.protocol` in every `WALK_ROLES` test; docs/model.md D44):
  a reference that lacks avoidance without driving straight, so turning alone cannot halve it;
- `heldout_capture_ratio`: captures per iteration with a target left, trained over control,
  with one pseudo-capture on each side (claim 3b's old `capture_ratio`, `claims._available`:
  shown, no longer a claim's metric: a null passed it);
- `heldout_seek_speed`: claim 3b's metric (`metrics_motion.seek_speed`): the control's
  restricted mean time from a target's first sight to its capture over the trained brain's.
"""

from __future__ import annotations

from typing import Any

from colornav.reproduce.claims import _available, _rate, _sum, ratio
from colornav.reproduce.metrics_motion import restricted_mean, seek_speed, sight_pool

HELDOUT = "heldout"  # the test role of the held-out worlds
WALK = "random"  # a test entry's row of the seed's random walk, beside "trained" and "control"
WALK_ROLES = frozenset({HELDOUT})
"""Test roles whose every stage also runs the random walk of the seed (`WALK`): the reference of
the held-out avoidance claims (docs/model.md D44). Only these: elsewhere nothing reads it."""


def heldout_seed_metrics(record: dict[str, Any]) -> dict[str, Any]:
    """The held-out numbers of one `run_protocol` record ({} without a `heldout` test)."""
    t = record["tests"].get(HELDOUT)
    if not t:
        return {}
    it = _sum(t, "trained", "iterations")
    rt, rc = _sum(t, "trained", "collisions"), _sum(t, "control", "collisions")
    ct, cc = _sum(t, "trained", "captures"), _sum(t, "control", "captures")
    at, ac = _available(t, "trained"), _available(t, "control")
    out: dict[str, Any] = {}
    if all(WALK in e for e in t):  # records written before D44 have no random walk
        rw = _sum(t, WALK, "collisions")
        out["heldout_walk_collisions_per_1000"] = _rate(rw, _sum(t, WALK, "iterations"))
        out["heldout_collision_vs_walk"] = ratio(rt, rw)
    if all("sight_durations" in e["trained"] for e in t):
        horizon = float(t[0]["trained"]["seek_horizon"])
        tr, co = sight_pool(t, "trained"), sight_pool(t, "control")
        out["heldout_seek_rmst_trained"] = restricted_mean(*tr, horizon)
        out["heldout_seek_rmst_control"] = restricted_mean(*co, horizon)
        out["heldout_seek_speed"] = seek_speed(tr, co, horizon)
    return out | {
        "heldout_trained_collisions_per_1000": _rate(rt, it),
        "heldout_control_collisions_per_1000": _rate(rc, it),
        "heldout_collision_ratio": ratio(rt, rc),
        "heldout_trained_captures_per_1000": _rate(ct, it),
        "heldout_control_captures_per_1000": _rate(cc, it),
        "heldout_capture_count_ratio": ratio(ct, cc),
        "heldout_capture_ratio": ((ct + 1.0) / at) / ((cc + 1.0) / ac),
    }
