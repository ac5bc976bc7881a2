"""Sweeps on Dask distributed (issue 7): grid, real LocalCluster runs, resume, retries, failures,
a killed worker, a killed client, an external scheduler, plot-sweep.

The jobs are real train + eval jobs on a scenario written here with few iterations.
"""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

from colornav import sweep
from colornav.cli.main import app
from colornav.plotting.sweep import median_ci, plot_sweep
from colornav.run import rundir
from colornav.sweep import FAULT_ENV, SweepError, build_jobs, parse_seeds, parse_set, run_jobs
from tests.helpers import ROOT

pytest.importorskip("distributed")

REPO = ROOT

SCENARIO = """\
name: swp
classes:
  wall: {hue: 0.667, behaviour: repulsive}
  food: {hue: 0.333, behaviour: attractive}
curriculum:
  - name: box
    iterations: ITER
    repeat: 2
    start: {x: 5, y: 5, heading: 0}
    world:
      size: [10, 10]
      walls: wall
      objects:
        - {id: f1, class: food, circle: {center: [8, 8], radius: 0.5}}
  - name: bar
    iterations: ITER
    start: {x: 2, y: 2, heading: 45}
    world:
      size: [12, 8]
      walls: wall
      objects:
        - {id: b1, class: wall, rect: {min: [5.5, 2], max: [6.5, 6]}}
        - {id: f2, class: food, circle: {center: [10, 6], radius: 0.6}}
"""


def write_scenario(folder: Path, iterations: int = 300) -> Path:
    path = folder / "swp.yaml"
    path.write_text(SCENARIO.replace("ITER", str(iterations)), encoding="utf-8")
    return path


def stable(rec: dict) -> dict:
    """A record without what legitimately differs between two computations of the same job."""
    rec = json.loads(json.dumps(rec))
    for key in ("finished", "reused", "attempts"):
        rec.pop(key, None)
    rec["job"].pop("out_dir")
    return rec


def mtimes(run_dir: Path) -> dict[str, int]:
    return {p.name: p.stat().st_mtime_ns for p in (run_dir / "job.json", run_dir / "DONE")}


# --------------------------------------------------------------------------- parsing and grid


def test_parse_seeds() -> None:
    assert parse_seeds("3") == [0, 1, 2]
    assert parse_seeds("5:8") == [5, 6, 7]
    assert parse_seeds("0:2, 9") == [0, 1, 9]
    for bad, msg in [
        ("0", "at least 1"),
        ("4:4", "empty range"),
        ("a", "expected"),
        ("1,1", "twice"),
        ("-2:1", ">= 0"),
    ]:
        with pytest.raises(SweepError, match=msg):
            parse_seeds(bad)


def test_parse_set_reads_yaml_values() -> None:
    assert parse_set("brain.eta=0.2,0.4") == ("brain.eta", [0.2, 0.4])
    assert parse_set("robot.sensors.count=5,7") == ("robot.sensors.count", [5, 7])
    path, values = parse_set("curriculum[0].world.size=[10, 10],[12,12]")
    assert values == [[10, 10], [12, 12]]
    assert parse_set('name="a,b",c')[1] == ["a,b", "c"]
    for bad in ("brain.eta", "brain.eta=", "=1", "brain.eta=0.1,0.1", "brain.eta=.nan"):
        with pytest.raises(SweepError, match=r"--set"):
            parse_set(bad)


def test_build_jobs_grid_ids_and_validation(tmp_path: Path) -> None:
    scen = write_scenario(tmp_path, 300)
    sets = [parse_set("brain.eta=0.2,0.4"), parse_set("robot.sensors.range=8,12")]
    jobs = build_jobs([scen], [0, 1, 2], sets, tmp_path / "out")
    assert len(jobs) == 12
    assert len({j.job_id for j in jobs}) == 12
    assert {j.overrides for j in jobs} == {
        (("brain.eta", e), ("robot.sensors.range", r)) for e in (0.2, 0.4) for r in (8, 12)
    }
    # Stable: the same grid gives the same ids; a changed scenario gives new ones.
    assert [j.job_id for j in build_jobs([scen], [0, 1, 2], sets, tmp_path / "x")] == [
        j.job_id for j in jobs
    ]
    scen.write_text(scen.read_text().replace("iterations: 300", "iterations: 301"))
    assert not {j.job_id for j in build_jobs([scen], [0], sets, tmp_path)} & {
        j.job_id for j in jobs
    }
    with pytest.raises(SweepError, match=r"^--set brain\.eta: .*<= 1.*swp\.yaml"):
        build_jobs([scen], [0], [parse_set("brain.eta=0.2,3")], tmp_path)
    with pytest.raises(SweepError, match=r"^--set brain\.etta: unknown key"):
        build_jobs([scen], [0], [parse_set("brain.etta=0.2")], tmp_path)
    with pytest.raises(SweepError, match="given twice"):
        build_jobs([scen], [0], [parse_set("brain.eta=0.2"), parse_set("brain.eta=0.3")], tmp_path)
    with pytest.raises(SweepError, match="nope.yaml"):
        build_jobs([tmp_path / "nope.yaml"], [0], [], tmp_path)


def test_preset_override_is_refused_unless_it_switches_the_preset(tmp_path: Path) -> None:
    from colornav.brain.params import switch_preset
    from colornav.scenario import apply_overrides, load_scenario

    scen = write_scenario(tmp_path)
    try:
        jobs = build_jobs([scen], [0], [parse_set("brain.preset=literal")], tmp_path)
    except SweepError as exc:
        assert str(exc).startswith("--set brain.preset=literal: the override would rename")
    else:  # apply_overrides switches presets properly: then the runs really are literal ones
        s = load_scenario(scen)
        got = apply_overrides(s, dict(jobs[0].overrides)).brain
        assert got == switch_preset(s.brain, "literal")


def test_cli_rejects_bad_set_before_running(tmp_path: Path) -> None:
    scen = write_scenario(tmp_path)
    out = tmp_path / "out"
    r = CliRunner().invoke(
        app, ["sweep", str(scen), "--set", "robot.radius=0.5,-1", "--out", str(out)]
    )
    assert r.exit_code == 2
    assert "--set robot.radius" in r.stderr and len(r.stderr.strip().splitlines()) == 1
    assert not out.exists()


def test_cli_without_dask_prints_install_hint(tmp_path: Path, monkeypatch) -> None:
    monkeypatch.setitem(sys.modules, "distributed", None)  # makes `import distributed` fail
    r = CliRunner().invoke(app, ["sweep", str(write_scenario(tmp_path))])
    assert r.exit_code == 2
    assert "pip install 'colornav[sweep]'" in r.stderr


def test_median_ci() -> None:
    v = np.array([[1.0, 10.0], [2.0, 20.0], [3.0, 30.0], [4.0, 40.0], [100.0, 50.0]])
    med, lo, hi = median_ci(v, "percentile")
    np.testing.assert_allclose(med, [3.0, 30.0])
    np.testing.assert_allclose(lo, np.percentile(v, 2.5, axis=0))
    med_b, lo_b, hi_b = median_ci(v, "bootstrap")
    np.testing.assert_allclose(med_b, med)
    # The bootstrap interval of the median lies within the data and around the median, and is
    # the same every time (fixed seed).
    assert np.all((lo_b >= v.min(0)) & (lo_b <= med) & (hi_b >= med) & (hi_b <= v.max(0)))
    assert np.array_equal(median_ci(v, "bootstrap")[1], lo_b)
    # With 9 seeds, one wild seed does not set the upper end of the median's interval.
    nine = np.array([[1.0], [2.0], [3.0], [4.0], [5.0], [6.0], [7.0], [8.0], [100.0]])
    assert median_ci(nine, "bootstrap")[2][0] <= 8.0
    assert median_ci(nine, "percentile")[2][0] > 50.0  # but the spread of the seeds shows it


# --------------------------------------------------------------------------- real sweeps


@pytest.fixture(scope="module")
def swept(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, list, list]:
    """A 2 settings x 3 seeds sweep on a real LocalCluster with 2 workers."""
    base = tmp_path_factory.mktemp("sweep")
    jobs = build_jobs(
        [write_scenario(base, 150)], [0, 1, 2], [parse_set("brain.eta=0.2,0.4")], base / "out"
    )
    records = run_jobs(jobs, workers=2, retries=1, progress=False, quiet=True)
    sweep.write_summary(base / "out", jobs, records)
    return base, jobs, records


def test_sweep_writes_every_run_folder_and_the_summary(swept) -> None:
    base, jobs, records = swept
    assert [r["status"] for r in records] == ["ok"] * 6
    for job in jobs:
        run = job.run_dir
        assert run.parent == base / "out" / "runs" and run.name == job.job_id
        assert rundir.is_complete(run) and (run / "checkpoint.npz").is_file()
        stored = json.loads((run / "job.json").read_text())
        assert stored["status"] == "ok" and stored["attempts"] == 1
        assert stored["job"]["seed"] == job.seed
        assert stored["job"]["overrides"] == dict(job.overrides)
        assert set(stored["eval"]) == {"scenario", "trained", "control"}
        assert [s["name"] for s in stored["eval"]["trained"]["stages"]] == ["box", "box", "bar"]
        # The overrides reached the training (config.yaml is what was run).
        assert f"eta: {dict(job.overrides)['brain.eta']}" in (run / "config.yaml").read_text()
    assert not any((base / "out" / "runs").glob(".tmp/*"))
    rows = rundir.read_csv(base / "out" / "summary.csv")
    assert [r["job_id"] for r in rows] == [j.job_id for j in jobs]
    assert {r["brain.eta"] for r in rows} == {"0.2", "0.4"}
    assert all(r["status"] == "ok" and r["error"] == "" for r in rows)
    for r, rec in zip(rows, records, strict=True):
        for col in sweep.METRIC_COLUMNS:
            assert float(r[col]) == pytest.approx(rec["metrics"][col])
        assert (base / "out" / r["run_dir"] / "job.json").is_file()
    # A metric traced back to the run folder: the last training pass of metrics.csv.
    run = base / "out" / rows[0]["run_dir"]
    last = [m for m in rundir.read_csv(run / "metrics.csv") if m["kind"] == "pass"][-1]
    expect = 1000 * int(last["collisions"]) / int(last["iterations"])
    assert float(rows[0]["train_last_collisions_per_1000"]) == pytest.approx(expect)


def test_sweep_equals_serial_run_and_rerun_computes_nothing(swept, tmp_path: Path) -> None:
    base, jobs, records = swept
    serial_jobs = build_jobs(
        [base / "swp.yaml"], [0, 1, 2], [parse_set("brain.eta=0.2,0.4")], tmp_path / "serial"
    )
    serial = [sweep.run_job(j) for j in serial_jobs]  # in this process, one after the other
    for a, b, ja, jb in zip(records, serial, jobs, serial_jobs, strict=True):
        assert stable(a) == stable(b)
        for name in ("checkpoint.npz", "metrics.csv", "events.csv"):
            assert (ja.run_dir / name).read_bytes() == (jb.run_dir / name).read_bytes()
    before = {j.job_id: mtimes(j.run_dir) for j in jobs}
    again = run_jobs(jobs, workers=2, progress=False, quiet=True)
    assert all(r["reused"] for r in again)
    assert {j.job_id: mtimes(j.run_dir) for j in jobs} == before


def test_plot_sweep(swept, tmp_path: Path) -> None:
    base, jobs, _ = swept
    r = CliRunner().invoke(app, ["plot-sweep", str(base / "out"), "--out", str(tmp_path)])
    assert r.exit_code == 0, r.output
    png, md, table = (tmp_path / n for n in ("curves.png", "final_metrics.md", "final_metrics.csv"))
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and png.stat().st_size > 10_000
    lines = [ln for ln in md.read_text().splitlines() if ln.startswith("| swp |")]
    assert len(lines) == 2 and "| 0.2 | 3 | 0 |" in lines[0]
    rows = rundir.read_csv(table)
    summary = rundir.read_csv(base / "out" / "summary.csv")
    for row in rows:
        seeds = [
            float(s["eval_trained_collisions_per_1000"])
            for s in summary
            if s["brain.eta"] == row["brain.eta"]
        ]
        assert float(row["eval_trained_collisions_per_1000_median"]) == np.median(seeds)
    assert plot_sweep(base / "out", tmp_path / "p2", band="percentile")[0].is_file()


def test_failing_job_is_retried_then_reported(tmp_path: Path, monkeypatch) -> None:
    # Seed 1 raises on every attempt, seed 2 only on its first: it must recover.
    monkeypatch.setenv(FAULT_ENV, "raise:1,raise-once:2")
    jobs = build_jobs([write_scenario(tmp_path, 100)], [0, 1, 2], [], tmp_path / "out")
    records = run_jobs(jobs, workers=2, retries=2, progress=False, quiet=True)
    by_seed = {r["job"]["seed"]: r for r in records}
    assert by_seed[0]["status"] == "ok" and by_seed[0]["attempts"] == 1
    assert by_seed[2]["status"] == "ok" and by_seed[2]["attempts"] == 2
    bad = by_seed[1]
    assert bad["status"] == "failed" and bad["attempts"] == 3
    assert bad["error"].startswith("RuntimeError: injected test fault")
    assert "\n" not in bad["error"] and "_inject_fault" in bad["traceback"]
    stored = json.loads((jobs[1].run_dir / "job.json").read_text())
    assert stored["status"] == "failed" and not rundir.is_complete(jobs[1].run_dir)
    sweep.write_summary(tmp_path / "out", jobs, records)
    rows = rundir.read_csv(tmp_path / "out" / "summary.csv")
    assert [(r["status"], r["attempts"]) for r in rows] == [
        ("ok", "1"),
        ("failed", "3"),
        ("ok", "2"),
    ]
    assert rows[1]["error"] == bad["error"] and rows[1]["train_last_collisions_per_1000"] == ""
    # The failure is not mistaken for a finished job: a rerun without the fault computes it.
    monkeypatch.delenv(FAULT_ENV)
    again = run_jobs(jobs, workers=0, progress=False)
    assert [r["status"] for r in again] == ["ok"] * 3 and [r["reused"] for r in again] == [
        True,
        False,
        True,
    ]


def test_worker_killed_mid_job_does_not_lose_it(tmp_path: Path, monkeypatch) -> None:
    # The worker process running seed 1's first attempt SIGKILLs itself; Dask reschedules.
    monkeypatch.setenv(FAULT_ENV, "kill-worker-once:1")
    jobs = build_jobs([write_scenario(tmp_path, 100)], [0, 1, 2, 3], [], tmp_path / "out")
    records = run_jobs(jobs, workers=2, retries=0, progress=False, quiet=True)
    assert [r["status"] for r in records] == ["ok"] * 4
    assert records[1]["attempts"] == 2
    assert all(rundir.is_complete(j.run_dir) for j in jobs)


def test_eval_scenario_and_re_evaluation_without_retraining(tmp_path: Path) -> None:
    scen = write_scenario(tmp_path, 100)
    other = tmp_path / "other.yaml"
    other.write_text(
        SCENARIO.replace("ITER", "80")
        .replace("name: swp", "name: elsewhere")
        .replace("name: bar", "name: far-bar"),
        encoding="utf-8",
    )
    sets = [parse_set("robot.sensors.range=6"), parse_set("curriculum[0].repeat=1")]
    jobs = build_jobs([scen], [0], sets, tmp_path / "out")
    first = run_jobs(jobs, workers=0, progress=False)[0]  # in-process, no Dask
    assert [s["name"] for s in first["eval"]["trained"]["stages"]] == ["box", "bar"]
    ckpt = jobs[0].run_dir / "checkpoint.npz"
    stamp = ckpt.stat().st_mtime_ns
    # Same training, another eval scenario: same job id, training kept, only evaluated again.
    jobs2 = build_jobs([scen], [0], sets, tmp_path / "out", eval_scenario=other)
    assert [j.job_id for j in jobs2] == [j.job_id for j in jobs]
    rec = run_jobs(jobs2, workers=0, progress=False)[0]
    assert not rec["reused"] and ckpt.stat().st_mtime_ns == stamp
    assert rec["eval"]["scenario"] == "elsewhere"
    stages = rec["eval"]["trained"]["stages"]
    assert [s["name"] for s in stages] == ["box", "box", "far-bar"]  # its own repeat: 2
    assert all(s["iterations"] == 80 for s in stages)
    assert rec["job"]["eval_hash"] == jobs2[0].eval_hash is not None
    # The agent overrides (robot.*) reached the eval world, the curriculum one did not: the
    # control evaluated here equals a control run by hand on the overridden eval scenario.
    from colornav.run.evaluate import evaluate
    from colornav.scenario import apply_overrides, load_scenario

    target = apply_overrides(load_scenario(other), {"robot.sensors.range": 6})
    assert rec["eval"]["control"] == evaluate(target, None, seed=0)


@pytest.mark.slow
def test_killed_client_then_rerun_resumes(tmp_path: Path) -> None:
    scen = write_scenario(tmp_path, 400)
    out = tmp_path / "out"
    cmd = [
        sys.executable,
        "-m",
        "colornav",
        "sweep",
        str(scen),
        "--seeds",
        "5",
        "--workers",
        "2",
        "--out",
        str(out),
        "--quiet",
    ]
    env = {**os.environ, "PYTHONPATH": str(REPO)}
    proc = subprocess.Popen(
        cmd,
        env=env,
        cwd=tmp_path,
        start_new_session=True,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
    )
    try:
        deadline = time.monotonic() + 60
        finished: list[Path] = []
        while not finished:
            assert time.monotonic() < deadline, "no job finished within 60 s"
            assert proc.poll() is None, "the sweep ended before it could be killed"
            finished = [
                p.parent
                for p in out.glob("runs/*/job.json")
                if json.loads(p.read_text())["status"] == "ok"
            ]
            time.sleep(0.05)
        proc.send_signal(signal.SIGKILL)  # the client only: no chance to clean up
        proc.wait(10)
        done = {
            p.parent: mtimes(p.parent)
            for p in out.glob("runs/*/job.json")
            if json.loads(p.read_text())["status"] == "ok"
        }
        assert 1 <= len(done) < 5
    finally:
        try:
            os.killpg(proc.pid, signal.SIGKILL)  # the client's orphaned workers, if any remain
        except ProcessLookupError:
            pass
    r = subprocess.run(cmd, env=env, cwd=tmp_path, capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stderr
    assert r.stdout.strip().splitlines()[-1] == str(out / "summary.csv")
    rows = rundir.read_csv(out / "summary.csv")
    assert len(rows) == 5 and all(row["status"] == "ok" for row in rows)
    for run, stamp in done.items():  # finished before the kill: not computed again
        assert mtimes(run) == stamp
    assert not any(out.glob("runs/.tmp/*"))


@pytest.fixture
def dask_cluster(tmp_path: Path):
    """A `dask scheduler` and one `dask worker` on 127.0.0.1, as separate processes."""
    info = tmp_path / "scheduler.json"
    env = {**os.environ, "PYTHONPATH": str(REPO)}
    common = ["--no-dashboard"]
    sched = subprocess.Popen(
        [
            sys.executable,
            "-m",
            "distributed.cli.dask_scheduler",
            "--host",
            "127.0.0.1",
            "--port",
            "0",
            "--scheduler-file",
            str(info),
            *common,
        ],
        env=env,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
        start_new_session=True,
    )
    procs = [sched]
    try:
        deadline = time.monotonic() + 30
        while not info.exists() or not info.read_text().strip():
            assert time.monotonic() < deadline and sched.poll() is None, "scheduler did not start"
            time.sleep(0.1)
        address = json.loads(info.read_text())["address"]
        procs.append(
            subprocess.Popen(
                [
                    sys.executable,
                    "-m",
                    "distributed.cli.dask_worker",
                    address,
                    "--nworkers",
                    "1",
                    "--nthreads",
                    "1",
                    "--host",
                    "127.0.0.1",
                    *common,
                ],
                env=env,
                stdout=subprocess.DEVNULL,
                stderr=subprocess.DEVNULL,
                start_new_session=True,
            )
        )
        yield address
    finally:
        for p in reversed(procs):
            p.terminate()
        for p in reversed(procs):
            try:
                p.wait(10)
            except subprocess.TimeoutExpired:
                os.killpg(p.pid, signal.SIGKILL)


@pytest.mark.slow
def test_external_scheduler_and_worker(dask_cluster: str, tmp_path: Path) -> None:
    assert dask_cluster.startswith("tcp://127.0.0.1:")
    scen = write_scenario(tmp_path, 100)
    out = tmp_path / "out"
    r = CliRunner().invoke(
        app,
        [
            "sweep",
            str(scen),
            "--seeds",
            "2",
            "--set",
            "brain.eta=0.2,0.3",
            "--scheduler",
            dask_cluster,
            "--out",
            str(out),
            "--quiet",
        ],
    )
    assert r.exit_code == 0, r.output
    rows = rundir.read_csv(out / "summary.csv")
    assert len(rows) == 4 and all(row["status"] == "ok" for row in rows)
    meta = rundir.read_meta(out / rows[0]["run_dir"])
    assert meta["overrides"] == {"brain.eta": 0.2} and meta["seed"] == 0
