"""A scenario as plain data: dumping (config.yaml of a run), hashing, and `--set` overrides."""

from __future__ import annotations

import hashlib
import json
import re
from collections.abc import Mapping
from typing import Any

import yaml

from colornav.brain.params import switch_preset
from colornav.scenario.errors import Where, field_keys, model_at, unknown_key_message
from colornav.scenario.load import check_data
from colornav.scenario.schema import Path, Scenario, ScenarioError, fmt_path
from colornav.scenario.yamlsafe import read_yaml

_SHAPES = ("polygon", "circle", "rect")


def scenario_to_dict(s: Scenario) -> dict[str, Any]:
    """The resolved scenario (defaults filled in, includes spliced) as plain JSON/YAML data.

    Keys are the file's keys (`class`, not `class_`); an object keeps only its one shape key.
    """
    d: dict[str, Any] = s.model_dump(mode="json", by_alias=True)
    for stage in d["curriculum"]:
        for obj in stage["world"]["objects"]:
            for key in _SHAPES:
                if obj.get(key) is None:
                    obj.pop(key, None)
    return d


def dump_scenario_yaml(s: Scenario) -> str:
    """YAML text that `parse_scenario` turns back into a Scenario equal to `s`."""
    return yaml.safe_dump(
        scenario_to_dict(s), sort_keys=False, default_flow_style=None, allow_unicode=True, width=100
    )


def scenario_hash(s: Scenario) -> str:
    """sha256 (hex) of the canonical JSON of the resolved scenario: equal scenarios, equal hash."""
    text = json.dumps(scenario_to_dict(s), sort_keys=True, separators=(",", ":"), allow_nan=False)
    return hashlib.sha256(text.encode("utf-8")).hexdigest()


def _shown(text: str) -> str:
    """User text as echoed in a problem line: at most 40 characters (a 1 MB path is not)."""
    return text if len(text) <= 40 else text[:37] + "..."


_FIRST = re.compile(r"([A-Za-z0-9_-]+)")
_NEXT = re.compile(r"\.([A-Za-z0-9_-]+)|\[([^\]]+)\]")


def parse_path(text: str) -> Path:
    """'curriculum[0].world.size' -> ('curriculum', 0, 'world', 'size').

    `[N]` indexes a list; `[NAME]` picks the curriculum stage called NAME (or, on a mapping, the
    key NAME), which is how names containing dots are written.
    """
    m = _FIRST.match(text)
    if m is None:
        raise ValueError("bad path syntax (use e.g. curriculum[0].iterations)")
    parts: list[str | int] = [m.group(1)]
    pos = m.end()
    while pos < len(text):
        m = _NEXT.match(text, pos)
        if m is None:
            raise ValueError(
                f"bad path syntax at {_shown(text[pos:])!r} (use e.g. curriculum[0].iterations)"
            )
        if m.group(1) is not None:
            parts.append(m.group(1))
        else:
            inner = m.group(2).strip()
            parts.append(int(inner) if inner.isdigit() else inner)
        pos = m.end()
    return tuple(parts)


def parse_override(text: str) -> tuple[str, Any]:
    """'brain.eta=0.2' -> ('brain.eta', 0.2): the value is read as YAML (safely), so `[40, 30]`,
    `true`, `null` and `"text"` work as in a file. Raises ScenarioError on a malformed item."""
    path, sep, raw = text.partition("=")
    if not sep or not path.strip():
        raise ScenarioError([f"--set {_shown(text)}: expected PATH=VALUE (e.g. brain.eta=0.2)"])
    tree = read_yaml(raw, value=True) if raw.strip() else None
    if tree is None:
        raise ScenarioError([f"--set {_shown(path.strip())}: missing value after '='"])
    if tree.problems:
        raise ScenarioError([f"--set {_shown(path.strip())}: {tree.problems[0][2]}"])
    return path.strip(), tree.data


def apply_overrides(s: Scenario, overrides: Mapping[str, Any]) -> Scenario:
    """A new Scenario with each `path: value` set, re-validated as a whole.

    Raises ScenarioError whose lines start `--set PATH:` for a bad path or a value the schema
    refuses; a problem the overrides cause elsewhere (a start pose now inside a bigger robot)
    names its own field.
    """

    data = scenario_to_dict(s)
    if "brain.preset" in overrides:
        # A dumped brain block lists every field, so renaming its preset alone would change
        # nothing: move the parameters onto the new preset, keeping what the user changed.

        try:
            data["brain"] = switch_preset(s.brain, overrides["brain.preset"]).model_dump(
                mode="json"
            )
        except (ValueError, TypeError) as exc:
            raise ScenarioError([f"--set brain.preset: {exc}"]) from None
    problems: list[str] = []
    paths: dict[str, Path] = {}
    for text, value in overrides.items():
        try:
            path = parse_path(text)
            _set(data, path, value)
        except ValueError as exc:
            problems.append(f"--set {_shown(text)}: {exc}")
            continue
        paths[text] = _resolved(data, path)
    if problems:
        raise ScenarioError(problems)
    scenario, records = check_data(data, {}, "--set")
    if scenario is not None and not records:
        return scenario
    for _, path, msg in records:
        problems.append(_attribute(path, msg, paths))
    raise ScenarioError(list(dict.fromkeys(problems)))


def _attribute(path: Path, msg: str, paths: dict[str, Path]) -> str:
    for text, target in paths.items():
        if target[: len(path)] == path:  # the problem is at the override or above it
            return f"--set {_shown(text)}: {msg}"
        if path[: len(target)] == target:  # inside the value the override set
            return f"--set {_shown(text)}: {fmt_path(path[len(target) :])}: {msg}"
    return f"--set: {fmt_path(path)}: {msg} (after the overrides)"


def _resolved(data: Any, path: Path) -> Path:
    """`path` with stage/class names in list positions replaced by indices."""
    out: list[str | int] = []
    node: Any = data
    for part in path:
        if isinstance(node, list) and isinstance(part, str):
            part = _index_of(node, part, out)
        out.append(part)
        try:
            node = node[part]
        except (KeyError, IndexError, TypeError):
            node = None
    return tuple(out)


def _index_of(items: list[Any], name: str, at: list[str | int]) -> int:
    for i, item in enumerate(items):
        if isinstance(item, dict) and item.get("name") == name:
            return i
    names = [str(it.get("name")) for it in items if isinstance(it, dict)]
    where = fmt_path(tuple(at)) or "list"
    shown = _shown(", ".join(names))
    raise ValueError(f"no item named '{_shown(name)}' in {where} (names: {shown})")


def _set(data: dict[str, Any], path: Path, value: Any) -> None:
    node: Any = data
    done: list[str | int] = []
    for depth, part in enumerate(path):
        last = depth == len(path) - 1
        here = fmt_path(tuple(done)) or "the scenario"
        if isinstance(node, list):
            if isinstance(part, str):
                part = _index_of(node, part, done)
            if not 0 <= part < len(node):
                raise ValueError(f"index {part} out of range: {here} has {len(node)} item(s)")
        elif isinstance(node, dict):
            if isinstance(part, int):
                raise ValueError(f"{here} is a mapping, not a list: use .KEY, not [{part}]")
            model = model_at(tuple(done))
            if model is not None and part not in field_keys(model):
                raise ValueError(unknown_key_message(tuple(done), part))
            if not last and node.get(part) is None:
                node[part] = {}
        else:
            raise ValueError(f"{here} is {_kind(node)}, it has no '{part}'")
        if last:
            node[part] = value
            return
        node = node[part]
        done.append(part)


def _kind(value: Any) -> str:
    if isinstance(value, bool):
        return "true/false"
    if isinstance(value, int | float):
        return "a number"
    return "a string" if isinstance(value, str) else "null"


__all__ = [
    "Where",
    "apply_overrides",
    "dump_scenario_yaml",
    "parse_override",
    "parse_path",
    "scenario_hash",
    "scenario_to_dict",
]
