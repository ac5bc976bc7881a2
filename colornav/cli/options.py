"""Options shared by several commands (issue 17 item 7): one wording, one check each.

- `--seeds`: every command reads it with `colornav.sweep.parse_seeds` (the studies through
  `colornav.reproduce.plan.resolve_seeds`, which adds the protocol's set names and its N);
- `--iterations-scale`: every stage's iterations times the factor, as in `train`;
- `grouped`: a command whose options are many takes some of them as one NamedTuple, so its
  function keeps a short argument list (ruff's PLR0913) while typer still sees every option.
"""

from __future__ import annotations

import functools
import inspect
import math
from collections.abc import Callable
from typing import Any, NoReturn

import typer

SEEDS_HELP = "Seeds: N (0..N-1), A:B (A..B-1) or a comma list: 0,3,7 or 0:5,9."
STUDY_SEEDS_HELP = (
    "tuning, confirmation, N (the first N tuning seeds), A:B (A..B-1) or a comma list: "
    "0,3,7 or 0:5,9."
)
ITERATIONS_SCALE_HELP = "Multiply every stage's iterations (e.g. 0.1: quick run)."


def fail(message: str) -> NoReturn:
    """One line on stderr, exit 2 (bad input)."""
    typer.echo(message, err=True)
    raise typer.Exit(2)


def seed_list(text: str, option: str = "--seeds") -> list[int]:
    """--seeds as every command reads it (colornav.sweep.parse_seeds); one line and exit 2 if
    it is bad."""
    from colornav.sweep import SeedsError, parse_seeds

    try:
        return parse_seeds(text, option)
    except SeedsError as exc:
        fail(str(exc))


def check_scale(value: float) -> float:
    """--iterations-scale: a finite number > 0 (nan refused too), else one line and exit 2."""
    if not (value > 0 and math.isfinite(value)):
        fail(f"--iterations-scale: must be a finite number > 0 (got {value})")
    return value


def grouped(
    name: str, group: type[Any], options: dict[str, tuple[Any, Any]]
) -> Callable[[Callable[..., Any]], Callable[..., Any]]:
    """Decorate a command: `options` ({field: (type, typer.Option(...))}, in `group`'s field
    order) become options of the command, and the function receives them as one `group`
    instance in its parameter `name`."""

    def wrap(fn: Callable[..., Any]) -> Callable[..., Any]:
        sig = inspect.signature(fn, eval_str=True)
        kept = [p for p in sig.parameters.values() if p.name != name]
        extra = [
            inspect.Parameter(k, inspect.Parameter.KEYWORD_ONLY, default=opt, annotation=kind)
            for k, (kind, opt) in options.items()
        ]

        @functools.wraps(fn)
        def command(**kwargs: Any) -> Any:
            values = group(*(kwargs.pop(k) for k in options))
            return fn(**kwargs, **{name: values})

        # typer reads the parameters from the signature and the types from the annotations
        command.__signature__ = sig.replace(parameters=[*kept, *extra])  # type: ignore[attr-defined]
        hints = {k: v for k, v in fn.__annotations__.items() if k != name}
        command.__annotations__ = {**hints, **{k: kind for k, (kind, _) in options.items()}}
        return command

    return wrap
