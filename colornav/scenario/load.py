"""Scenario files: loading, includes, validation with file:line messages (the public API).

    s = load_scenario("scenarios/corridors.yaml")     # or parse_scenario(text, source)
    s.stage("wide-ring").world.objects[0].kind        # -> "polygon"

Every failure is a `ScenarioError` whose `problems` are lines `FILE:LINE: field.path: message`.
The language is documented in docs/scenarios.md; the models live in `colornav.scenario.schema`,
the YAML reader in `colornav.scenario.yamlsafe`, dumping and `--set` overrides in
`colornav.scenario.edit`.
"""

from __future__ import annotations

import os
import typing
from dataclasses import dataclass, field
from pathlib import Path as FsPath
from typing import Any

from pydantic import BaseModel, ValidationError

from colornav.brain.params import BrainParams
from colornav.scenario.errors import Lines, Where, cap, finish, locate, pydantic_problem
from colornav.scenario.schema import (
    MAX_STAGES,
    ClassSpec,
    Path,
    RobotSpec,
    Scenario,
    ScenarioError,
    StageSpec,
    curriculum_problems,
    scenario_problems,
)
from colornav.scenario.yamlsafe import MAX_BYTES, read_yaml

MAX_INCLUDE_DEPTH = 8


def load_scenario(path: str | os.PathLike[str]) -> Scenario:
    """Read, resolve includes in, and validate one scenario file."""
    p = FsPath(path)
    doc = _read_file(p, str(p), (_identity(p),), via="")
    return validate_data(doc.data, doc.lines, str(p))


def parse_scenario(
    text: str, source: str = "<string>", base_dir: str | os.PathLike[str] | None = None
) -> Scenario:
    """Validate scenario YAML `text`; `source` names it in messages, includes resolve from
    `base_dir` (default: the folder of `source` if that is a file, else the current folder)."""
    if base_dir is None:
        base = FsPath(source).parent if FsPath(source).is_file() else FsPath(".")
    else:
        base = FsPath(base_dir)
    doc = _read_text(text, source, base, (), via="")
    return validate_data(doc.data, doc.lines, source)


def validate_data(data: Any, lines: Lines | None = None, source: str = "<data>") -> Scenario:
    """Validate already-parsed data (a dict as in YAML); `lines` maps paths to where they were
    written. Raises ScenarioError with every problem found."""
    scenario, records = check_data(data, lines or {}, source)
    if scenario is None or records:
        raise ScenarioError(finish(records))
    return scenario


Record = tuple[Where, Path, str]


def check_data(data: Any, lines: Lines, source: str) -> tuple[Scenario | None, list[Record]]:
    """(the scenario or None, every problem as (where, path as written, message))."""
    if not isinstance(data, dict):
        what = {list: "a list", str: "a string", bool: "true/false", type(None): "null"}.get(
            type(data), "a number"
        )
        where, _ = locate((), lines, source)
        msg = f"the document must be a mapping (name, classes, curriculum), got {what}"
        return None, [(where, (), msg)]
    records: list[Record] = []
    for path, msg in _lax_number_problems(BrainParams, data.get("brain"), ("brain",)):
        records.append((*locate(path, lines, source), msg))
    try:
        scenario = Scenario.model_validate(data, context={"defer_checks": True, "from_file": True})
    except ValidationError as exc:
        bad: set[Path] = set()
        for err in exc.errors(include_url=False):
            line_path, shown, msg = pydantic_problem(err)
            bad.add(tuple(err["loc"][:2]))
            where, local = locate(line_path, lines, source)
            cut = len(line_path) - len(shown)
            records.append((where, local[: len(local) - cut] if cut else local, msg))
        for path, msg in _partial_problems(data, bad):
            records.append((*locate(path, lines, source), msg))
        return None, records
    for path, msg in scenario_problems(scenario):
        records.append((*locate(path, lines, source), msg))
    return scenario, records


def _partial_problems(data: dict[str, Any], bad: set[Path]) -> list[tuple[Path, str]]:
    """Cross-field problems of the stages that validated, when something else did not, so that
    one run of `validate` reports as much as it can. Uses the robot radius and the classes only
    where those validated too."""
    cur = data.get("curriculum")
    if not isinstance(cur, list):
        return []
    ctx = {"defer_checks": True, "from_file": True}
    radius: float | None = None
    classes: dict[str, ClassSpec] | None = None
    if not any(p[:1] == ("robot",) for p in bad):
        radius = RobotSpec.model_validate(data.get("robot", {}), context=ctx).radius
    if not any(p[:1] == ("classes",) for p in bad) and isinstance(data.get("classes"), dict):
        classes = {k: ClassSpec.model_validate(v, context=ctx) for k, v in data["classes"].items()}
    good = [
        (i, StageSpec.model_validate(item, context=ctx))
        for i, item in enumerate(cur)
        if ("curriculum", i) not in bad and ("curriculum",) not in bad
    ]
    return curriculum_problems(good, radius, classes)


def _lax_number_problems(model: type[BaseModel], data: Any, at: Path) -> list[tuple[Path, str]]:
    """Booleans and strings given for numeric fields of a model that validates laxly.

    `BrainParams` belongs to the brain module and is not strict; in a file `eta: "0.2"` or
    `columns: true` is still a mistake, so it is refused here, where the file is read.
    """
    if not isinstance(data, dict):
        return []
    out = []
    for name, f in model.model_fields.items():
        key = f.alias or name
        value = data.get(key)
        ann = f.annotation
        numeric = ann in (int, float) or set(typing.get_args(ann)) & {int, float}
        if numeric and isinstance(value, bool | str):
            word = "an integer" if ann is int else "a number"
            out.append(
                (
                    at + (key,),
                    f"expected {word}, got {value!r}".replace("True", "true").replace(
                        "False", "false"
                    ),
                )
            )
    return out


@dataclass
class _Doc:
    data: Any
    lines: Lines = field(default_factory=dict)


def _identity(p: FsPath) -> str:
    try:
        return str(p.resolve())
    except OSError:
        return os.path.abspath(p)


def _read_file(p: FsPath, source: str, stack: tuple[str, ...], via: str) -> _Doc:
    def fail(msg: str) -> ScenarioError:
        return ScenarioError([f"{source}: {msg}" + (f" (included from {via})" if via else "")])

    try:
        size = p.stat().st_size
        if size > MAX_BYTES:
            raise fail(f"file is larger than {MAX_BYTES // (1024 * 1024)} MB ({size} bytes)")
        if not p.is_file():
            raise fail("not a regular file")
        raw = p.read_bytes()
    except OSError as exc:
        raise fail(f"cannot read: {exc.strerror or exc}") from None
    try:
        text = raw.decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        raise fail(f"not UTF-8 text (byte {exc.start})") from None
    return _read_text(text, source, p.parent, stack, via)


def _read_text(text: str, source: str, base: FsPath, stack: tuple[str, ...], via: str) -> _Doc:
    tree = read_yaml(text)
    lines = {p: Where(source, ln, p, via) for p, ln in tree.lines.items()}
    if tree.problems:
        raise ScenarioError(
            finish([(Where(source, ln, p, via), p, m) for p, ln, m in tree.problems])
        )
    doc = _Doc(tree.data, lines)
    cur = doc.data.get("curriculum") if isinstance(doc.data, dict) else None
    if isinstance(cur, list) and any(isinstance(it, dict) and "include" in it for it in cur):
        _resolve_includes(doc, source, base, stack, via)
    return doc


def _curriculum_lines(lines: Lines) -> tuple[dict[int, list[tuple[Path, Where]]], Lines]:
    """`lines` split: those of each curriculum item (by index, paths relative to the item), and
    the rest."""
    by_item: dict[int, list[tuple[Path, Where]]] = {}
    rest: Lines = {}
    for p, w in lines.items():
        if len(p) >= 2 and p[0] == "curriculum" and isinstance(p[1], int):
            by_item.setdefault(p[1], []).append((p[2:], w))
        else:
            rest[p] = w
    return by_item, rest


def _unknown_include_keys(
    item: dict[str, Any], here: Path, lines: Lines, source: str
) -> list[tuple[Where, Path, str]]:
    """A problem for each key of the include entry `item` (at `here`) other than `include`."""
    found: list[tuple[Where, Path, str]] = []
    for key in item:
        if key != "include":
            w, loc = locate(here + (key,), lines, source)
            found.append(
                (w, loc[:-1], f"unknown key '{key}': an include entry has only 'include: FILE'")
            )
    return found


def _merge_included_classes(merged: dict[str, Any], sub: _Doc, kept: Lines) -> None:
    """Add the classes of the included `sub` that `merged` lacks, with their line numbers (the
    including file wins where both define a class)."""
    for name, spec in sub.data["classes"].items():
        if name not in merged:
            merged[name] = spec
            for sp, sw in sub.lines.items():
                if sp[:2] == ("classes", name):
                    kept[sp] = sw


def _resolve_includes(
    doc: _Doc, source: str, base: FsPath, stack: tuple[str, ...], via: str
) -> None:
    """Replace every `{include: FILE}` curriculum entry by FILE's (validated) curriculum.

    Classes the including file does not define are taken from the included one; where both define
    a class, the including file wins (so a file can reuse geometry with other colours).
    """
    data, lines = doc.data, doc.lines
    by_item, kept = _curriculum_lines(lines)
    classes = data.get("classes")
    merged_classes = dict(classes) if isinstance(classes, dict) else classes
    curriculum: list[Any] = []
    failed: list[str] = []
    local: list[tuple[Where, Path, str]] = []

    def add(item: Any, item_lines: list[tuple[Path, Where]]) -> None:
        n = len(curriculum)
        curriculum.append(item)
        for rest, w in item_lines:
            kept[("curriculum", n) + rest] = w

    for i, item in enumerate(data["curriculum"]):
        here: Path = ("curriculum", i)
        if not (isinstance(item, dict) and "include" in item):
            add(item, by_item.get(i, []))
            continue
        where, _ = locate(here + ("include",), lines, source)
        local.extend(_unknown_include_keys(item, here, lines, source))
        target = item["include"]
        if not isinstance(target, str) or not target.strip():
            local.append((where, where.local, f"expected a file path, got {target!r}"))
            continue
        fpath = base / target
        ident = _identity(fpath)
        chain = f"{source}:{where.line}" + (f" via {via}" if via else "")
        if ident in stack:
            local.append(
                (
                    where,
                    where.local,
                    f"include cycle: '{target}' is already being "
                    "included (a file may not include itself, directly or not)",
                )
            )
            continue
        if len(stack) >= MAX_INCLUDE_DEPTH:
            local.append((where, where.local, f"includes nested deeper than {MAX_INCLUDE_DEPTH}"))
            continue
        try:
            sub = _read_file(fpath, str(fpath), stack + (ident,), chain)
            validate_data(sub.data, sub.lines, str(fpath))
        except ScenarioError as exc:
            failed.extend(exc.problems)
            continue
        sub_items, _ = _curriculum_lines(sub.lines)
        for k, stage in enumerate(sub.data["curriculum"]):
            add(stage, sub_items.get(k, []))
        if isinstance(merged_classes, dict):
            _merge_included_classes(merged_classes, sub, kept)
        if len(curriculum) > MAX_STAGES:
            local.append((where, where.local, f"more than {MAX_STAGES} stages after includes"))
            break
    if failed or local:
        raise ScenarioError(cap(failed + finish(local)))
    data["curriculum"] = curriculum
    if merged_classes is not None:
        data["classes"] = merged_classes
    doc.lines = kept


# Re-exported here so that `colornav.scenario` is the one import the other modules need.
