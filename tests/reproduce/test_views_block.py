"""`hueworld.first_in_view` (blocks of poses) finds the index of the whole-pass `in_view` call."""

from __future__ import annotations

import numpy as np

from colornav.reproduce.hueworld import VIEW_BLOCK, first_in_view, in_view
from colornav.scenario import parse_scenario
from colornav.world.arena import World
from tests.reproduce.test_hue import _VIEW


def _whole(w: World, poses: np.ndarray, k: int, alive: np.ndarray) -> int:
    hit = np.flatnonzero(in_view(w, poses, k, alive))
    return int(hit[0]) if len(hit) else -1


def test_first_in_view_is_the_first_hit_of_the_whole_pass() -> None:
    s = parse_scenario(_VIEW, "view.yaml")
    w = World(s.curriculum[0], s.classes, s.robot)
    rng = np.random.default_rng(0)
    n = 3 * VIEW_BLOCK + 17
    wants = []
    for trial in range(40):
        # a walk far from the discs that comes near them late (or never): first sights on both
        # sides of the block boundaries, and -1
        poses = np.column_stack(
            [rng.uniform(-60, -20, n), rng.uniform(-60, -20, n), rng.uniform(-180, 180, n)]
        )
        late = int(rng.integers(0, n + 200))
        poses[late:, :2] = rng.uniform(14, 26, (max(n - late, 0), 2))
        alive = np.ones(n, dtype=bool)
        if trial % 3 == 0:
            alive[int(rng.integers(0, n)) :] = False  # captured: invisible after
        for k in range(len(w.objects)):
            want = _whole(w, poses, k, alive)
            assert first_in_view(w, poses, k, alive) == want
            wants.append(want)
    assert min(wants) == -1 and max(wants) >= VIEW_BLOCK and 0 in {w // VIEW_BLOCK for w in wants}
    assert first_in_view(w, np.empty((0, 3)), 0, np.ones(0, dtype=bool)) == -1
