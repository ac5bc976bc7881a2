"""colornav's benchmark: `make bench` (and `make bench-memory`, `make bench-reproduce`).

Measures, on deterministic random worlds of 40 / 400 / 2,000 / 10,000 edges (benchmarks/worlds.py):
per-sweep and per-step times of the compiled kernel and of the NumPy reference, the naive
shapely sweep (one intersection per ray and polygon, the test oracle) on the same states, the
full training step (sense, brain with learning, move); IR-SIM's steps per second on an equivalent
world when ir-sim can be run; `train` iterations per second on every shipped scenario. With
--memory: peak RSS of a 1,000,000-iteration training run (a subprocess). With --reproduce SEEDS:
the wall time of `colornav reproduce --seeds SEEDS` in a fresh folder (`make bench-reproduce`:
the confirmation set, every claim and null, issue 15 item 10's <= 10 minutes).

Times are medians over repeats, in CPU seconds of this process (`time.process_time`): this is a
shared 2-core machine, and wall clock also counts the time other processes hold the CPU. Wall
times are recorded next to them. Results merge into results/bench.json (written atomically: temp
file and os.replace); a short table is printed. No timing is asserted anywhere: CI never runs this.
"""

from __future__ import annotations

import argparse
import contextlib
import json
import os
import platform
import resource
import shutil
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import Any

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from benchmarks.worlds import CLASSES, ROBOT, random_stage  # noqa: E402
from colornav.brain import Brain  # noqa: E402
from colornav.brain.params import BrainParams  # noqa: E402
from colornav.jit import ENV_VAR  # noqa: E402
from colornav.run.driver import Driver  # noqa: E402
from colornav.scenario import load_scenario  # noqa: E402
from colornav.world.arena import World  # noqa: E402

SIZES = (40, 400, 2000, 10000)
FAMILIES = ("constant", "fixed")
TARGETS = {
    "step_us_400": 25.0,
    "step_spans_us_400": 25.0,
    "shapely_ratio": 100.0,
    "growth_10000_over_400": 4.0,
    "irsim_ratio": 30.0,
    "irsim_eval_ratio": 100.0,
    "lifelong_300k_s_per_seed": 15.0,
    "peak_rss_mb_1m": 300.0,
    "reproduce_20_s": 60.0,
    "reproduce_confirmation_s": 600.0,  # 40 seeds, every claim and null (issue 15 item 10)
    "reproduce_projected_40_s": 600.0,  # the same, projected from a smaller run's job CPU
}


def median_time(fn: Callable[[], Any], repeats: int) -> tuple[float, float]:
    """Median (CPU, wall) seconds of `fn()` over `repeats` calls."""
    cpu, wall = [], []
    for _ in range(repeats):
        c, w = time.process_time(), time.perf_counter()
        fn()
        cpu.append(time.process_time() - c)
        wall.append(time.perf_counter() - w)
    return float(np.median(cpu)), float(np.median(wall))


def new_brain(seed: int = 0) -> Brain:
    s = ROBOT.sensors
    return Brain(BrainParams(), s.count, ROBOT.max_turn, np.random.default_rng(seed), fov=s.fov)


class Runner:
    """The paper's loop on one world: sense, brain.step (learning on), world.step."""

    def __init__(self, world: World, brain: Brain) -> None:
        self.world, self.brain, self.innate = world, brain, 0

    def run(self, n: int) -> None:
        w, b = self.world, self.brain
        innate = self.innate
        for _ in range(n):
            obs = w.sense()
            turn = b.step(obs.distance, obs.hue, obs.contact, innate, learn=True)
            innate = w.step(turn).behaviour
        self.innate = innate


class SpanRunner(Runner):
    """The same loop through the pass driver (`colornav.run.driver`): quiet iterations in
    compiled spans, contact iterations step by step (learning on): what `colornav reproduce`
    runs (identical results)."""

    def run(self, n: int) -> None:
        driver = Driver(self.brain, self.world, True, n)
        driver.begin(self.innate)
        driver.run(n)
        self.innate = driver.innate


def loop_split(runner: Runner, n: int) -> dict[str, float]:
    """Median microseconds of each part of the loop, timed call by call in a running loop (so
    every sweep sees a new pose, as in training; repeating one pose flatters the ray march)."""
    w, b = runner.world, runner.brain
    clock = time.perf_counter_ns
    parts: dict[str, list[int]] = {"sense": [], "brain": [], "brain_contact": [], "move": []}
    innate = runner.innate
    for _ in range(n):
        t0 = clock()
        obs = w.sense()
        t1 = clock()
        turn = b.step(obs.distance, obs.hue, obs.contact, innate, learn=True)
        t2 = clock()
        step = w.step(turn)
        t3 = clock()
        parts["sense"].append(t1 - t0)
        parts["brain_contact" if innate else "brain"].append(t2 - t1)
        parts["move"].append(t3 - t2)
        innate = step.behaviour
    runner.innate = innate
    out = {f"{k}_us": float(np.median(v)) / 1e3 if v else float("nan") for k, v in parts.items()}
    out["contact_fraction"] = len(parts["brain_contact"]) / n
    return out


def bench_world(n_edges: int, family: str, quick: bool) -> dict[str, Any]:
    stage = random_stage(n_edges, family)
    fast = World(stage, CLASSES, ROBOT, kernel="numba")
    ref = World(stage, CLASSES, ROBOT, kernel="numpy")
    runner = Runner(fast, new_brain())
    runner.run(300)  # leave the start, learn a little; compiles (or loads) every kernel
    k = 300 if quick else 1500
    full_cpu, full_wall = median_time(lambda: runner.run(k), 5 if quick else 9)
    spans = SpanRunner(fast, runner.brain)
    spans.innate = runner.innate
    span_cpu, span_wall = median_time(lambda: spans.run(k), 5 if quick else 9)
    runner.innate = spans.innate
    split = loop_split(runner, 2000 if quick else 6000)
    states = []
    for _ in range(5 if quick else 10):
        runner.run(20)
        states.append(fast.get_state())
    n_oracle = 2 if n_edges >= 10000 or quick else len(states)
    oracle_t, ref_t, fast_t, err = [], [], [], 0.0
    for s in states[:n_oracle]:
        fast.set_state(s)
        ref.set_state(s)
        oracle_t.append(median_time(fast.reference_sense, 1)[0])
        ref_t.append(median_time(ref.sense, 3)[0])
        fast_t.append(median_time(fast.sense, 3)[0])
        err = max(err, float(np.abs(fast.reference_sense().distance - fast.sense().distance).max()))
    oracle = float(np.median(oracle_t))
    sweep = split["sense_us"] / 1e6
    return {
        "edges": int(len(fast.edges)),
        "family": family,
        "cell": fast.grid.cell,
        "full_step_us": full_cpu / k * 1e6,
        "full_step_wall_us": full_wall / k * 1e6,
        "full_step_spans_us": span_cpu / k * 1e6,
        "full_step_spans_wall_us": span_wall / k * 1e6,
        **split,
        "sweep_same_state_us": float(np.median(fast_t)) * 1e6,
        "sweep_numpy_us": float(np.median(ref_t)) * 1e6,
        "shapely_sweep_us": oracle * 1e6,
        "shapely_ratio": oracle / sweep,
        "oracle_max_abs_diff": err,
    }


def bench_calibration() -> dict[str, Any]:
    """The issue's reference points, measured now: a NumPy controller step of the paper's size
    (issue: about 27 us) and a NumPy grid sweep on about 400 edges (issue: about 55 us). Their
    ratio to those figures says how much slower this machine is at the moment."""
    os.environ[ENV_VAR] = "numpy"
    try:
        brain = new_brain()
    finally:
        del os.environ[ENV_VAR]
    world = World(random_stage(400, "constant"), CLASSES, ROBOT, kernel="numpy")
    obs = world.sense()
    brain_s = (
        median_time(
            lambda: [brain.step(obs.distance, obs.hue, obs.contact, 0) for _ in range(200)], 7
        )[0]
        / 200
    )
    sweep_s = median_time(lambda: [world.sense() for _ in range(200)], 7)[0] / 200
    return {
        "numpy_brain_step_us": brain_s * 1e6,
        "numpy_grid_sweep_us": sweep_s * 1e6,
        # The sweep is the steadier reference: the NumPy brain's cost moves with the model.
        "slowdown_sweep": sweep_s * 1e6 / 55.0,
        "slowdown_brain": brain_s * 1e6 / 27.0,
        "slowdown_vs_issue": (brain_s * 1e6 / 27.0 + sweep_s * 1e6 / 55.0) / 2.0,
    }


class EvalPass:
    """`eval --untrained`'s loop on `stage`: the untrained brain, learning off, through the pass
    driver (compiled spans with the contact iterations inside), a pass of `steps` iterations
    from `World.reset()`; `fast` False runs the contact iterations step by step in Python (the
    compiled contact step off, as before it existed). Call `timed()` for one pass's (CPU, wall)
    seconds, the reset not timed (as IR-SIM's passes in irsim_bench.py)."""

    def __init__(self, stage: Any, steps: int, fast: bool = True) -> None:
        world = World(stage, CLASSES, ROBOT)
        brain = new_brain()
        brain._contact_fast = brain._contact_fast and fast
        self.driver, self.steps = Driver(brain, world, False, steps), steps
        self.timed()  # compile / load every kernel
        tr = self.driver.trace
        self.contact_fraction = float(np.count_nonzero(tr.behaviour[: tr.n])) / steps

    def timed(self) -> tuple[float, float]:
        d = self.driver
        d.world.reset()
        d.begin()
        c, w = time.process_time(), time.perf_counter()
        d.run(self.steps)
        return time.process_time() - c, time.perf_counter() - w


def eval_untrained(stage: Any, steps: int) -> dict[str, Any]:
    """CPU seconds per iteration of `EvalPass` with and without the compiled contact step,
    median of 5 passes, and the contact share (the figures when IR-SIM cannot run)."""
    out: dict[str, Any] = {}
    for label, fast in (("eval", True), ("eval_python_contacts", False)):
        ev = EvalPass(stage, steps, fast)
        got = [ev.timed() for _ in range(5)]
        cpu, wall = float(np.median([g[0] for g in got])), float(np.median([g[1] for g in got]))
        out[f"{label}_step_s"] = cpu / steps
        out[f"{label}_steps_per_s"] = steps / cpu
        out[f"{label}_steps_per_s_wall"] = steps / wall
        out["eval_contact_fraction"] = ev.contact_fraction
    return out


def lifelong_plan(total: int) -> list[tuple[int, int]]:
    """(stage index, iterations) of a lifelong run of the paper curriculum: every stage's
    passes in curriculum order, cycled until `total` iterations (the last pass cut short), as
    experiments/lifelong_probe.py walks it."""
    sc = load_scenario(ROOT / "scenarios" / "paper.yaml")
    plan, t = [], 0
    while t < total:
        for i, st in enumerate(sc.curriculum):
            for _ in range(st.repeat):
                n = min(st.iterations, total - t)
                if n > 0:
                    plan.append((i, n))
                t += max(n, 0)
    return plan


def bench_lifelong(quick: bool, seeds: int = 1) -> dict[str, Any]:
    """CPU seconds of a 300,000-iteration lifelong run of the paper curriculum per seed (one
    brain learning across every pass, `colornav reproduce`'s pass loop), with the compiled
    contact step and with contact iterations in Python. --quick runs the first 100,000
    iterations and scales the time by 3 (an estimate: contacts are not spread evenly)."""
    from colornav.reproduce.protocol import make_brain, run_pass

    sc = load_scenario(ROOT / "scenarios" / "paper.yaml")
    total = 100_000 if quick else 300_000
    plan = lifelong_plan(total)
    worlds = [World(st, sc.classes, sc.robot) for st in sc.curriculum]

    def run(seed: int, fast: bool) -> tuple[float, float, int]:
        brain = make_brain(sc, {}, seed)
        brain._contact_fast = brain._contact_fast and fast
        c, w = time.process_time(), time.perf_counter()
        collisions = 0
        for i, n in plan:
            collisions += int(run_pass(brain, worlds[i], n, learn=True)["row"]["collisions"])
        return time.process_time() - c, time.perf_counter() - w, collisions

    run(0, True)  # compile / load every kernel
    out: dict[str, Any] = {"iterations": total, "seeds": seeds, "scale": 300_000 / total}
    for label, fast in (("compiled", True), ("python_contacts", False)):
        got = [run(seed, fast) for seed in range(seeds)]
        cpu = float(np.median([g[0] for g in got]))
        out[f"{label}_cpu_s"] = cpu
        out[f"{label}_wall_s"] = float(np.median([g[1] for g in got]))
        out[f"{label}_s_per_seed_300k"] = cpu * 300_000 / total
        out[f"{label}_collisions"] = [g[2] for g in got]
    return out


IRSIM_RULE = (
    "median of {n} interleaved passes per side (IR-SIM pass, colornav pass, repeated), each pass "
    "{steps} steps from its reset on the same world, CPU seconds of each side's own process "
    "(the other side blocked on a pipe meanwhile), both processes on one CPU ({cpu}); "
    "best-of-{n} kept beside it"
)
"""How `bench_irsim` summarises both sides of `eval --untrained` against IR-SIM (one rule)."""


@contextlib.contextmanager
def one_cpu() -> Iterator[str]:
    """Both sides of the IR-SIM comparison on the same CPU (the child inherits the affinity).

    With the two processes free to move between this virtual machine's two CPUs, colornav's
    18 ms passes fell into two groups (about 75,000 and 110,000 steps/s, pass by pass in one
    run) while IR-SIM's 2 s passes did not; most likely a process woken on a CPU that sat idle
    (the other side's pass) runs its first milliseconds slowly. On one CPU, which never idles
    between the passes, every pass of both sides ran in one group (2026-12-17, 23:40 UTC:
    colornav 112,000-113,400 steps/s, IR-SIM 1,009-1,025). The same CPU for both: no side
    gets a condition the other lacks."""
    if not hasattr(os, "sched_setaffinity"):  # pragma: no cover - not Linux
        yield "not pinned: no sched_setaffinity"
        return
    before = os.sched_getaffinity(0)
    cpu = min(before)
    os.sched_setaffinity(0, {cpu})
    try:
        yield f"CPU {cpu}"
    finally:
        os.sched_setaffinity(0, before)


class IrsimServer:
    """benchmarks/irsim_bench.py --serve in a subprocess: `timed()` runs one IR-SIM pass there
    and returns its (CPU, wall) seconds; `head` is its first line (version, steps, beams)."""

    def __init__(self, python: str, world_json: Path) -> None:
        script = str(ROOT / "benchmarks" / "irsim_bench.py")
        # stderr to a file: a pipe nobody reads could fill and block the child
        self.err = world_json.with_suffix(".err")
        with self.err.open("w", encoding="utf-8") as err:
            self.proc = subprocess.Popen(
                [python, script, str(world_json), "--serve"],
                stdin=subprocess.PIPE,
                stdout=subprocess.PIPE,
                stderr=err,
                text=True,
            )
        self.head = self._line()

    def _line(self) -> dict[str, Any]:
        """The child's next JSON line (IR-SIM prints its own notices on stdout too)."""
        assert self.proc.stdout is not None
        for line in self.proc.stdout:
            if line.startswith("{"):
                got: dict[str, Any] = json.loads(line)
                return got
        err = self.err.read_text(encoding="utf-8").strip().splitlines()[-1:]
        raise RuntimeError(f"ir-sim run failed: {err}")

    def timed(self) -> tuple[float, float]:
        assert self.proc.stdin is not None
        self.proc.stdin.write("run\n")
        self.proc.stdin.flush()
        got = self._line()
        return float(got["cpu_s"]), float(got["wall_s"])

    def close(self) -> None:
        if self.proc.stdin is not None:
            self.proc.stdin.close()
        self.proc.wait(timeout=60)


def _side(times: list[tuple[float, float]], steps: int, name: str) -> dict[str, Any]:
    """One side's passes under IRSIM_RULE: steps/s of the median and of the best pass."""
    cpu = [c for c, _ in times]
    return {
        f"{name}_pass_cpu_s": cpu,
        f"{name}_steps_per_s": steps / float(np.median(cpu)),
        f"{name}_steps_per_s_best": steps / min(cpu),
        f"{name}_steps_per_s_wall": steps / float(np.median([w for _, w in times])),
    }


def bench_irsim(quick: bool) -> dict[str, Any]:
    """IR-SIM side by side with colornav on the 400-edge world (20 polygons), or why not; the
    simulator alone, the learning loop, and `eval --untrained`'s contact-heavy loop, whose
    passes alternate with IR-SIM's (IRSIM_RULE: the same summary for both sides)."""
    stage = random_stage(400, "constant")
    steps = 300 if quick else 2000
    repeats = 3 if quick else 9
    python = os.environ.get("COLORNAV_IRSIM_PYTHON")
    if python is None:
        try:
            import irsim  # noqa: F401

            python = sys.executable
        except ImportError:
            why = "ir-sim not importable and COLORNAV_IRSIM_PYTHON not set"
            return {"skipped": why, **eval_untrained(stage, steps)}
    desc = {
        "size": list(stage.world.size),
        "radius": ROBOT.radius,
        "start": [stage.start.x, stage.start.y, stage.start.heading],
        "reach": ROBOT.sensors.range + ROBOT.radius,
        "fov": ROBOT.sensors.fov,
        "beams": ROBOT.sensors.count,
        "speed": ROBOT.speed,
        "max_turn": ROBOT.max_turn,
        "polygons": [[list(p) for p in o.polygon or []] for o in stage.world.objects],
        "steps": steps,
    }
    ev = EvalPass(stage, steps)
    ir_times: list[tuple[float, float]] = []
    ev_times: list[tuple[float, float]] = []
    with tempfile.TemporaryDirectory() as tmp, one_cpu() as pinned:
        path = Path(tmp) / "world.json"
        path.write_text(json.dumps(desc), encoding="utf-8")
        try:
            server = IrsimServer(python, path)
        except RuntimeError as e:
            return {"skipped": str(e), **eval_untrained(stage, steps)}
        try:
            for _ in range(repeats):
                ir_times.append(server.timed())
                ev_times.append(ev.timed())
        finally:
            server.close()
    head = server.head
    ir = _side(ir_times, steps, "irsim")
    cn = _side(ev_times, steps, "eval")
    pairs = [c_ir / c_ev for (c_ir, _), (c_ev, _) in zip(ir_times, ev_times, strict=True)]
    # colornav on the same world, same run: the simulator alone (sense + move, random turns)
    # and the whole training step with the brain; eval with its contacts in Python.
    world = World(stage, CLASSES, ROBOT)
    rng = np.random.default_rng(0)
    turns = rng.uniform(-ROBOT.max_turn, ROBOT.max_turn, steps)

    def sim() -> None:
        for t in turns:
            world.sense()
            world.step(float(t))

    sim()
    sim_cpu, sim_wall = median_time(sim, 5)
    runner = Runner(World(stage, CLASSES, ROBOT), new_brain())
    runner.run(300)
    full_cpu, full_wall = median_time(lambda: runner.run(steps), 5)
    slow = eval_untrained(stage, steps)
    irsim_step = 1.0 / ir["irsim_steps_per_s"]
    return {
        **slow,
        **cn,
        **ir,
        "rule": IRSIM_RULE.format(n=repeats, steps=steps, cpu=pinned),
        "steps": steps,
        "repeats": repeats,
        "eval_step_s": 1.0 / cn["eval_steps_per_s"],
        "eval_contact_fraction": ev.contact_fraction,
        "ratio_eval": cn["eval_steps_per_s"] / ir["irsim_steps_per_s"],
        "ratio_eval_best": cn["eval_steps_per_s_best"] / ir["irsim_steps_per_s_best"],
        "ratio_eval_pairs": pairs,
        "ratio_eval_python_contacts": irsim_step / slow["eval_python_contacts_step_s"],
        "irsim_version": head["version"],
        "colornav_sim_steps_per_s": steps / sim_cpu,
        "colornav_full_steps_per_s": steps / full_cpu,
        "ratio_sim": irsim_step / (sim_cpu / steps),
        "ratio_full": irsim_step / (full_cpu / steps),
        "ratio_sim_wall": (1.0 / ir["irsim_steps_per_s_wall"]) / (sim_wall / steps),
    }


def bench_train(quick: bool) -> dict[str, Any]:
    """Iterations per second of `train` (the whole loop with its bookkeeping) per scenario."""
    from colornav.run.training import train

    out: dict[str, Any] = {}
    with tempfile.TemporaryDirectory() as tmp:
        tiny = load_scenario(ROOT / "scenarios" / "tiny.yaml")
        train(tiny, out_dir=Path(tmp) / "warm", handle_signals=False)  # compile/load kernels
        for path in sorted((ROOT / "scenarios").glob("*.yaml")):
            sc = load_scenario(path)
            want = 3000 if quick else 15000
            scale = min(1.0, want / sc.total_iterations)
            c, w = time.process_time(), time.perf_counter()
            run = train(
                sc, out_dir=Path(tmp) / sc.name, iterations_scale=scale, handle_signals=False
            )
            cpu, wall = time.process_time() - c, time.perf_counter() - w
            meta = json.loads((run / "meta.json").read_text(encoding="utf-8"))
            n = int(meta.get("iterations_done") or meta["total_iterations"])
            out[sc.name] = {"iterations": n, "it_per_s": n / cpu, "it_per_s_wall": n / wall}
    return out


def bench_memory() -> dict[str, Any]:
    """Peak RSS and time of a 1,000,000-iteration `colornav train` in a subprocess."""
    sc = load_scenario(ROOT / "scenarios" / "corridors.yaml")
    scale = 1_000_000 / sc.total_iterations
    with tempfile.TemporaryDirectory() as tmp:
        cmd = [
            sys.executable,
            "-m",
            "colornav",
            "train",
            str(ROOT / "scenarios/corridors.yaml"),
            "--iterations-scale",
            repr(scale),
            "--quiet",
            "--out",
            str(Path(tmp) / "run"),
        ]
        w = time.perf_counter()
        proc = subprocess.run(cmd, capture_output=True, text=True, check=False, cwd=ROOT)
        wall = time.perf_counter() - w
        usage = resource.getrusage(resource.RUSAGE_CHILDREN)
        traj = sum(p.stat().st_size for p in (Path(tmp) / "run").rglob("*.npz"))
    if proc.returncode != 0:
        return {"failed": proc.stderr.strip().splitlines()[-3:]}
    return {
        "iterations": round(scale * sc.total_iterations),
        "peak_rss_mb": usage.ru_maxrss / 1024.0,
        "wall_s": wall,
        "cpu_s": usage.ru_utime + usage.ru_stime,
        "run_folder_npz_mb": traj / 2**20,
    }


def bench_reproduce(seeds: str, workers: int = 2) -> dict[str, Any]:
    """`colornav reproduce --seeds SEEDS --workers WORKERS` in a fresh folder: its wall and CPU,
    and from its jobs' own CPU times the projected wall of the 40-seed run on WORKERS cores
    (benchmarks/reproduce_projection.py: the jobs' makespan plus this run's fixed costs)."""
    from benchmarks.reproduce_projection import project

    colornav = shutil.which("colornav", path=str(Path(sys.executable).parent))
    cmd = [colornav or "colornav", "reproduce", "--seeds", str(seeds), "--quiet"]
    cmd += ["--workers", str(workers)]
    probe = subprocess.run([*cmd[:2], "--help"], capture_output=True, text=True, check=False)
    if probe.returncode != 0:
        return {"skipped": "no `colornav reproduce` command"}
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    with tempfile.TemporaryDirectory() as tmp:
        w = time.perf_counter()
        proc = subprocess.run(
            [*cmd, "--out", str(Path(tmp) / "r")],
            capture_output=True,
            text=True,
            check=False,
            cwd=ROOT,
        )
        wall = time.perf_counter() - w
        if proc.returncode != 0:
            return {"failed": proc.stderr.strip().splitlines()[-3:], "wall_s": wall}
        proj = project(Path(tmp) / "r", 40, workers)
    usage = resource.getrusage(resource.RUSAGE_CHILDREN)  # the command and its worker processes
    cpu = usage.ru_utime + usage.ru_stime - before.ru_utime - before.ru_stime
    # fixed costs: what the run's wall has beyond the deal of its own jobs (cluster start,
    # imports and numba cache loads in the workers, the report and figures)
    fixed = max(wall - proj["measured_jobs_makespan_s"], 0.0)
    return {
        "seeds": seeds,
        "workers": workers,
        "wall_s": wall,
        "cpu_s": cpu,
        "cpus": os.cpu_count(),
        "jobs_cpu_s": proj["measured_cpu_s"],
        "fixed_s": fixed,
        "per_variant_cpu_s": {k: v["cpu_mean_s"] for k, v in proj["variants"].items()},
        "projected_40_cpu_s": proj["projected_cpu_s"],
        "projected_40_makespan_s": proj["projected_makespan_s"],
        "projected_40_wall_s": proj["projected_makespan_s"] + fixed,
    }


def summary(res: dict[str, Any]) -> dict[str, Any]:
    """Each target of issue 6 with its measured number and whether it is met."""
    worlds = {(w["family"], w["edges"]): w for w in res.get("worlds", [])}
    out: dict[str, Any] = {}

    def put(key: str, value: float | None, lower_is_better: bool) -> None:
        if value is None:
            out[key] = {"target": TARGETS[key], "measured": None, "met": None}
            return
        met = value <= TARGETS[key] if lower_is_better else value >= TARGETS[key]
        out[key] = {"target": TARGETS[key], "measured": round(value, 3), "met": bool(met)}

    w400 = worlds.get(("constant", 400))
    put("step_us_400", w400["full_step_us"] if w400 else None, True)
    # the same loop with quiet iterations in compiled spans (what `colornav reproduce` runs)
    spans = w400.get("full_step_spans_us") if w400 else None
    put("step_spans_us_400", spans, True)
    put("shapely_ratio", min((w["shapely_ratio"] for w in worlds.values()), default=None), False)
    growth = None
    for fam in FAMILIES:
        a, b = worlds.get((fam, 400)), worlds.get((fam, 10000))
        if a and b:
            g = b["full_step_us"] / a["full_step_us"]
            out[f"growth_{fam}"] = round(g, 3)
            growth = g if growth is None else max(growth, g)
    put("growth_10000_over_400", growth, True)
    ir = res.get("irsim", {})
    put("irsim_ratio", ir.get("ratio_sim"), False)
    put("irsim_eval_ratio", ir.get("ratio_eval"), False)
    life = res.get("lifelong", {})
    put("lifelong_300k_s_per_seed", life.get("compiled_s_per_seed_300k"), True)
    mem = res.get("memory", {})
    put("peak_rss_mb_1m", mem.get("peak_rss_mb"), True)
    rep = res.get("reproduce", {})
    put("reproduce_20_s", rep.get("wall_s") if rep.get("seeds") == "20" else None, True)
    put(
        "reproduce_confirmation_s",
        rep.get("wall_s") if rep.get("seeds") == "confirmation" else None,
        True,
    )
    # any seed count: the 40-seed wall projected from its jobs' CPU (issue 15 item 10)
    put("reproduce_projected_40_s", rep.get("projected_40_wall_s"), True)
    return out


def machine() -> dict[str, Any]:
    import numba

    rev = subprocess.run(
        ["git", "rev-parse", "--short", "HEAD"],
        capture_output=True,
        text=True,
        check=False,
        cwd=ROOT,
    ).stdout.strip()
    return {
        "cpus": os.cpu_count(),
        "load_avg": os.getloadavg(),
        "python": platform.python_version(),
        "numpy": np.__version__,
        "numba": numba.__version__,
        "machine": platform.machine(),
        "git": rev or None,
        "when": time.strftime("%Y-%m-%dT%H:%M:%S%z"),
    }


def write_json(path: Path, data: dict[str, Any]) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", dir=path.parent)
    try:
        with os.fdopen(fd, "w", encoding="utf-8") as f:
            json.dump(data, f, indent=2, sort_keys=True)
            f.write("\n")
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


def _irsim_rows(ir: dict[str, Any]) -> list[str]:
    """The table's IR-SIM and eval --untrained lines."""
    rows: list[str] = []
    if "skipped" in ir:
        rows.append(f"IR-SIM: skipped ({ir['skipped']})")
    if "eval_steps_per_s" in ir:
        rows.append(
            f"eval --untrained (learning off, {ir['eval_contact_fraction']:.1%} contact "
            f"iterations): {ir['eval_steps_per_s']:.0f} steps/s; contacts in Python "
            f"{ir['eval_python_contacts_steps_per_s']:.0f}"
        )
    if "skipped" not in ir:
        rows.append(
            f"IR-SIM {ir['irsim_version']}: {ir['irsim_steps_per_s']:.0f} steps/s; colornav "
            f"{ir['colornav_sim_steps_per_s']:.0f} (simulator), "
            f"{ir['colornav_full_steps_per_s']:.0f} (with brain): "
            f"{ir['ratio_sim']:.0f}x / {ir['ratio_full']:.0f}x; eval --untrained "
            f"{ir['ratio_eval']:.0f}x (contacts in Python "
            f"{ir['ratio_eval_python_contacts']:.0f}x)"
        )
        if "ratio_eval_best" in ir:
            pairs = ", ".join(f"{r:.0f}" for r in ir["ratio_eval_pairs"])
            rows.append(
                f"  eval --untrained vs IR-SIM, {ir['rule']}: IR-SIM "
                f"{ir['irsim_steps_per_s']:.0f} (best {ir['irsim_steps_per_s_best']:.0f}), "
                f"colornav {ir['eval_steps_per_s']:.0f} (best "
                f"{ir['eval_steps_per_s_best']:.0f}) steps/s: {ir['ratio_eval']:.0f}x "
                f"(best-of {ir['ratio_eval_best']:.0f}x; pass by pass {pairs})"
            )
    return rows


def table(res: dict[str, Any]) -> str:
    rows = [
        "world      edges  cell   full us  spans us  sense us  brain us  contact us  move us"
        "  numpy sweep  shapely  ratio"
    ]
    for w in res.get("worlds", []):
        rows.append(
            f"{w['family']:9s} {w['edges']:6d} {w['cell']:5.2f} {w['full_step_us']:8.1f} "
            f"{w.get('full_step_spans_us', float('nan')):9.1f} {w['sense_us']:9.1f} "
            f"{w['brain_us']:9.1f} {w['brain_contact_us']:11.1f} "
            f"{w['move_us']:8.1f} {w['sweep_numpy_us']:12.1f} {w['shapely_sweep_us']:8.0f} "
            f"{w['shapely_ratio']:6.0f}"
        )
    cal = res.get("calibration")
    if cal:
        rows.append(
            f"calibration: NumPy brain step {cal['numpy_brain_step_us']:.1f} us (issue 27), NumPy "
            f"grid sweep {cal['numpy_grid_sweep_us']:.1f} us (issue 55): this machine now "
            f"{cal['slowdown_vs_issue']:.2f}x the issue's"
        )
    ir = res.get("irsim")
    if ir:
        rows += ["", *_irsim_rows(ir)]
    life = res.get("lifelong")
    if life:
        rows.append(
            f"lifelong paper curriculum, {life['iterations']} it x {life['scale']:g}: "
            f"{life['compiled_s_per_seed_300k']:.1f} s per seed per 300k "
            f"(contacts in Python {life['python_contacts_s_per_seed_300k']:.1f} s)"
        )
    if res.get("train"):
        rows.append("")
        for name, t in res["train"].items():
            rows.append(f"train {name:10s} {t['it_per_s']:8.0f} it/s ({t['iterations']} it)")
    mem = res.get("memory")
    if mem and "peak_rss_mb" in mem:
        rows.append(
            f"1M-iteration train: peak RSS {mem['peak_rss_mb']:.0f} MB, {mem['wall_s']:.0f} s"
        )
    rep = res.get("reproduce")
    if rep and "wall_s" in rep:
        rows.append(f"reproduce --seeds {rep.get('seeds')}: {rep['wall_s']:.0f} s wall")
        if "projected_40_wall_s" in rep:
            rows.append(
                f"  jobs {rep['jobs_cpu_s']:.0f} s CPU, fixed {rep['fixed_s']:.0f} s; projected "
                f"40 seeds on {rep['workers']} workers: {rep['projected_40_makespan_s']:.0f} s "
                f"jobs + fixed = {rep['projected_40_wall_s']:.0f} s"
            )
    rows.append("")
    for key, t in res.get("summary", {}).items():
        if isinstance(t, dict):
            state = "-" if t["met"] is None else ("met" if t["met"] else "NOT met")
            rows.append(
                f"{key:24s} target {t['target']:>8}  measured {t['measured']!s:>10}  {state}"
            )
    return "\n".join(rows)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", type=Path, default=ROOT / "results" / "bench.json")
    ap.add_argument("--quick", action="store_true", help="fewer repeats (a smoke run)")
    ap.add_argument("--memory", action="store_true", help="only the 1M-iteration peak RSS run")
    ap.add_argument("--reproduce", metavar="SEEDS", help="only `colornav reproduce --seeds SEEDS`")
    ap.add_argument(
        "--speed",
        action="store_true",
        help="only the lifelong 300k run and IR-SIM / eval --untrained (issue 16 item 5)",
    )
    ap.add_argument(
        "--irsim", action="store_true", help="only IR-SIM and eval --untrained, side by side"
    )
    args = ap.parse_args(argv)
    res: dict[str, Any] = {}
    if args.out.exists():
        res = json.loads(args.out.read_text(encoding="utf-8"))
    res["machine"] = machine()
    if args.memory:
        res["memory"] = bench_memory()
    elif args.reproduce is not None:
        res["reproduce"] = bench_reproduce(args.reproduce)
    elif args.irsim:
        res["irsim"] = bench_irsim(args.quick)
    elif args.speed:
        res["irsim"] = bench_irsim(args.quick)
        res["lifelong"] = bench_lifelong(args.quick)
    else:
        res["calibration"] = bench_calibration()
        res["worlds"] = [bench_world(n, fam, args.quick) for fam in FAMILIES for n in SIZES]
        res["irsim"] = bench_irsim(args.quick)
        res["lifelong"] = bench_lifelong(args.quick)
        res["train"] = bench_train(args.quick)
    res["machine"]["load_avg_end"] = os.getloadavg()
    res["summary"] = summary(res)
    write_json(args.out, res)
    print(table(res))
    print(f"\n{args.out}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
