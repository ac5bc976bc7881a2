"""`colornav audit` and `colornav sensitivity` (issue 15, items 6 and 7; registered by cli.main).

Thin: parse the options, call `colornav.reproduce.audit.audit` / `.sensitivity.sensitivity`,
print the report's path. Bad input is one line on stderr and exit 2. Both are resumable: a rerun
with the same --out reuses every finished job.
"""

from __future__ import annotations

from pathlib import Path
from typing import NoReturn

import typer

from colornav.cli.options import STUDY_SEEDS_HELP
from colornav.run.training import command_line


def _fail(message: str) -> NoReturn:
    typer.echo(message, err=True)
    raise typer.Exit(2)


def _run(fn: object, out: Path, scheduler: str | None) -> None:
    from colornav.reproduce.plan import ProtocolError

    if out.exists() and not out.is_dir():
        _fail(f"{out}: exists and is not a folder")
    try:
        path = fn()  # type: ignore[operator]
    except ProtocolError as exc:
        _fail("\n".join(exc.problems))
    except ValueError as exc:
        _fail(f"{str(exc).splitlines()[0][:200]}")
    except OSError as exc:
        if exc.filename is None and scheduler is not None:
            _fail(f"--scheduler {scheduler}: cannot connect ({str(exc).splitlines()[0][:80]})")
        _fail(f"{exc.filename or out}: cannot write: {exc.strerror or exc}")
    typer.echo(str(path))


SEEDS_HELP = STUDY_SEEDS_HELP


def audit(
    seeds: str = typer.Option("6", help=SEEDS_HELP),
    out: Path = typer.Option(
        Path("results/audit"),
        help="The study folder (created, or resumed): audit.md, audit.json, audit.csv and "
        "one job folder per decision and seed in OUT/runs.",
    ),
    quick: bool = typer.Option(False, help="Every stage at a tenth of its length (smoke test)."),
    only: str | None = typer.Option(None, help="Only these decisions, e.g. D17,D24."),
    workers: int | None = typer.Option(None, help="Local worker processes \\[default: cores]."),
    scheduler: str | None = typer.Option(None, help="A running Dask cluster, tcp://HOST:8786."),
    quiet: bool = typer.Option(False, "--quiet", "-q", help="No progress bar."),
    protocol: Path | None = typer.Option(
        None, help="Protocol file \\[default: scenarios/reproduce/protocol.yaml]."
    ),
) -> None:
    """Each model decision (D1-D32) left out of the default and added alone to the literal
    preset, paired by seed; write OUT/audit.md, audit.json and audit.csv."""
    from colornav.reproduce.audit import audit as run
    from colornav.reproduce.outcomes import Sweep

    how = Sweep(workers, scheduler, not quiet)
    _run(lambda: run(seeds, out, quick, how, only, protocol, command_line()), out, scheduler)


def sensitivity(
    oat_seeds: str | None = typer.Option(
        None, help="Seeds of the one-at-a-time runs \\[default: 10; --quick 2]: " + SEEDS_HELP
    ),
    lhs_points: int | None = typer.Option(
        None, min=0, max=10_000, help="Latin-hypercube points \\[default: 50; --quick 8]."
    ),
    lhs_seeds: str | None = typer.Option(
        None,
        help="Seeds of every Latin-hypercube point \\[default: 10; --quick 2]: " + SEEDS_HELP,
    ),
    factors: str | None = typer.Option(None, help="Only these OAT factors, e.g. eta,range."),
    out: Path = typer.Option(
        Path("results/sensitivity"),
        help="The study folder (created, or resumed): sensitivity.md, sensitivity.json, the "
        "tables, the tornado figure and one job folder per run in OUT/runs.",
    ),
    quick: bool = typer.Option(
        False, help="Stages at a tenth of their length; smaller default sizes."
    ),
    workers: int | None = typer.Option(None, help="Local worker processes \\[default: cores]."),
    scheduler: str | None = typer.Option(None, help="A running Dask cluster, tcp://HOST:8786."),
    quiet: bool = typer.Option(False, "--quiet", "-q", help="No progress bar."),
    protocol: Path | None = typer.Option(
        None, help="Protocol file \\[default: scenarios/reproduce/protocol.yaml]."
    ),
) -> None:
    """One-at-a-time +-50% of the model's numbers and a Latin hypercube over them; write
    OUT/sensitivity.md, sensitivity.json, oat.csv, lhs.csv and the tornado figure."""
    from colornav.reproduce.outcomes import Sweep
    from colornav.reproduce.sensitivity import QUICK, Size
    from colornav.reproduce.sensitivity import sensitivity as run

    base = QUICK if quick else Size()
    size = Size(
        base.oat_seeds if oat_seeds is None else oat_seeds,
        base.lhs_points if lhs_points is None else lhs_points,
        base.lhs_seeds if lhs_seeds is None else lhs_seeds,
    )
    how = Sweep(workers, scheduler, not quiet)
    _run(lambda: run(size, out, quick, how, protocol, command_line(), factors), out, scheduler)


def register(app: typer.Typer) -> None:
    """Add `audit` and `sensitivity` to the `colornav` app."""
    app.command("audit")(audit)
    app.command("sensitivity")(sensitivity)
