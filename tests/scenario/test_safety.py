"""Reading YAML safely: syntax errors, odd documents, tags that must never run, alias bombs."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import pytest

from colornav.scenario import ScenarioError, load_scenario, yamlsafe
from colornav.scenario.yamlsafe import MAX_BYTES, MAX_NODES, read_yaml
from tests.helpers.scenario import BASE, edit, one_problem, problems


@pytest.mark.parametrize("text", ["", "\n\n", "# only a comment\n", "---\n"])
def test_empty_documents(text: str) -> None:
    assert (
        one_problem(text) == "x.yaml:1: empty file: expected a mapping (name, classes, curriculum)"
    )


def test_yaml_syntax_error_names_the_line() -> None:
    text = edit("iterations: 100", "iterations: [100")
    assert one_problem(text).startswith("x.yaml:8: YAML syntax error: ")
    text = edit("    start:", "  start:")  # a bad indent
    assert one_problem(text).startswith("x.yaml:8: YAML syntax error: ")


@pytest.mark.parametrize(
    ("text", "what"), [("- a\n- b\n", "a list"), ("hello\n", "a string"), ("42\n", "a number")]
)
def test_document_must_be_a_mapping(text: str, what: str) -> None:
    assert one_problem(text) == (
        f"x.yaml:1: the document must be a mapping (name, classes, curriculum), got {what}"
    )


def test_multiple_documents() -> None:
    assert one_problem(BASE + "---\nname: other\n") == (
        "x.yaml:16: more than one YAML document (---); a scenario is one document"
    )


def test_duplicate_keys_and_non_string_keys() -> None:
    text = edit("    iterations: 100", "    iterations: 100\n    iterations: 200")
    assert one_problem(text) == (
        "x.yaml:8: curriculum[0].iterations: duplicate key 'iterations' (first at line 7)"
    )
    text = edit("  food: {hue", "  1: {hue")
    assert one_problem(text) == (
        "x.yaml:4: classes: key 1 is not a string (quote it if you mean text)"
    )


def test_python_tags_are_refused_and_never_run(tmp_path: Path) -> None:
    marker = tmp_path / "pwned"
    text = edit("name: t", f"name: !!python/object/apply:builtins.open [{str(marker)!r}, 'w']")
    assert (
        one_problem(text)
        == "x.yaml:1: name: unsupported YAML tag '!!python/object/apply:builtins.open'"
    )
    assert not marker.exists()
    for tag in (
        "!!python/object:os.system {}",
        "!!python/name:os.system ''",
        "!custom 3",
        "!!binary aGVsbG8=",
        "!!timestamp 2001-12-14",
        "!!set {a: null}",
    ):
        found = problems(edit("name: t", f"name: {tag}"))
        assert found == [f"x.yaml:1: name: unsupported YAML tag '{tag.split()[0]}'"]


def test_billion_laughs_is_refused_quickly(monkeypatch: pytest.MonkeyPatch) -> None:
    lines = ["a0: &a0 [lol, lol, lol, lol, lol, lol, lol, lol, lol]"]
    for i in range(1, 10):
        refs = ", ".join([f"*a{i - 1}"] * 9)
        lines.append(f"a{i}: &a{i} [{refs}]")
    text = "\n".join(lines) + "\nname: t\n"
    # "Quickly" without a clock: the work is counted. The document writes 113 node references
    # (the root, 11 keys and 11 values, 10 lists of 9 items); expanded, it would hold more than
    # 9**10 values. The sizing must visit each reference at most once (it is memoised on the
    # shared alias nodes) and nothing may be built from the document.
    calls = {"sized": 0, "built": 0}
    sized, built = yamlsafe._expanded_size, yamlsafe._Walker.value

    def counted_size(*args: Any) -> int:
        calls["sized"] += 1
        if calls["sized"] > 113:  # fail here rather than run for hours
            raise AssertionError("a node reference was sized twice: the expansion is not linear")
        return sized(*args)

    def counted_value(*args: Any) -> Any:
        calls["built"] += 1
        return built(*args)

    monkeypatch.setattr(yamlsafe, "_expanded_size", counted_size)
    monkeypatch.setattr(yamlsafe._Walker, "value", counted_value)
    found = problems(text)
    assert 0 < calls["sized"] <= 113
    assert calls["built"] == 0
    assert found == [
        f"x.yaml:1: document expands to more than {MAX_NODES} values after aliases "
        "(alias bomb?); refusing to expand it"
    ]


def test_modest_aliases_are_fine() -> None:
    tree = read_yaml("a: &x [1, 2]\nb: [*x, *x]\n")
    assert tree.problems == [] and tree.data == {"a": [1, 2], "b": [[1, 2], [1, 2]]}


def test_recursive_alias_is_refused() -> None:
    assert (
        one_problem("a: &x [1, *x]\n") == "x.yaml:1: recursive YAML alias (a node contains itself)"
    )


def test_deep_nesting_is_refused() -> None:
    assert one_problem("a: " + "[" * 100 + "]" * 100 + "\n") == (
        "x.yaml:1: YAML nested too deeply (limit 64 levels)"
    )
    found = one_problem("a: " + "[" * 5000 + "]" * 5000 + "\n")
    assert found.startswith("x.yaml:") and "nested too deeply" in found


def test_oversized_file_is_refused_before_reading(tmp_path: Path) -> None:
    big = tmp_path / "big.yaml"
    big.write_text(BASE + "#" * MAX_BYTES + "\n")
    with pytest.raises(ScenarioError) as info:
        load_scenario(big)
    assert info.value.problems == [f"{big}: file is larger than 5 MB ({big.stat().st_size} bytes)"]


def test_unreadable_files(tmp_path: Path) -> None:
    with pytest.raises(ScenarioError) as info:
        load_scenario(tmp_path / "missing.yaml")
    assert info.value.problems == [
        f"{tmp_path / 'missing.yaml'}: cannot read: No such file or directory"
    ]
    binary = tmp_path / "bin.yaml"
    binary.write_bytes(b"name: \xff\xfe\n")
    with pytest.raises(ScenarioError) as info:
        load_scenario(binary)
    assert info.value.problems == [f"{binary}: not UTF-8 text (byte 6)"]
    with pytest.raises(ScenarioError) as info:
        load_scenario(tmp_path)
    assert len(info.value.problems) == 1 and info.value.problems[0].startswith(f"{tmp_path}: ")


def test_huge_integers_are_refused_cleanly() -> None:
    found = one_problem(edit("iterations: 100", "iterations: " + "9" * 6000))
    assert found.startswith(
        "x.yaml:7: curriculum[0].iterations: cannot read '99999999999999999999'"
    )


def test_load_reports_the_files_name(tmp_path: Path) -> None:
    f = tmp_path / "s.yaml"
    f.write_text(edit("hue: 0.667", "hue: 7"))
    with pytest.raises(ScenarioError) as info:
        load_scenario(f)
    assert info.value.problems == [f"{f}:3: classes.wall.hue: must be <= 1, got 7"]
    f.write_text(BASE)
    assert load_scenario(f).name == "t"


def test_control_characters_in_user_text_stay_on_one_line() -> None:
    found = one_problem(edit("name: t", 'name: t\n"ro\\nbot": {}'))
    assert found == "x.yaml:2: unknown key 'ro\\nbot' (did you mean 'robot'?)"
