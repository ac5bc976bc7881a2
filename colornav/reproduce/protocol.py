"""One seed of `colornav reproduce`: train a brain through a curriculum, test it and its control.

A job (`run_protocol`) does, for one variant (brain configuration) and one seed:

1. builds the brain exactly as `colornav train` would for that seed, and keeps a copy of it
   before any learning: the **control** (the same random initial weights, run with learning off,
   so only the innate reflexes act);
2. runs every pass of every stage of the training scenarios in order with learning on (the
   paper's online learning), recording per pass the counts of `colornav.run.state.Tally`, the free
   area, and for every capture whether it was *reactive*
   (`colornav.reproduce.claims.reactive_capture`);
3. evaluates the trained brain and the control with learning off on each test scenario (one pass
   per stage: with learning off a pass is deterministic, repeats add nothing); the `lifelong`
   test instead walks its world for a long time with a fresh brain learning on, beside the
   references of `colornav.reproduce.lifelong`.

Everything a claim needs is returned as plain JSON data; trajectories of the passes the report
draws are written as `.npz` (float32, no pickles) into the job's folder.
"""

from __future__ import annotations

import copy
import math
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np
from shapely import contains_xy
from shapely.geometry import Point, Polygon, box

from colornav.brain import Brain
from colornav.brain.params import preset_params
from colornav.reproduce.claims import reactive_capture
from colornav.reproduce.controls import ControlStore, control_key, walk_key
from colornav.reproduce.counterfactual import Start, sought_caused
from colornav.reproduce.hueworld import views
from colornav.reproduce.lifelong import LIFELONG, run_lifelong
from colornav.reproduce.metrics_heldout import WALK, WALK_ROLES
from colornav.reproduce.metrics_motion import motion_row
from colornav.reproduce.null_agents import NullAgent, make_null_agent
from colornav.run import rundir
from colornav.run.driver import Driver, Trace
from colornav.run.state import Tally
from colornav.run.training import seed_streams
from colornav.scenario import Scenario, StageSpec
from colornav.store import npz
from colornav.world.arena import World

TRAJ = "traj"


def free_cells(world: World) -> int:
    """Cells (one robot diameter wide) whose centre the robot's centre can occupy at rest."""
    r = world.radius
    w, h = world.size
    free = box(r, r, w - r, h - r)
    for geom in world.objects.geoms:
        if isinstance(geom, Polygon):
            free = free.difference(geom.buffer(r))
    size = 2.0 * r
    xs = (np.arange(math.ceil(w / size)) + 0.5) * size
    ys = (np.arange(math.ceil(h / size)) + 0.5) * size
    gx, gy = np.meshgrid(xs, ys)
    return int(np.count_nonzero(contains_xy(free, gx.ravel(), gy.ravel())))


def run_pass(
    brain: Brain | NullAgent, world: World, iterations: int, learn: bool
) -> dict[str, Any]:
    """One pass from the stage's start: the paper's loop, with everything the claims need.

    The iterations run through `colornav.run.driver` (quiet ones in compiled spans when the
    brain and the world have the compiled path; the same bits either way,
    tests/run/test_fastloop.py), the whole pass into one trace: the reactive-capture test looks
    back along it. A null agent (`colornav.reproduce.null_agents`: random walk, avoider) drives
    the same loop step by step (`agent_trace`); it has no AR, so its captures are judged
    reactive by the turning test alone.
    """
    world.reset()
    # claim 3a's counterfactual replays start from the pass's own start (issue 15, 3a): a
    # training pass in a world with targets keeps a copy of its driver as it begins
    replays = learn and bool(world.objects.attractive.any())
    start = Start(copy.deepcopy(brain), learn, None) if replays else None
    if isinstance(brain, Brain):
        bits = np.left_shift(np.int64(1), np.arange(brain.params.columns, dtype=np.int64))
        tr = Driver(brain, world, learn, iterations, bits).run(iterations)
        ar: tuple[np.ndarray, np.ndarray] | None = (tr.attract, brain.column_angles)
    else:
        tr, ar = agent_trace(brain, world, iterations), None
    poses, turns, moved, contact = tr.poses, tr.turns, tr.moved, tr.behaviour
    collisions = [t for t, step in tr.contacts if step.collision]
    captures = [(t, int(step.captured)) for t, step in tr.contacts if step.captured >= 0]
    tally = Tally()
    tally.add_steps(
        contact,
        len(collisions),
        len(captures),
        moved,
        poses[1:, 0],
        poses[1:, 1],
        2.0 * world.radius,
    )
    objs = world.objects
    reactive = [
        reactive_capture(
            poses,
            turns,
            contact,
            t,
            objs.geoms[k],
            world.radius,
            world.range,
            ar,
        )
        for t, k in captures
    ]
    row = tally.row()
    row.update(
        capture_order=[objs.ids[k] for _, k in captures],
        capture_iterations=[t for t, _ in captures],
        reactive=reactive,
        free_cells=free_cells(world),
    )
    # issue 15, motion: circling, travel, time from sight to capture, sought captures
    row.update(motion_row(poses, contact, captures, world))
    if start is not None:  # issue 15, 3a (docs/model.md D43): was a sought capture caused?
        row["sought_caused"] = sought_caused(start, world, poses, contact, captures, row["sought"])
    if not learn:  # test passes: per object, first seen and first touched (claim 4, issue 15)
        touches = [(t, s.captured if s.captured >= 0 else s.contact_obj) for t, s in tr.contacts]
        row["views"] = views(world, poses[: tr.n + 1], [(t, k) for t, k in touches if k >= 0])
    traj = {
        "x": poses[:, 0].astype(np.float32),
        "y": poses[:, 1].astype(np.float32),
        "heading": poses[:, 2].astype(np.float32),
        "collision_iterations": np.asarray(collisions, dtype=np.int64),
        "capture_iterations": np.asarray([t for t, _ in captures], dtype=np.int64),
        "capture_ids": np.asarray([objs.ids[k] for _, k in captures], dtype=np.str_),
    }
    return {"row": row, "traj": traj}


def agent_trace(agent: NullAgent, world: World, iterations: int) -> Trace:
    """A pass of `agent` in `world` (already reset), recorded as `Driver.run` records a brain's:
    sense -> turn -> world.step, the next iteration's innate signal the step's behaviour.
    An agent with its own `trace` (the random walk: compiled spans, the same bits) runs that."""
    fast = getattr(agent, "trace", None)
    if fast is not None:
        trace: Trace = fast(world, iterations)
        return trace
    tr = Trace.empty(iterations)
    tr.poses[0] = world.pose
    innate = 0
    for i in range(iterations):
        turn = agent.turn(world.sense() if agent.senses else None, innate)
        step = world.step(turn)
        tr.poses[i + 1] = world.pose
        tr.turns[i], tr.moved[i] = turn, step.moved
        innate = int(step.behaviour)
        tr.behaviour[i] = innate
        if step.contact_obj >= 0 or step.captured >= 0:
            tr.contacts.append((i, step))
            tr.collisions += int(step.collision)
            tr.captures += int(step.captured >= 0)
    tr.n = iterations
    return tr


def nearest_target(world: World) -> str | None:
    """Id of the attractive object closest to the start position (None without targets)."""
    x, y, _ = world.pose
    best, best_d = None, math.inf
    for k, geom in enumerate(world.objects.geoms):
        if world.objects.behaviours[k] > 0:
            d = geom.distance(Point(x, y))
            if d < best_d:
                best, best_d = world.objects.ids[k], d
    return best


def make_brain(scenario: Scenario, brain: dict[str, Any], seed: int) -> Brain:
    """The brain `colornav train` builds for `seed`, with the variant's brain block."""

    block = dict(brain)
    params = preset_params(str(block.pop("preset", "default")), **block)
    robot = scenario.robot
    rng = seed_streams(seed)[0]
    return Brain(params, robot.sensors.count, robot.max_turn, rng, fov=robot.sensors.fov)


def run_protocol(
    spec: dict[str, Any],
    seed: int,
    out_dir: Path,
    keep: Callable[[str, str, int, int], bool],
    controls: ControlStore | None = None,
) -> dict[str, Any]:
    """Train and test one brain; `spec` = {"brain", "train": [Scenario], "tests": {role: Scenario}}
    and optionally "agent" (`random` / `avoider`: that null agent drives instead of the brain;
    the control is still the untrained brain of the seed, built from "brain").

    `keep(phase, stage, pass_no, n_passes)` says which passes' trajectories to write under
    `out_dir/traj/` (phase: "train" or "<role>-trained" / "<role>-control"). `controls`: the
    control passes other jobs of the same seed already ran (`colornav.reproduce.controls`).
    """
    train: list[Scenario] = spec["train"]
    brain: Brain | NullAgent = make_brain(train[0], spec["brain"], seed)
    control = copy.deepcopy(brain)  # the untrained brain; it never learns
    agent = spec.get("agent", "brain")
    if agent != "brain":  # a null agent drives in the brain's place; the control stays a brain
        brain = make_null_agent(agent, train[0].robot, seed)
    (out_dir / TRAJ).mkdir(parents=True, exist_ok=True)

    def save(name: str, traj: dict[str, np.ndarray]) -> None:
        # not fsynced one by one: the job's folder is synced as a whole before it is marked
        # complete (`colornav.reproduce.study.run_reproduce_job`)
        path = out_dir / TRAJ / f"{rundir.safe_name(name)}.npz"
        npz.save_npz_reproducible(path, traj, durable=False)

    passes: list[dict[str, Any]] = []
    total = sum(st.repeat for sc in train for st in sc.curriculum)
    index = 0
    for sc in train:
        for st in sc.curriculum:
            world = World(st, sc.classes, sc.robot)
            for p in range(1, st.repeat + 1):
                index += 1
                res = run_pass(brain, world, st.iterations, learn=True)
                passes.append({"scenario": sc.name, "stage": st.name, "pass": p, **res["row"]})
                if keep("train", st.name, index, total):
                    save(f"train_{sc.name}_{st.name}_p{p}", res["traj"])

    tests: dict[str, Any] = {}
    for role, sc in spec["tests"].items():
        if role == LIFELONG:
            if not isinstance(brain, Brain) or not isinstance(control, Brain):
                raise ValueError("the lifelong test needs a brain, not a null agent")
            life = spec["lifelong"]
            tests[role] = [run_lifelong(sc, control, brain, seed, life["iterations"], life["bins"])]
            continue
        entries = []
        for st in sc.curriculum:
            # one world for the stage's passes: each pass resets it to the stage as written
            # (a fresh World is the same bits, built in shapely again: 4 builds a stage before)
            world = World(st, sc.classes, sc.robot)
            entry: dict[str, Any] = {"stage": st.name, **_targets_of(world)}
            for who, b in (("trained", brain), ("control", control)):
                saved = keep(f"{role}-{who}", st.name, 1, 1)
                shared = None
                if who == "control" and controls is not None and isinstance(b, Brain):
                    shared = controls, control_key(b, train[0].robot, sc, st)
                entry[who], traj = _test_pass(b, sc, st, shared, read=not saved, world=world)
                if traj is not None and saved:
                    save(f"{role}_{who}_{st.name}", traj)
            if role in WALK_ROLES:  # the held-out avoidance claims' reference (D44)
                entry[WALK] = _shared_walk(st, sc, seed, world, controls)
            entries.append(entry)
        tests[role] = entries
    return {"train": passes, "tests": tests}


def run_walk(
    stage: StageSpec, scenario: Scenario, seed: int, world: World | None = None
) -> dict[str, Any]:
    """The counts of a pass of the seed's random walk in `stage`: a fresh walk each stage (its
    turns `SeedSequence([seed, RANDOM_STREAM])` from the first), so it depends on the seed and
    the world only, not on the variant, its training or the stages before it.

    Only the counts a reference needs (those of `run_pass`'s row, tests/reproduce/
    test_heldavoid.py): the views, motion and reactive tests of a full row cost 4x the walk.
    `world`: the stage's world already built (reset here), else built."""
    walk = make_null_agent("random", scenario.robot, seed)
    if world is None:
        world = World(stage, scenario.classes, scenario.robot)
    world.reset()
    tr = agent_trace(walk, world, stage.iterations)
    return {"iterations": tr.n, "collisions": tr.collisions, "captures": tr.captures}


def _shared_walk(
    stage: StageSpec, scenario: Scenario, seed: int, world: World, store: ControlStore | None
) -> dict[str, Any]:
    """`run_walk`'s counts, read from `store` when another job of the seed walked the stage
    (the walk depends on the seed and the world only), else walked and stored."""
    key = walk_key(scenario, stage, seed) if store is not None else ""
    row = store.get_row(key) if store is not None else None
    if row is None:
        row = run_walk(stage, scenario, seed, world)
        if store is not None:
            store.put_row(key, row)
    return row


def _test_pass(
    b: Brain | NullAgent,
    sc: Scenario,
    st: StageSpec,
    shared: tuple[ControlStore, str] | None,
    read: bool,
    world: World | None = None,
) -> tuple[dict[str, Any], dict[str, np.ndarray] | None]:
    """A test pass's row and trajectory, learning off; with `shared` (store, key) a control
    pass: read from the store when `read` and another job ran it (no trajectory then), else
    run and stored. `world`: the stage's world already built (`run_pass` resets it)."""
    if shared is not None and read and isinstance(b, Brain):
        row = shared[0].get(shared[1], b)
        if row is not None:
            return row, None
    if world is None:
        world = World(st, sc.classes, sc.robot)
    res = run_pass(b, world, st.iterations, learn=False)
    if shared is not None and isinstance(b, Brain):
        shared[0].put(shared[1], res["row"], b)
    return res["row"], res["traj"]


def _targets_of(world: World) -> dict[str, Any]:
    """The stage's targets and the one nearest the start (`world` as built or reset)."""
    return {
        "targets": int(world.objects.attractive.sum()),
        "nearest": nearest_target(world),
    }
