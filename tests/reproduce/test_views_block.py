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


def test_motion_sight_is_the_whole_pass_test_block_by_block() -> None:
    """`metrics_motion.in_view` measures distances only where the bearing is in the field of
    view, `first_in_view` a block at a time: both give the whole-pass booleans of the
    definition (distance of the rim within range, bearing within the field of view)."""
    import shapely

    from colornav.reproduce import metrics_motion as mm
    from colornav.scenario import load_scenario
    from tests.helpers import SCENARIOS

    sc = load_scenario(SCENARIOS / "targets.yaml")
    w = World(sc.curriculum[0], sc.classes, sc.robot)
    body = mm.body_of(w)
    width, height = w.size
    rng = np.random.default_rng(1)
    n = 2 * mm.VIEW_BLOCK + 31
    targets = [w.objects.geoms[k] for k in range(len(w.objects)) if w.objects.behaviours[k] > 0]
    firsts = []
    for _ in range(6):
        poses = np.column_stack(
            [rng.uniform(0, width, n), rng.uniform(0, height, n), rng.uniform(-180, 180, n)]
        )
        for geom in targets:
            c = geom.centroid
            surface = shapely.distance(geom, shapely.points(poses[:, 0], poses[:, 1]))
            b = np.degrees(np.arctan2(c.y - poses[:, 1], c.x - poses[:, 0])) - poses[:, 2]
            bearing = (b + 180.0) % 360.0 - 180.0
            want = (surface - body.radius <= body.sensor_range) & (
                np.abs(bearing) <= body.fov / 2.0
            )
            assert mm.in_view(poses, geom, body).tolist() == want.tolist()
            hit = np.flatnonzero(want)
            first = int(hit[0]) if hit.size else -1
            assert mm.first_in_view(poses, geom, body) == first
            late = poses[mm.VIEW_BLOCK + 5 :]
            hit = np.flatnonzero(want[mm.VIEW_BLOCK + 5 :])
            assert mm.first_in_view(late, geom, body) == (int(hit[0]) if hit.size else -1)
            firsts.append(first)
    assert targets and min(firsts) >= 0  # a target seen in every walk (the blocks are tried)
    assert mm.first_in_view(np.empty((0, 3)), targets[0], body) == -1
