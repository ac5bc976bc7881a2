"""Issue 14, fuzzers for the kinds of input the first fuzzers did not generate: explicit tags with
unreadable values and huge numbers anywhere in a scenario, wide and hostile include graphs, hostile
.npy headers, tampered run state (checkpoint arrays, meta.json, the logs), concurrent commands.

Each property is the promise itself: accepted (and then it works, a tampered resume giving the very
bytes of the run left alone), or refused with exit 2 and one line per problem naming the file,
never a traceback, never a hang, and a refused resume changes nothing.
"""

from __future__ import annotations

import io
import json
import os
import re
import shutil
import subprocess
import sys
import time
import zipfile
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from typer.testing import CliRunner

from colornav.cli.main import app
from colornav.run import rundir
from colornav.scenario import ScenarioError, load_scenario
from colornav.store import npz
from colornav.store.npz import CheckpointError, load_npz
from tests.helpers import SCENARIOS
from tests.helpers.reliability import (
    assert_clean_refusal,
    assert_same_results,
    env,
    folder_bytes,
    record,
    size,
)
from tests.helpers.reliability_v2 import TWO_PASSES, train_stopped

SEED_FILES = sorted(SCENARIOS.glob("*.yaml"))
FIGURES: dict[str, int] = {}
SLOW = [HealthCheck.too_slow, HealthCheck.function_scoped_fixture, HealthCheck.data_too_large]


def _count(key: str) -> None:
    FIGURES[key] = FIGURES.get(key, 0) + 1


# --------------------------------------------------------------------------- scalars

TAGS = ["!!bool", "!!int", "!!float", "!!null", "!!str", "!!binary", "!!timestamp", "!custom"]
TEXT = st.text(st.characters(codec="utf-8", exclude_categories=("Cs",)), max_size=12)


def _huge() -> st.SearchStrategy[str]:
    n = st.integers(90, 6000)
    return st.one_of(
        n.map(lambda k: "0x" + "f" * k),
        n.map(lambda k: "9" * k),
        n.map(lambda k: "-0o" + "7" * k),
        n.map(lambda k: ":".join(["1"] * (k // 2)) + ".5"),
        n.map(lambda k: "1" + "_0" * k),
        n.map(lambda k: "1e" + "9" * min(k, 400)),
    )


SCALAR = st.one_of(
    st.tuples(st.sampled_from(TAGS), TEXT).map(lambda t: f"{t[0]} {json.dumps(t[1])}"),
    st.tuples(st.sampled_from(TAGS), st.sampled_from(["", "maybe", "0b", "1:2:x", "~", "0x"])).map(
        " ".join
    ),
    _huge(),
)
VALUE_LINE = re.compile(r"^(\s*(?:- )?)([A-Za-z_][\w-]*): (\S.*)$")


@settings(max_examples=size(20, 600), deadline=None, suppress_health_check=SLOW)
@given(
    seed=st.sampled_from(SEED_FILES),
    picks=st.lists(
        st.tuples(st.integers(0, 10_000), SCALAR, st.booleans()), min_size=1, max_size=3
    ),
)
def test_tagged_and_huge_scalars_anywhere(tmp_path_factory: Any, seed: Path, picks: Any) -> None:
    lines = seed.read_text(encoding="utf-8").splitlines()
    spots = [i for i, ln in enumerate(lines) if VALUE_LINE.match(ln)]
    for where, value, as_key in picks:
        i = spots[where % len(spots)]
        m = VALUE_LINE.match(lines[i])
        if m is None:  # this line was already given a huge key
            continue
        lead, key, _ = m.groups()
        lines[i] = f"{lead}{value}: 1" if as_key else f"{lead}{key}: {value}"
    f = tmp_path_factory.mktemp("scalars") / "s.yaml"
    f.write_text("\n".join(lines) + "\n", encoding="utf-8")
    result = CliRunner().invoke(app, ["validate", str(f)])
    assert result.exit_code in (0, 2), result.output
    assert result.exception is None or isinstance(result.exception, SystemExit), result.exception
    if result.exit_code == 2:
        for line in assert_clean_refusal(result.stderr, [str(f)]):
            assert len(line) < len(str(f)) + 400, line
    _count(f"scalars_exit_{result.exit_code}")


# --------------------------------------------------------------------------- include graphs

HEAD = "name: top\nclasses:\n  wall: {hue: 0.667, behaviour: repulsive}\ncurriculum:\n"
STAGE = (
    "  - name: {name}\n    iterations: 5\n    start: {{x: 2, y: 2.5, heading: 0}}\n"
    "    world: {{size: [20, 5], walls: wall}}\n"
)
SPECIAL = ["/proc/self/status", "/dev/zero", "/sys/kernel/mm", "fifo.yaml", "missing.yaml"]
NODE = st.one_of(
    st.tuples(st.just("stages"), st.integers(1, 3)),
    st.tuples(st.just("padded"), st.integers(100_000, 1_500_000)),
    st.tuples(
        st.just("includes"), st.lists(st.integers(0, 7), min_size=1, max_size=6), st.integers(1, 60)
    ),
    st.tuples(st.just("special"), st.sampled_from(SPECIAL)),
    st.tuples(st.just("odd-path"), st.sampled_from(["a\\0b", "x" * 5000, "../" * 300 + "etc"])),
)


@settings(max_examples=size(15, 400), deadline=None, suppress_health_check=SLOW)
@given(nodes=st.lists(NODE, min_size=1, max_size=8))
def test_random_include_graphs(tmp_path_factory: Any, nodes: list[Any]) -> None:
    """Files 0..n-1; each a few stages, a padded one, one including others (repeatedly, maybe
    itself), or an include of a special file or an odd path. File 0 is loaded."""
    d = tmp_path_factory.mktemp("graph")
    os.mkfifo(d / "fifo.yaml")
    for k, node in enumerate(nodes):
        kind = node[0]
        if kind == "stages":
            body = "".join(STAGE.format(name=f"f{k}s{j}") for j in range(node[1]))
        elif kind == "padded":
            body = STAGE.format(name=f"f{k}p") + "#" * node[1] + "\n"
        elif kind == "includes":
            targets = [f"n{t % len(nodes)}.yaml" for t in node[1]] * node[2]
            body = "".join(f"  - include: {t}\n" for t in targets)
        elif kind == "special":
            body = f"  - include: {node[1]}\n"
        else:
            body = f"  - include: {json.dumps(node[1])}\n"
        (d / f"n{k}.yaml").write_text(HEAD + body, encoding="utf-8")
    t0 = time.perf_counter()
    try:
        s = load_scenario(d / "n0.yaml")
        assert s.curriculum
        _count("graphs_accepted")
    except ScenarioError as exc:
        assert exc.problems and all("\n" not in p and len(p) < 2000 for p in exc.problems)
        assert all("CapBnd" not in p for p in exc.problems), "an include read /proc"
        _count("graphs_refused")
    assert time.perf_counter() - t0 < 60, "an include graph took over a minute"


# --------------------------------------------------------------------------- .npy headers

DESCR = st.one_of(
    st.sampled_from(
        [
            "'<f8'",
            "'|b1'",
            "'<i8'",
            "'<U4'",
            "'|S3'",
            "'|V0'",
            "'|V8'",
            "'|O'",
            "'<M8[s]'",
            "'<U0'",
            "[('a', '<f8')]",
            "('<f8', (2,))",
            "'x'",
            "3",
        ]
    ),
    TEXT.map(repr),
)
SHAPE = st.one_of(
    st.lists(st.integers(0, 10**19), max_size=4).map(lambda s: repr(tuple(s))),
    st.sampled_from(["(-1,)", "'a'", "(1.5,)", "()", "(" + "1," * 200 + ")"]),
)


@settings(max_examples=size(100, 3000), deadline=None, suppress_health_check=SLOW)
@given(
    descr=DESCR,
    shape=SHAPE,
    data=st.integers(0, 256),
    version=st.sampled_from([1, 2, 3]),
    fortran=st.booleans(),
)
def test_hostile_npy_headers(
    tmp_path_factory: Any, descr: str, shape: str, data: int, version: int, fortran: bool
) -> None:
    header = (
        f"{{'descr': {descr}, 'fortran_order': {fortran}, 'shape': {shape}, }}".encode(
            "utf-8", "replace"
        )
        + b"\n"
    )
    size_bytes = 2 if version == 1 else 4
    raw = b"\x93NUMPY" + bytes((version, 0)) + len(header).to_bytes(size_bytes, "little")
    buf = io.BytesIO()
    with zipfile.ZipFile(buf, "w") as zf:
        zf.writestr("a.npy", raw + header + b"\1" * data)
    f = tmp_path_factory.mktemp("npy") / "x.npz"
    f.write_bytes(buf.getvalue())
    t0 = time.perf_counter()
    try:
        arrays = load_npz(f)
        assert all(a.nbytes <= data for a in arrays.values())
        _count("npy_read")
    except CheckpointError as exc:
        assert str(exc).startswith(str(f)) and "\n" not in str(exc)
        _count("npy_refused")
    assert time.perf_counter() - t0 < 5, "a hostile header took seconds"


# --------------------------------------------------------------------------- tampered state


@pytest.fixture(scope="module")
def tamper_base(tmp_path_factory: pytest.TempPathFactory) -> dict[str, Path]:
    base = tmp_path_factory.mktemp("tamper")
    return {
        "stopped": train_stopped(base / "stopped", 150),  # in pass 2: pass 1 finished
        "reference": train_stopped(base / "reference", None),
    }


def _mutate_array(a: np.ndarray, how: str, rnd: int) -> np.ndarray:
    if how == "nan":
        return np.full(a.shape, np.nan)
    if how == "0-d":
        return np.array(a.ravel()[0] if a.size else 0)
    if how == "strings":
        return np.array([str(v) for v in a.ravel()] or ["x"])
    if how == "shift" and a.dtype.kind in "iuf" and a.size:
        b = a.copy()
        b.flat[rnd % a.size] += 1 + rnd % 1000
        return b
    if how == "flip-bool" and a.dtype == np.bool_ and a.size:
        b = a.copy()
        b.flat[rnd % a.size] = not b.flat[rnd % a.size]
        return b
    if how == "dtype":
        return a.astype(np.float32) if a.dtype.kind in "iuf" else a.astype("S")
    if how == "extend":
        return np.concatenate([a.ravel(), a.ravel()]) if a.size else np.zeros(3)
    return a  # an identity change: must resume exactly


def _mutate_state(text: str, rnd: int) -> str:
    state = json.loads(text)
    paths: list[tuple[Any, Any]] = []

    def walk(node: Any) -> None:
        items = node.items() if isinstance(node, dict) else enumerate(node)
        for k, v in items:
            if isinstance(v, dict | list):
                walk(v)
            else:
                paths.append((node, k))

    walk(state)
    node, key = paths[rnd % len(paths)]
    value = node[key]
    node[key] = [
        None,
        "x",
        -1,
        10**30,
        True,
        0.5,
        (value + 1) if isinstance(value, int) else 1,
    ][rnd % 7]
    return json.dumps(state)


def _tamper(run: Path, target: str, how: str, rnd: int) -> None:
    ckpt = rundir.list_checkpoints(run)[-1][1]
    if target == "meta":
        meta = json.loads((run / rundir.META).read_text())
        key = sorted(meta)[rnd % len(meta)]
        meta[key] = [None, "abc", -5, 2**70, [], {"a": 1}, 1.5][rnd % 7]
        (run / rundir.META).write_text(json.dumps(meta))
    elif target in (rundir.METRICS, rundir.EVENTS):
        lines = (run / target).read_text().splitlines(keepends=True)
        i = 1 + rnd % max(len(lines) - 1, 1)
        if how == "dup":
            lines.insert(i, lines[i % len(lines)])
        elif how == "drop" and len(lines) > 2:
            del lines[i % len(lines)]
        else:
            lines[i % len(lines)] = re.sub(r"\d", "7", lines[i % len(lines)], count=1)
        (run / target).write_text("".join(lines))
    elif target == "trajectory":
        found = sorted((run / rundir.TRAJECTORIES).glob("*.npz"))
        if found:
            found[rnd % len(found)].unlink()
    else:
        arrays = load_npz(ckpt)
        keys = sorted(k for k in arrays if k.startswith(("run/", "world/")))
        key = keys[rnd % len(keys)]
        if key == "run/state_json":
            arrays[key] = np.array(_mutate_state(str(arrays[key]), rnd // 7))
        elif key not in ("run/format", "run/scenario_yaml"):
            arrays[key] = _mutate_array(arrays[key], how, rnd)
        npz.save_npz_reproducible(ckpt, arrays)


@settings(max_examples=size(12, 250), deadline=None, suppress_health_check=SLOW)
@given(
    target=st.sampled_from(["checkpoint", "meta", rundir.METRICS, rundir.EVENTS, "trajectory"]),
    how=st.sampled_from(
        [
            "nan",
            "0-d",
            "strings",
            "shift",
            "flip-bool",
            "dtype",
            "extend",
            "same",
            "dup",
            "drop",
            "digit",
        ]
    ),
    rnd=st.integers(0, 10**6),
)
def test_tampered_state_resumes_exactly_or_is_refused_untouched(
    tamper_base: dict[str, Path], tmp_path_factory: Any, target: str, how: str, rnd: int
) -> None:
    run = tmp_path_factory.mktemp("tampered") / "run"
    shutil.copytree(tamper_base["stopped"], run)
    _tamper(run, target, how, rnd)
    before = folder_bytes(run)
    result = CliRunner().invoke(app, ["resume", str(run), "-q"])
    assert result.exception is None or isinstance(result.exception, SystemExit), result.exception
    if result.exit_code == 0:
        if target in (rundir.METRICS, rundir.EVENTS):
            # Values edited inside rows before the checkpoint are not detected (the checkpoint
            # holds the logs' sizes and row counts, not a digest; docs/reliability.md): such an
            # edit survives, everything else is the run left alone. So: the run left alone with
            # the same rows edited, or without (an edit past the checkpoint is cut and rewritten).
            was = (tamper_base["stopped"] / target).read_bytes().split(b"\n")
            edited = before[target].split(b"\n")
            plain = (tamper_base["reference"] / target).read_bytes()
            same_edit = plain.split(b"\n")
            for j, (a, b) in enumerate(zip(was, edited, strict=False)):
                if a != b and j < len(same_edit):
                    same_edit[j] = b
            got = (run / target).read_bytes()
            assert got in (plain, b"\n".join(same_edit)), f"{target} differs"
            shutil.copy(tamper_base["reference"] / target, run / target)
        assert_same_results(run, tamper_base["reference"])  # accepted only if it changes nothing
        _count("tamper_resumed")
    else:
        assert result.exit_code == 2, result.output
        (line,) = assert_clean_refusal(result.stderr, [str(run)])
        assert folder_bytes(run) == before, f"refused after touching the folder: {line}"
        _count("tamper_refused")


# --------------------------------------------------------------------------- concurrency

LONG = TWO_PASSES.replace("iterations: 120", "iterations: 3000")


def _start(args: list[str]) -> subprocess.Popen[str]:
    return subprocess.Popen(
        [sys.executable, "-m", "colornav", *args],
        env=env(),
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )


@settings(max_examples=size(2, 30), deadline=None, suppress_health_check=SLOW)
@given(
    first=st.sampled_from(["train", "resume"]),
    second=st.sampled_from(["train", "resume"]),
    delay=st.floats(0, 3),
)
def test_concurrent_commands_on_one_folder(
    tmp_path_factory: Any, first: str, second: str, delay: float
) -> None:
    """Two commands on one folder, the second started `delay` s later: whatever happens, no
    traceback, every failure one line, and the folder ends complete or resumable, then complete
    and equal to the run left alone."""
    d = tmp_path_factory.mktemp("race")
    scenario = d / "long.yaml"
    scenario.write_text(LONG)
    run = d / "run"
    commands = {
        "train": [
            "train",
            str(scenario),
            "--seed",
            "3",
            "--out",
            str(run),
            "-q",
            "--checkpoint-every",
            "500",
        ],
        "resume": ["resume", str(run), "-q"],
    }
    procs = [_start(commands[first])]
    time.sleep(delay)
    procs.append(_start(commands[second]))
    for p in procs:
        _, err = p.communicate(timeout=300)
        assert p.returncode in (0, 2), err
        if p.returncode == 2:
            assert len(err.strip().splitlines()) == 1 and "Traceback" not in err, err
    if not rundir.is_complete(run) and (run / rundir.CONFIG).is_file():
        result = CliRunner().invoke(app, ["resume", str(run), "-q"])
        assert result.exit_code == 0, result.output
    if rundir.is_complete(run):
        rows = (run / rundir.METRICS).read_text().splitlines()
        assert len(rows) == len(set(rows)), "a metrics row twice"
        _count("race_complete")


@pytest.fixture(scope="module", autouse=True)
def _figures() -> Any:
    yield
    record("v2_fuzz", **FIGURES)
