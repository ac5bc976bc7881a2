"""Turning pydantic errors and check results into `FILE:LINE: field.path: message` lines.

The loader keeps, for every path of the (include-resolved) data, where it was written: a `Where`
(file, line, the path as written in that file, and the include chain that brought it in). A problem
on a path that was not written (a missing key, a default) takes the nearest written ancestor.
"""

from __future__ import annotations

import math
import types
import typing
from dataclasses import dataclass
from typing import Any

from pydantic import BaseModel

from colornav.scenario.schema import NAME_RULE, Path, Scenario, fmt_path, suggest

MAX_PROBLEMS = 50


@dataclass(frozen=True)
class Where:
    source: str
    line: int  # 1-based; 0 when there is no line (a file that cannot be read)
    local: Path  # the path as written in `source` (differs from the resolved path after include)
    via: str = ""  # "paper.yaml:7" when the value came in through an include


Lines = dict[Path, Where]


def locate(path: Path, lines: Lines, source: str) -> tuple[Where, Path]:
    """(where the nearest written ancestor of `path` is, `path` as written in that file)."""
    for n in range(len(path), -1, -1):
        where = lines.get(path[:n])
        if where is not None:
            return where, where.local + path[n:]
    return Where(source, 0, ()), path


def format_problem(where: Where, local: Path, message: str) -> str:
    head = f"{where.source}:{where.line}:" if where.line > 0 else f"{where.source}:"
    # Keys are user text: a 1 MB key is shown by its start, so a problem stays a readable line.
    short = tuple(k[:37] + "..." if isinstance(k, str) and len(k) > 40 else k for k in local)
    field = fmt_path(short)
    via = f" (included from {where.via})" if where.via else ""
    return f"{head} {field + ': ' if field else ''}{message}{via}"


def finish(records: list[tuple[Where, Path, str]]) -> list[str]:
    """Sorted, de-duplicated, capped problem lines."""
    order = {w.source: i for i, w in enumerate(dict.fromkeys(r[0] for r in records))}
    records = sorted(records, key=lambda r: (order[r[0].source], r[0].line))
    return cap(list(dict.fromkeys(format_problem(*r) for r in records)))


def cap(lines: list[str]) -> list[str]:
    """At most MAX_PROBLEMS lines, plus one saying how many were left out."""
    if len(lines) <= MAX_PROBLEMS:
        return lines
    return lines[:MAX_PROBLEMS] + [f"... and {len(lines) - MAX_PROBLEMS} more problem(s)"]


def describe(value: Any) -> str:
    """A short rendering of a user's value for 'got ...'."""
    if isinstance(value, dict):
        return "a mapping"
    if isinstance(value, list | tuple):
        return f"a list of {len(value)}"
    if value is None:
        return "null"
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float) and not math.isfinite(value):
        return ".nan" if math.isnan(value) else (".inf" if value > 0 else "-.inf")
    text = repr(value)
    return text if len(text) <= 40 else text[:37] + "..."


def _unwrap(t: Any) -> Any:
    while True:
        origin = typing.get_origin(t)
        if origin is typing.Annotated:
            t = typing.get_args(t)[0]
        elif origin in (typing.Union, types.UnionType):
            args = [a for a in typing.get_args(t) if a is not type(None)]
            if len(args) != 1:
                return t
            t = args[0]
        else:
            return t


def field_keys(model: type[BaseModel]) -> list[str]:
    """The keys a model accepts in a file (aliases where set: `class`, not `class_`)."""
    return [f.alias or name for name, f in model.model_fields.items()]


def model_at(path: Path, root: type[BaseModel] = Scenario) -> type[BaseModel] | None:
    """The model class that validates the value at `path`, if that value is a model."""
    t: Any = root
    for part in path:
        t = _unwrap(t)
        if isinstance(t, type) and issubclass(t, BaseModel):
            fields = {(f.alias or n): f for n, f in t.model_fields.items()}
            if part not in fields:
                return None
            t = fields[part].annotation
            continue
        origin, args = typing.get_origin(t), typing.get_args(t)
        if origin is list and isinstance(part, int):
            t = args[0]
        elif origin is dict and isinstance(part, str):
            t = args[1]
        elif origin is tuple and isinstance(part, int) and part < len(args):
            t = args[part]
        else:
            return None
    t = _unwrap(t)
    return t if isinstance(t, type) and issubclass(t, BaseModel) else None


def unknown_key_message(parent: Path, key: str, root: type[BaseModel] = Scenario) -> str:
    model = model_at(parent, root)
    hint = suggest(key, field_keys(model)) if model is not None else ""
    shown = key if len(key) <= 40 else key[:37] + "..."  # a 1 MB key is not echoed in full
    return f"unknown key '{shown}'{hint}"


_TYPE_WORDS = {
    "int_type": "an integer",
    "int_from_float": "an integer",
    "int_parsing": "an integer",
    "float_type": "a number",
    "float_parsing": "a number",
    "string_type": "a string",
    "bool_type": "true or false",
    "bool_parsing": "true or false",
    "list_type": "a list",
    "tuple_type": "a list",
    "dict_type": "a mapping",
    "model_type": "a mapping",
    "model_attributes_type": "a mapping",
}


def pydantic_problem(err: Any) -> tuple[Path, Path, str]:
    """(path whose line to report, path to show, message) for one `ValidationError.errors()` item.

    The two paths differ for an unknown key: the line is the key's, the field shown is its parent.
    """
    path, msg = _problem(err)
    if err["type"] == "extra_forbidden":
        return path + (err["loc"][-1],), path, msg
    return path, path, msg


def _problem(err: Any) -> tuple[Path, str]:
    loc: Path = tuple(p for p in err["loc"] if isinstance(p, int | str))
    kind: str = err["type"]
    ctx: dict[str, Any] = err.get("ctx") or {}
    got = describe(err.get("input"))
    if loc and loc[-1] == "[key]":  # a dict key failed its constraint
        return loc[:-1], f"name {describe(str(loc[-2]))} is not valid: use {NAME_RULE}"
    if kind == "extra_forbidden":
        return loc[:-1], unknown_key_message(loc[:-1], str(loc[-1]))
    if kind == "missing" and loc and isinstance(loc[-1], int):  # a tuple [x, y] too short
        return loc[:-1], _length_message(loc[:-1], "too_short", ctx, err.get("input"))
    if kind == "missing":
        return loc, "required key missing"
    if kind in _TYPE_WORDS:
        return loc, f"expected {_TYPE_WORDS[kind]}, got {got}"
    if kind == "finite_number":
        return loc, f"must be a finite number, got {got}"
    bounds = {
        "greater_than": ("> ", "gt"),
        "greater_than_equal": (">= ", "ge"),
        "less_than": ("< ", "lt"),
        "less_than_equal": ("<= ", "le"),
    }
    if kind in bounds:
        op, key = bounds[kind]
        return loc, f"must be {op}{_number(ctx.get(key))}, got {got}{_hue_hint(loc, err)}"
    if kind == "literal_error":
        value = err.get("input")
        choices = [
            c.strip().strip("'")
            for c in str(ctx.get("expected", "")).replace(" or ", ",").split(",")
        ]
        hint = suggest(value, choices) if isinstance(value, str) else ""
        return loc, f"must be {ctx.get('expected')}, got {got}{hint}"
    if kind == "string_pattern_mismatch":
        return loc, f"{got} is not valid: use {NAME_RULE}"
    if kind == "string_too_short":
        return loc, "must not be empty"
    if kind == "string_too_long":
        return loc, f"is too long: at most {ctx.get('max_length')} characters"
    if kind in ("too_short", "too_long"):
        return loc, _length_message(loc, kind, ctx, err.get("input"))
    if kind == "value_error":
        return loc, str(ctx.get("error", err["msg"]))
    msg = str(err["msg"])
    return loc, msg[:1].lower() + msg[1:] + f" (got {got})"


def _hue_hint(loc: Path, err: Any) -> str:
    """A class hue of 10 to 360 reads as degrees (60 for yellow): suggest degrees / 360. Below
    10 (1.5, 7) a slip is likelier than degrees, so no guess is offered."""
    value = err.get("input")
    if not (loc and loc[0] == "classes" and loc[-1] == "hue"):
        return ""
    if isinstance(value, bool) or not isinstance(value, int | float) or not 10 <= value <= 360:
        return ""
    deg = _number(value)
    circle = f"{deg} degrees is {deg}/360 = {value / 360:.3f}"
    return f" (hues are fractions of the colour circle: {circle})"


def _number(x: Any) -> str:
    if isinstance(x, float) and x.is_integer() and abs(x) < 1e16:
        return str(int(x))
    return str(x)


def _length_message(loc: Path, kind: str, ctx: dict[str, Any], value: Any) -> str:
    n = len(value) if isinstance(value, list | tuple | dict | str) else ctx.get("actual_length")
    point = loc and (loc[-1] in ("size", "center", "min", "max") or isinstance(loc[-1], int))
    if isinstance(value, list | tuple) and point:
        return f"expected a list of 2 numbers [x, y], got a list of {n}"
    if kind == "too_short":
        if loc == ("curriculum",):
            return "is empty: needs at least one stage"
        if loc == ("classes",):
            return "is empty: define at least one class"
        return f"needs at least {ctx.get('min_length')} item(s), got {n}"
    return f"has {n} items; at most {ctx.get('max_length')} allowed"
