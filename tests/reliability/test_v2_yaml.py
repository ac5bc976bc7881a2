"""Issue 14, scenario files: the attacks on the YAML reader, `--set` and includes that broke the
promise of docs/reliability.md (section 4), one test each.

Every case: exit 2, one line per problem naming the file (or `--set PATH`), no traceback, no line
longer than a screen, nothing created; and, where the fix could over-refuse, a valid twin passes.
"""

from __future__ import annotations

import math
import os
from pathlib import Path

import pytest
from typer.testing import CliRunner

from colornav.cli.main import app
from colornav.scenario import ScenarioError, load_scenario, parse_override, parse_scenario
from colornav.scenario.yamlsafe import read_yaml
from colornav.sweep import SweepError, parse_set
from tests.helpers import SCENARIOS
from tests.helpers.reliability import assert_clean_refusal, run_colornav

TINY = (SCENARIOS / "tiny.yaml").read_text(encoding="utf-8")
SHORT = 60  # a problem line echoes at most ~40 characters of user text; the rest is ours
HEAD = "name: top\nclasses:\n  wall: {hue: 0.667, behaviour: repulsive}\ncurriculum:\n"

BAD_TAGGED = [
    "!!bool maybe",
    "!!bool ''",
    "!!int ''",
    "!!int zz",
    "!!int 0b",
    "!!float ''",
    "!!float 1:2:x",
    "!!null x",
]


def _validate(path: Path) -> list[str]:
    result = CliRunner().invoke(app, ["validate", str(path)])
    assert result.exit_code == 2, result.output
    assert result.exception is None or isinstance(result.exception, SystemExit), result.exception
    return assert_clean_refusal(result.stderr, [str(path)])


@pytest.mark.parametrize("value", BAD_TAGGED)
def test_explicit_tags_with_unreadable_values_in_a_file(tmp_path: Path, value: str) -> None:
    f = tmp_path / "s.yaml"
    f.write_text(TINY.replace("classes:", f"brain: {{eta: {value}}}\nclasses:"))
    (line,) = _validate(f)
    assert "brain.eta" in line and "cannot read" in line


@pytest.mark.parametrize("value", BAD_TAGGED)
def test_explicit_tags_with_unreadable_values_through_set(tmp_path: Path, value: str) -> None:
    with pytest.raises(ScenarioError) as info:
        parse_override(f"brain.eta={value}")
    assert info.value.problems[0].startswith("--set brain.eta: cannot read")
    with pytest.raises(SweepError) as sweep:
        parse_set(f"brain.eta=0.1,{value}")
    assert str(sweep.value).startswith("--set brain.eta")
    out = tmp_path / "run"
    result = CliRunner().invoke(
        app,
        ["train", str(SCENARIOS / "tiny.yaml"), "--set", f"brain.eta={value}", "--out", str(out)],
    )
    assert result.exit_code == 2 and not out.exists(), result.output
    assert_clean_refusal(result.stderr, ["--set brain.eta"])


@pytest.mark.parametrize("value", ["!!bool maybe", "[", "!!int ''", "0x" + "f" * 3600])
def test_reproduce_set_uses_the_project_loader(tmp_path: Path, value: str) -> None:
    out = tmp_path / "repro"
    result = CliRunner().invoke(
        app,
        ["reproduce", "--seeds", "1", "--quick", "--out", str(out), "--set", f"brain.eta={value}"],
    )
    assert result.exit_code == 2, result.output
    assert result.exception is None or isinstance(result.exception, SystemExit), result.exception
    (line,) = assert_clean_refusal(result.stderr, ["--set brain.eta"])
    assert len(line) < 200 and not out.exists()


def test_valid_tagged_values_still_read() -> None:
    tree = read_yaml("a: !!bool true\nb: !!int '12'\nc: !!float '0.5'\nd: !!null ''\ne: !!str 7\n")
    assert not tree.problems
    assert tree.data == {"a": True, "b": 12, "c": 0.5, "d": None, "e": "7"}
    assert parse_override("brain.eta=!!float 0.25") == ("brain.eta", 0.25)


@pytest.mark.parametrize(
    "where",
    [
        "hex",  # 3,600 hex digits: converts, but cannot be printed afterwards
        "decimal",  # 5,000 digits: Python refuses to convert it
        "sexagesimal",  # 3,000 groups: OverflowError converting to float
        "key",  # a 5,000-digit int as a mapping key
    ],
)
def test_huge_numbers_anywhere(tmp_path: Path, where: str) -> None:
    text = {
        "hex": TINY.replace("iterations: 200", "iterations: 0x" + "f" * 3600),
        "decimal": TINY.replace("hue: 0.667", "hue: " + "7" * 5000),
        "sexagesimal": TINY.replace("radius: 0.7", "radius: " + ":".join(["1"] * 3000) + ".5"),
        "key": TINY.replace("classes:", "brain: {" + "1" * 5000 + ": 2}\nclasses:"),
    }[where]
    f = tmp_path / "s.yaml"
    f.write_text(text)
    for line in _validate(f):
        assert len(line) < len(str(f)) + 200, line


def test_huge_number_through_set() -> None:
    with pytest.raises(ScenarioError) as info:
        parse_override("seed=0x" + "f" * 3600)
    (line,) = info.value.problems
    assert line.startswith("--set seed: cannot read '0x") and len(line) < 200
    result = CliRunner().invoke(
        app, ["train", str(SCENARIOS / "tiny.yaml"), "--set", "seed=0x" + "f" * 3600]
    )
    assert result.exit_code == 2 and "Traceback" not in result.output


def test_long_but_valid_numbers_still_read() -> None:
    # The length bound (100 characters) is far past every documented bound of the schema.
    tree = read_yaml("a: 0.1000000000000000055511151231257827021181583404541015625\nb: 1_000_000\n")
    assert not tree.problems and tree.data["b"] == 1_000_000
    assert math.isclose(tree.data["a"], 0.1)


def test_an_include_path_with_a_nul_byte(tmp_path: Path) -> None:
    f = tmp_path / "top.yaml"
    f.write_text(HEAD + '  - include: "a\\0b.yaml"\n')
    (line,) = _validate(f)
    assert line == f"{f}:5: curriculum[0].include: the file path contains a NUL byte"


def test_a_1_mb_include_path_is_not_echoed(tmp_path: Path) -> None:
    f = tmp_path / "top.yaml"
    f.write_text(HEAD + "  - include: " + "x" * 1_000_000 + ".yaml\n")
    result = CliRunner().invoke(app, ["validate", str(f)])
    assert result.exit_code == 2
    (line,) = [ln for ln in result.stderr.splitlines() if ln]
    assert "Traceback" not in line and len(line) < len(str(tmp_path)) + 2 * SHORT + 80, line


def _polygon_file(folder: Path, vertices: int = 10_000, digits: int = 4) -> Path:
    pts = ",".join(
        f"[{50 + 40 * math.cos(2 * math.pi * i / vertices):.{digits}f},"
        f"{50 + 40 * math.sin(2 * math.pi * i / vertices):.{digits}f}]"
        for i in range(vertices)
    )
    f = folder / "poly.yaml"
    f.write_text(
        "name: poly\nclasses:\n  wall: {hue: 0.667, behaviour: repulsive}\ncurriculum:\n"
        "  - name: s\n    iterations: 10\n    start: {x: 2, y: 2, heading: 0}\n"
        "    world:\n      size: [100, 100]\n"
        f"      objects:\n        - {{id: p, class: wall, polygon: [{pts}]}}\n"
    )
    return f


def test_the_value_budget_holds_for_the_scenario_as_a_whole(tmp_path: Path) -> None:
    poly = _polygon_file(tmp_path, 5000, 2)  # ~65 KB, 15,000 values: valid on its own
    load_scenario(poly)
    top = tmp_path / "top.yaml"
    top.write_text(HEAD + "  - include: poly.yaml\n" * 70)  # 1.05 million values, 4.6 MB
    with pytest.raises(ScenarioError) as info:
        load_scenario(top)
    assert len(info.value.problems) == 1, info.value.problems
    assert "the scenario with its includes has more than 1000000 values" in info.value.problems[0]


def test_the_byte_budget_holds_for_the_scenario_as_a_whole(tmp_path: Path) -> None:
    # A valid scenario padded with a megabyte of comment: six includes are over 5 MB.
    padded = tmp_path / "padded.yaml"
    stage = TINY[TINY.index("  - name: corridor") :]
    padded.write_text(
        "name: p\nclasses:\n  wall: {hue: 0.667, behaviour: repulsive}\n"
        "  food: {hue: 0.333, behaviour: attractive}\ncurriculum:\n" + stage + "#" * 1_000_000
    )
    top = tmp_path / "top.yaml"
    top.write_text(HEAD + "".join("  - include: padded.yaml\n" for _ in range(6)))
    with pytest.raises(ScenarioError) as info:
        load_scenario(top)
    assert any(
        "the scenario with its includes is larger than 5 MB" in p for p in info.value.problems
    )


@pytest.mark.slow
def test_a_thousand_wide_includes_are_refused_in_bounded_time_and_memory(tmp_path: Path) -> None:
    _polygon_file(tmp_path)
    top = tmp_path / "top.yaml"
    top.write_text(HEAD + "  - include: poly.yaml\n" * 1000)
    done = run_colornav(["validate", str(top)], timeout=120, memory_mb=2048)
    assert done.returncode == 2, done.stderr
    assert_clean_refusal(done.stderr, [str(tmp_path)])
    assert done.max_rss_mb < 1024, done.max_rss_mb


@pytest.mark.parametrize("target", ["/proc/self/status", "/dev/zero", "/sys/kernel/mm", "link"])
def test_an_include_may_not_reach_special_trees(tmp_path: Path, target: str) -> None:
    if target == "link":
        (tmp_path / "link.yaml").symlink_to("/proc/self/status")
        target = "link.yaml"
    f = tmp_path / "top.yaml"
    f.write_text(HEAD + f"  - include: {target}\n")
    (line,) = _validate(f)
    assert "refusing to read a file under /proc, /sys, /dev" in line
    assert "CapBnd" not in line


def test_an_include_of_a_fifo_does_not_block(tmp_path: Path) -> None:
    os.mkfifo(tmp_path / "fifo.yaml")
    f = tmp_path / "top.yaml"
    f.write_text(HEAD + "  - include: fifo.yaml\n")
    done = run_colornav(["validate", str(f)], timeout=60)
    assert done.returncode == 2
    (line,) = assert_clean_refusal(done.stderr, [str(tmp_path)])
    assert "not a regular file" in line


def test_a_file_included_twice_is_still_accepted(tmp_path: Path) -> None:
    (tmp_path / "a.yaml").write_text(TINY)
    twice = TINY.replace("name: corridor", "name: other")
    (tmp_path / "b.yaml").write_text(twice)
    s = parse_scenario(
        HEAD.replace("curriculum:", "  food: {hue: 0.333, behaviour: attractive}\ncurriculum:")
        + "  - include: a.yaml\n  - include: b.yaml\n",
        "top.yaml",
        base_dir=tmp_path,
    )
    assert [st.name for st in s.curriculum] == ["corridor", "other"]
