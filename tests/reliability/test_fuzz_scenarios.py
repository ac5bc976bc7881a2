"""Scenario files are untrusted input: fuzz `colornav validate` with mutated shipped scenarios.

Every shipped scenario is a seed. Hypothesis mutates its tree (wrong types, missing and extra keys,
huge and non-finite numbers, degenerate and self-intersecting polygons, deep nesting, unicode) and
then its text (truncation, binary garbage, python tags, alias bombs, BOMs, other encodings). Each
file goes through `colornav validate` (typer's CliRunner) and must give either exit 0, and then a
world and brain that really run, or exit 2 with one line per problem naming the file: never a
traceback, never a hang, never a tag that runs code. The files that could blow up time or memory
run in real subprocesses under a timeout and an address-space limit.
"""

from __future__ import annotations

import copy
import os
import shutil
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import numpy as np
import pytest
import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from typer.testing import CliRunner

from colornav.cli.main import app
from colornav.run.training import new_brain, new_world, seed_streams
from colornav.scenario import ScenarioError, load_scenario
from colornav.scenario.yamlsafe import MAX_BYTES, read_yaml
from tests.helpers import SCENARIOS
from tests.helpers.reliability import assert_clean_refusal, record, run_colornav, size

SEED_FILES = sorted(SCENARIOS.glob("*.yaml"))
SEED_TREES = [read_yaml(p.read_text(encoding="utf-8")).data for p in SEED_FILES]
EXAMPLES = size(150, 3000)
STATS = {"cases": 0, "accepted": 0, "refused": 0}

# --------------------------------------------------------------------------- strategies

NASTY_NUMBERS = [0, -1, 1, 2, -0.0, 1e308, -1e308, 5e-324, 1e-300, 1e6, 1e6 + 1, 2**63, 10**400]
NASTY_TEXT = ["", " ", "wall", "food", "attractive", "nan", ".inf", "∞", "名前", "a" * 200, "\x00"]

scalars = st.one_of(
    st.none(),
    st.booleans(),
    st.integers(-(2**70), 2**70),
    st.floats(allow_nan=True, allow_infinity=True),
    st.sampled_from(NASTY_NUMBERS),
    st.text(max_size=20),
    st.sampled_from(NASTY_TEXT),
)
values = st.one_of(
    scalars,
    st.lists(scalars, max_size=5),
    st.dictionaries(st.text(max_size=8), scalars, max_size=4),
    st.dictionaries(st.integers(), scalars, min_size=1, max_size=2),  # non-string keys
)
coord = st.one_of(
    st.floats(-5, 50), st.sampled_from([float("nan"), float("inf"), -1e308, 1e308, 0.0])
)


def _ring(n: int, cx: float, cy: float, r: float, wiggle: float) -> list[list[float]]:
    """A star of n points around (cx, cy); wiggle > 1 makes it self-intersect."""
    ang = np.linspace(0, 2 * np.pi * wiggle, n, endpoint=False)
    rad = r * (0.6 + 0.4 * np.cos(7 * ang))
    return np.column_stack([cx + rad * np.cos(ang), cy + rad * np.sin(ang)]).tolist()


polygons = st.one_of(
    st.lists(st.lists(coord, min_size=2, max_size=2), max_size=7),
    st.lists(st.lists(coord, max_size=4), max_size=4),  # points of the wrong length
    st.sampled_from(
        [
            [[1, 1], [2, 2], [3, 3]],  # collinear
            [[1, 1], [1, 1], [1, 1]],  # one repeated point
            [[1, 1], [3, 3], [3, 1], [1, 3]],  # bowtie
            [[1, 1], [5, 1], [5, 1 + 1e-12]],  # a sliver of almost no area
            [[1, 1], [5, 1], [5, 1.001], [1, 1.001]],  # very thin, valid
            [[1, 1], [4, 1], [4, 4], [2, 4], [2, 0.5], [1, 4]],  # crosses itself
            "not a list",
            [],
        ]
    ),
    st.builds(
        _ring,
        st.integers(3, 3000),
        st.floats(3, 30),
        st.floats(1, 15),
        st.floats(1, 2),
        st.floats(0.5, 1.5),
    ),  # many vertices
)


def _paths(node: Any, here: tuple[Any, ...] = ()) -> list[tuple[Any, ...]]:
    out = [here]
    if isinstance(node, dict):
        for k, v in node.items():
            out += _paths(v, here + (k,))
    elif isinstance(node, list):
        for i, v in enumerate(node):
            out += _paths(v, here + (i,))
    return out


def _parent(tree: Any, path: tuple[Any, ...]) -> Any:
    for p in path[:-1]:
        tree = tree[p]
    return tree


def _nest(depth: int, leaf: Any, as_map: bool) -> Any:
    for _ in range(depth):
        leaf = {"k": leaf} if as_map else [leaf]
    return leaf


tree_ops = st.lists(
    st.one_of(
        st.tuples(st.just("replace"), st.integers(0, 10**6), values),
        st.tuples(st.just("delete"), st.integers(0, 10**6), st.none()),
        st.tuples(st.just("extra"), st.integers(0, 10**6), st.tuples(st.text(max_size=12), values)),
        st.tuples(st.just("polygon"), st.integers(0, 10**6), polygons),
        st.tuples(
            st.just("nest"),
            st.integers(0, 10**6),
            st.tuples(st.integers(1, 120), st.booleans()),
        ),
    ),
    min_size=1,
    max_size=4,
)


def mutate_tree(tree: Any, ops: list[tuple[str, int, Any]]) -> Any:
    tree = copy.deepcopy(tree)
    for op, pick, arg in ops:
        paths = _paths(tree)
        path = paths[pick % len(paths)]
        if op == "replace" and path:
            _parent(tree, path)[path[-1]] = arg
        elif op == "delete" and path:
            parent = _parent(tree, path)
            del parent[path[-1]]
        elif op == "extra":
            maps = [p for p in paths if isinstance(_walk(tree, p), dict)]
            if maps:
                _walk(tree, maps[pick % len(maps)])[arg[0]] = arg[1]
        elif op == "polygon":
            objs = [p for p in paths if isinstance(_walk(tree, p), dict) and "id" in _walk(tree, p)]
            if objs:
                obj = _walk(tree, objs[pick % len(objs)])
                for k in ("circle", "rect"):
                    obj.pop(k, None)
                obj["polygon"] = arg
        elif op == "nest" and path:
            _parent(tree, path)[path[-1]] = _nest(arg[0], _walk(tree, path), arg[1])
    return tree


def _walk(tree: Any, path: tuple[Any, ...]) -> Any:
    for p in path:
        tree = tree[p]
    return tree


TAGS = [
    "!!python/object/apply:builtins.open [{marker!r}, 'w']",
    "!!python/object/apply:os.system ['touch {marker}']",
    "!!python/object/new:builtins.open [{marker!r}, 'w']",
    "!!python/name:os.system",
    "!!binary aGVsbG8=",
    "!custom 3",
    "!!set {{a: null}}",
]


def alias_bomb(levels: int, fan: int) -> str:
    lines = [f"b0: &b0 [{', '.join(['lol'] * fan)}]"]
    for i in range(1, levels):
        lines.append(f"b{i}: &b{i} [{', '.join([f'*b{i - 1}'] * fan)}]")
    return "\n".join(lines) + "\n"


text_ops = st.lists(
    st.one_of(
        st.tuples(st.just("truncate"), st.floats(0, 1), st.none()),
        st.tuples(st.just("insert"), st.floats(0, 1), st.binary(min_size=1, max_size=16)),
        st.tuples(st.just("flip"), st.floats(0, 1), st.integers(0, 255)),
        st.tuples(st.just("tag"), st.floats(0, 1), st.sampled_from(TAGS)),
        st.tuples(
            st.just("bomb"), st.floats(0, 1), st.tuples(st.integers(2, 10), st.integers(2, 12))
        ),
        st.tuples(st.just("bom"), st.floats(0, 1), st.none()),
        st.tuples(st.just("utf16"), st.floats(0, 1), st.none()),
    ),
    max_size=3,
)


def mutate_text(data: bytes, ops: list[tuple[str, float, Any]], marker: Path) -> bytes:
    for op, where, arg in ops:
        at = int(where * len(data))
        if op == "truncate":
            data = data[:at]
        elif op == "insert":
            data = data[:at] + arg + data[at:]
        elif op == "flip" and data:
            at = min(at, len(data) - 1)
            data = data[:at] + bytes([arg]) + data[at + 1 :]
        elif op == "tag":
            # A tagged value replaces the value of some `key: value` line (or is appended).
            tag = arg.format(marker=str(marker)).encode()
            lines = data.split(b"\n")
            keyed = [
                i for i, ln in enumerate(lines) if b": " in ln and not ln.lstrip().startswith(b"#")
            ]
            if keyed:
                i = keyed[at % len(keyed)]
                key = lines[i].split(b": ", 1)[0]
                lines[i] = key + b": " + tag
                data = b"\n".join(lines)
            else:
                data += b"\nevil: " + tag + b"\n"
        elif op == "bomb":
            data = alias_bomb(*arg).encode() + data
        elif op == "bom":
            data = b"\xef\xbb\xbf" + data
        elif op == "utf16":
            data = data.decode("utf-8", "replace").encode("utf-16")
    return data


# --------------------------------------------------------------------------- the fuzz test


@pytest.fixture(scope="module")
def workdir(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A copy of the shipped scenarios (so includes resolve) where mutated files are written."""
    d = tmp_path_factory.mktemp("fuzz")
    for p in SEED_FILES:
        shutil.copy(p, d / p.name)
    return d


def _dump(tree: Any, flow: bool, unicode: bool) -> bytes:
    try:
        text = yaml.safe_dump(tree, default_flow_style=flow, allow_unicode=unicode, sort_keys=False)
    except (yaml.YAMLError, ValueError):  # e.g. an int too long to print
        text = repr(tree)
    return text.encode("utf-8", "surrogatepass")


def _runs(path: Path) -> None:
    """An accepted scenario really runs: every stage's world and the brain take a few steps."""
    s = load_scenario(path)
    brain = new_brain(s, seed_streams(0)[0])
    for stage in s.curriculum[:5]:
        world = new_world(stage, s)
        innate = 0
        for _ in range(3):
            obs = world.sense()
            turn = brain.step(obs.distance, obs.hue, obs.contact, innate)
            innate = world.step(turn).behaviour


@settings(
    max_examples=EXAMPLES,
    # No wall-clock deadline (issue 13: none asserted in a test): under load a valid mutant's
    # run took 12.7 s against the old 10 s. Hangs are what the hostile files below test, each
    # in a subprocess under a timeout.
    deadline=None,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large],
)
@given(
    seed=st.integers(0, len(SEED_TREES) - 1),
    ops=tree_ops,
    raw_ops=text_ops,
    flow=st.booleans(),
    unicode=st.booleans(),
)
def test_mutated_scenarios_are_accepted_or_refused_cleanly(
    workdir: Path,
    seed: int,
    ops: list[tuple[str, int, Any]],
    raw_ops: list[tuple[str, float, Any]],
    flow: bool,
    unicode: bool,
) -> None:
    marker = workdir / "pwned"
    path = workdir / "mutant.yaml"
    data = mutate_text(_dump(mutate_tree(SEED_TREES[seed], ops), flow, unicode), raw_ops, marker)
    path.write_bytes(data)
    result = CliRunner().invoke(app, ["validate", str(path)])
    STATS["cases"] += 1
    assert not marker.exists(), "a YAML tag ran code"
    assert result.exception is None or isinstance(result.exception, SystemExit), result.exception
    assert "Traceback" not in result.output
    assert result.exit_code in (0, 2), (result.exit_code, result.output)
    if result.exit_code == 0:
        STATS["accepted"] += 1
        assert result.stdout.startswith(f"{path}: ok (")
        _runs(path)
        return
    STATS["refused"] += 1
    lines = assert_clean_refusal(result.stderr, [str(path), str(workdir)])
    # One line per problem: exactly the problems the library reports, in order.
    with pytest.raises(ScenarioError) as info:
        load_scenario(path)
    assert lines == info.value.problems


@pytest.fixture(scope="module", autouse=True)
def _figures() -> Iterator[None]:
    yield
    record("fuzz_scenarios", **STATS)


# --------------------------------------------------------------------------- hostile files


def _flat_list(n_bytes: int) -> str:
    n = n_bytes // 2
    return "name: t\nlist: [" + "1," * (n - 10) + "1]\n"


HOSTILE: dict[str, Any] = {
    "billion-laughs": lambda m: alias_bomb(10, 10) + "name: t\n",
    "merge-bomb": lambda m: (
        "a: &a {x: 1, y: 2}\n"
        + "".join(
            f"m{i}: &m{i} {{<<: [{', '.join(['*a' if i == 0 else f'*m{i - 1}'] * 8)}]}}\n"
            for i in range(12)
        )
    ),
    "flat-5mb-list": lambda m: _flat_list(MAX_BYTES - 1000),
    "over-5mb": lambda m: "name: t\n" + "#" * MAX_BYTES + "\n",
    "deep-nesting": lambda m: "a: " + "[" * 200_000 + "]" * 200_000 + "\n",
    "deep-block-nesting": lambda m: (
        "".join(" " * i + f"k{i}:\n" for i in range(900)) + " " * 900 + "v\n"
    ),
    "garbage": lambda m: np.random.default_rng(7).bytes(1 << 20),
    "nul-bytes": lambda m: "name: t\x00\x00\nclasses: {}\n",
    "utf16": lambda m: (SCENARIOS / "tiny.yaml").read_text().encode("utf-16"),
    "python-apply": lambda m: f"name: !!python/object/apply:os.system ['touch {m}']\n",
    "python-open": lambda m: f"name: !!python/object/apply:builtins.open [{str(m)!r}, 'w']\n",
    "python-module": lambda m: "name: !!python/module:os\n",
    "huge-key": lambda m: '? "' + "k" * 1_000_000 + '"\n: 1\nname: t\n',
    "huge-class-name": lambda m: (
        (SCENARIOS / "tiny.yaml")
        .read_text()
        .replace(
            "classes:\n",
            "classes:\n  ? " + "w" * 1_000_000 + "\n  : {hue: 7, behaviour: repulsive}\n",
            1,
        )
    ),
    "include-cycle": lambda m: (
        (SCENARIOS / "tiny.yaml")
        .read_text()
        .replace("curriculum:\n", "curriculum:\n  - include: hostile.yaml\n", 1)
    ),
    "include-dev-zero": lambda m: (
        (SCENARIOS / "tiny.yaml")
        .read_text()
        .replace("curriculum:\n", "curriculum:\n  - include: /dev/zero\n", 1)
    ),
}


@pytest.mark.parametrize("name", sorted(HOSTILE))
def test_hostile_files_are_refused_in_bounded_time_and_memory(tmp_path: Path, name: str) -> None:
    marker = tmp_path / "pwned"
    path = tmp_path / "hostile.yaml"
    content = HOSTILE[name](marker)
    path.write_bytes(content if isinstance(content, bytes) else content.encode("utf-8"))
    done = run_colornav(["validate", str(path)], timeout=60, memory_mb=2048)
    assert not marker.exists(), "a YAML tag ran code"
    assert done.returncode == 2, (done.returncode, done.stderr[-2000:])
    assert_clean_refusal(done.stderr, [str(path)])
    assert done.stdout == ""
    assert done.seconds < 30 and done.max_rss_mb < 1024, (done.seconds, done.max_rss_mb)
    record(
        "hostile_file", case=name, seconds=round(done.seconds, 2), max_rss_mb=round(done.max_rss_mb)
    )


def test_train_refuses_hostile_files_before_creating_anything(tmp_path: Path) -> None:
    marker = tmp_path / "pwned"
    bad = tmp_path / "bad.yaml"
    tiny = (SCENARIOS / "tiny.yaml").read_text()
    cases = [
        tiny.replace("name: tiny", f"name: !!python/object/apply:os.system ['touch {marker}']"),
        tiny.replace("iterations: 200", "iterations: .nan"),
        tiny.replace("classes:", "robot: {sensors: {count: 3}}\nclasses:"),  # brain.window 5 > 3
    ]
    for text in cases:
        bad.write_text(text)
        out = tmp_path / "run"
        done = run_colornav(["train", str(bad), "--out", str(out), "--quiet"], timeout=60)
        assert done.returncode == 2, done.stderr
        assert_clean_refusal(done.stderr, [str(bad)])
        assert not out.exists() and not marker.exists()


@pytest.mark.parametrize(
    "setting",
    [
        "brain=!!python/object/apply:os.system ['echo pwned']",
        "brain.eta=.nan",
        "brain.window=1000",
        "robot.speed=1e400",
        "curriculum[99].iterations=1",
        "curriculum[0].world.objects=*x",
        "name=[[[[",
        "=1",
        "brain={columns: 1000, neurons: 1000}",
    ],
)
def test_hostile_set_overrides_are_refused(tmp_path: Path, setting: str) -> None:
    out = tmp_path / "run"
    result = CliRunner().invoke(
        app, ["train", str(SCENARIOS / "tiny.yaml"), "--out", str(out), "--set", setting, "-q"]
    )
    assert result.exit_code == 2, result.output
    assert result.exception is None or isinstance(result.exception, SystemExit)
    assert "Traceback" not in result.output and result.stderr.strip()
    assert not out.exists()


@pytest.mark.parametrize(
    "args",
    [
        ["--seed", "-1"],
        ["--seed", str(2**64)],
        ["--iterations-scale", "nan"],
        ["--iterations-scale", "inf"],
        ["--iterations-scale", "-1"],
        ["--window", "0"],
        ["--checkpoint-every", "-5"],
    ],
)
def test_hostile_options_are_refused(tmp_path: Path, args: list[str]) -> None:
    out = tmp_path / "run"
    result = CliRunner().invoke(
        app, ["train", str(SCENARIOS / "tiny.yaml"), "--out", str(out), *args]
    )
    assert result.exit_code == 2, result.output
    assert result.exception is None or isinstance(result.exception, SystemExit)
    assert not out.exists()


def test_a_marker_file_proves_the_tag_check_can_fail(tmp_path: Path) -> None:
    # The check `not marker.exists()` is meaningful: PyYAML's unsafe loader does create it.
    marker = tmp_path / "pwned"
    yaml.unsafe_load(f"x: !!python/object/apply:builtins.open [{str(marker)!r}, 'w']")
    assert marker.exists()
    os.unlink(marker)
