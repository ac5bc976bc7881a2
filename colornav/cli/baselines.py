"""`colornav baseline`, `baseline-summary` and `plot-baselines` (registered by colornav.cli).

Thin wrappers: parse options, call colornav.baselines.compare / colornav.plotting.baselines, and
turn expected failures into one line on stderr and exit 2. Heavy imports (gymnasium, the world,
Stable-Baselines3) happen only when a command runs.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any, NoReturn

import typer

from colornav.baselines.curves import Targets
from colornav.baselines.summary import SUMMARY_JSON, summarise
from colornav.baselines.table import format_blocks, format_table
from colornav.cli.options import SEEDS_HELP, check_scale, grouped
from colornav.cli.options import seed_list as seed_list_of
from colornav.run import board
from colornav.run.context import scale_iterations
from colornav.run.rundir import RunDirError, is_complete, read_csv, read_json
from colornav.run.training import command_line
from colornav.scenario import Scenario, ScenarioError, load_scenario
from colornav.scenario.yamlsafe import read_yaml
from colornav.store.npz import CheckpointError

EXIT_BAD_INPUT = 2
EXIT_INTERRUPTED = 130
DEFAULT_AGENTS = ("paper", "random", "braitenberg")


def _fail(message: str) -> NoReturn:
    typer.echo(message, err=True)
    raise typer.Exit(EXIT_BAD_INPUT)


def _pairs(items: list[str], option: str) -> dict[str, Any]:
    """KEY=VALUE items, values read as YAML through the project's loader: 0.01, 1024, true."""
    out: dict[str, Any] = {}
    for item in items:
        key, sep, text = item.partition("=")
        if not sep or not key.strip():
            _fail(f"{option} {item[:40]}: expected KEY=VALUE")
        tree = read_yaml(text, value=True)
        if tree.problems:
            _fail(f"{option} {key.strip()[:40]}: {tree.problems[0][2]}")
        out[key.strip()] = tree.data
    return out


def stages_left_out(scenario: Scenario, steps: int) -> list[str]:
    """The stages of the curriculum walk that `steps` steps never reach, episodes at full
    length (an episode that ends early, every target captured, only brings stages nearer)."""
    start, reached = 0, set()
    for st in scenario.curriculum:
        for _ in range(st.repeat):
            if start < steps:
                reached.add(st.name)
            start += st.iterations
    return [st.name for st in scenario.curriculum if st.name not in reached]


def _warn_left_out(sc: Scenario, steps: int, stage: str | None) -> None:
    """One warning line naming the stages `steps` never reach (their figures would be empty)."""
    left_out = stages_left_out(sc, steps) if stage is None else []
    if left_out:
        need = sum(st.iterations * st.repeat for st in sc.curriculum)
        typer.echo(
            f"warning: --steps {steps} plays only part of the curriculum ({need} steps); "
            f"stages left out: {', '.join(left_out)}",
            err=True,
        )


def _require_board(folder: Path | None) -> None:
    if folder is not None:
        try:
            board.require()
        except board.MissingTensorBoard as exc:
            _fail(str(exc))


TARGET_OPTIONS = {  # grouped into one Targets: `baseline` keeps a short argument list
    "collision_target": (
        float,
        typer.Option(
            5.0, "--collision-target", help="Collisions / 1000 it. counted as 'reached' (<=)."
        ),
    ),
    "capture_target": (
        float,
        typer.Option(
            5.0, "--capture-target", help="Captures / 1000 it. counted as 'reached' (>=)."
        ),
    ),
    "target_windows": (
        int,
        typer.Option(
            5, "--target-windows", help="Consecutive windows the target rates are measured over."
        ),
    ),
}


@grouped("targets", Targets, TARGET_OPTIONS)
def baseline(
    scenario: Path = typer.Argument(..., help="Scenario YAML file."),
    agents: list[str] = typer.Option(
        [],
        "--agent",
        "-a",
        help="paper, random, braitenberg, ppo (SB3 defaults) or ppo-tuned (repeatable) "
        "\\[default: paper random braitenberg].",
    ),
    seeds: str = typer.Option("3", "--seeds", help=f"{SEEDS_HELP} The same for every agent."),
    steps: int = typer.Option(20_000, "--steps", help="Steps of experience per agent and seed."),
    iterations_scale: float = typer.Option(
        1.0,
        "--iterations-scale",
        help="Multiply every stage's iterations, the episodes' length (e.g. 0.1: quick run).",
    ),
    window: int = typer.Option(1000, "--window", help="Steps per learning-curve window."),
    out: Path = typer.Option(
        Path("results/baselines"),
        "--out",
        help="The parent folder: the comparison's run folder is created inside it.",
    ),
    stage: str | None = typer.Option(
        None, "--stage", help="Play only this stage \\[default: walk the curriculum]."
    ),
    reward: list[str] = typer.Option(
        [], "--reward", help="Reward weight, e.g. --reward collision=-2 (capture, collision, step)."
    ),
    ppo: list[str] = typer.Option(
        [],
        "--ppo",
        help="A Stable-Baselines3 PPO argument for every PPO agent, over its own setting, "
        "e.g. --ppo ent_coef=0.01 (repeatable).",
    ),
    checkpoint: Path | None = typer.Option(
        None,
        "--checkpoint",
        "-c",
        help="A finished run folder or checkpoint: its brain joins as agent 'trained' "
        "(learning off).",
    ),
    tensorboard: Path | None = typer.Option(
        None,
        "--tensorboard",
        help="A folder for TensorBoard scalars of every agent's curve, one run per agent and "
        "seed (needs tensorboardX).",
    ),
    plot: bool = typer.Option(True, "--plot/--no-plot", help="Also draw RUN/plots/baselines.png."),
    quiet: bool = typer.Option(False, "--quiet", "-q", help="No progress lines on stderr."),
    targets: Targets = Targets(),  # the --collision-target, --capture-target, --target-windows
) -> None:
    """Compare agents on SCENARIO: learning curves and a summary table in one run folder.

    Prints the table, then the run folder's path as the last line.
    """
    # lazy: gymnasium (and torch for ppo): ~0.2 s of start-up
    from colornav.baselines.agents import AGENTS, PPO_AGENTS

    chosen = list(agents) or list(DEFAULT_AGENTS)
    bad = [a for a in chosen if a not in AGENTS and not (a == "trained" and checkpoint)]
    if bad:
        _fail(f"--agent {bad[0]}: unknown agent; choose from {', '.join(AGENTS)}")
    seed_list = seed_list_of(seeds)
    check_scale(iterations_scale)
    if steps < 1 or window < 1 or targets.windows < 1:
        _fail("--steps, --window and --target-windows must be >= 1")
    if any(a in PPO_AGENTS for a in chosen):
        # lazy: torch (the optional rl extra): seconds of start-up
        from colornav.baselines.ppo import (
            MissingExtra,
            require_sb3,
        )

        try:
            require_sb3()
        except MissingExtra as exc:
            _fail(str(exc))
    if steps < window * targets.windows and not quiet:
        typer.echo(
            f"note: --steps {steps} gives fewer than --target-windows {targets.windows} windows "
            f"of {window}: no agent can reach a target rate",
            err=True,
        )
    _require_board(tensorboard)
    rewards = _pairs(reward, "--reward")
    ppo_kwargs = _pairs(ppo, "--ppo")

    # lazy: gymnasium (and torch for ppo): ~0.2 s of start-up
    from colornav.baselines.compare import run_baselines

    try:
        sc = load_scenario(scenario)
        _warn_left_out(scale_iterations(sc, iterations_scale), steps, stage)
        trained = None
        if checkpoint is not None:
            from colornav.envs.agent import load_agent

            trained = load_agent(checkpoint, learn=False, scenario=sc)
            chosen = [*chosen, "trained"] if "trained" not in chosen else chosen
        path = run_baselines(
            sc,
            chosen,
            seed_list,
            steps,
            window,
            out,
            stage=stage,
            reward=rewards,
            targets=targets,
            ppo_kwargs=ppo_kwargs,
            command=command_line(),
            log=None if quiet else (lambda line: typer.echo(line, err=True)),
            trained=trained,
            iterations_scale=iterations_scale,
        )
    except ScenarioError as exc:
        for line in exc.problems:
            typer.echo(line, err=True)
        raise typer.Exit(EXIT_BAD_INPUT) from None
    except (ValueError, RunDirError, CheckpointError) as exc:
        _fail(str(exc))
    except KeyboardInterrupt:
        typer.echo("baseline: interrupted; no run folder written", err=True)
        raise typer.Exit(EXIT_INTERRUPTED) from None
    if tensorboard is not None:
        board.write_curves(read_csv(path / "curves.csv"), tensorboard)
    typer.echo(format_table(read_json(path / SUMMARY_JSON)))
    if plot:
        # lazy: matplotlib: ~0.7 s of start-up
        from colornav.plotting.baselines import plot_baselines

        typer.echo(str(plot_baselines(path)))
    typer.echo(str(path))


def baseline_summary(
    run_dir: Path = typer.Argument(..., help="A folder written by `colornav baseline`."),
    collision_target: float | None = typer.Option(
        None, "--collision-target", help="Collisions / 1000 it. \\[default: the run's]."
    ),
    capture_target: float | None = typer.Option(
        None, "--capture-target", help="Captures / 1000 it. \\[default: the run's]."
    ),
    target_windows: int | None = typer.Option(
        None, "--target-windows", help="Consecutive windows \\[default: the run's]."
    ),
    blocks: int | None = typer.Option(
        None,
        "--blocks",
        help="Also print the rates per block of this many steps of experience, e.g. 30000.",
    ),
) -> None:
    """Recompute summary.csv / summary.json of a baseline folder (e.g. other target rates) and
    print the table; nothing is run again."""

    try:
        if not is_complete(run_dir):
            _fail(f"{run_dir}: not a complete baseline folder")
        old = read_json(run_dir / "summary.json")["targets"]
        targets = Targets(
            old["collisions_per_1000"] if collision_target is None else collision_target,
            old["captures_per_1000"] if capture_target is None else capture_target,
            int(old.get("windows", 1)) if target_windows is None else target_windows,
        )
        if targets.windows < 1:
            _fail("--target-windows must be >= 1")
        if blocks is not None and blocks < 1:
            _fail("--blocks must be >= 1")
        summary = summarise(run_dir, targets)
        typer.echo(format_table(summary))
        if blocks is not None:
            typer.echo("")
            typer.echo(format_blocks(summary, read_csv(run_dir / "curves.csv"), blocks))
    except (RunDirError, KeyError) as exc:
        _fail(f"{run_dir}: {exc}")


def baseline_merge(
    folders: list[Path] = typer.Argument(..., help="Folders written by `colornav baseline`."),
    out: Path = typer.Option(
        Path("results/baselines"), "--out", help="The parent folder of the merged folder."
    ),
    plot: bool = typer.Option(True, "--plot/--no-plot", help="Also draw RUN/plots/baselines.png."),
) -> None:
    """Join baseline folders of one comparison (same scenario, steps, window, reward, targets;
    other agents or seeds) into one folder; print its table, then its path."""
    from colornav.baselines.merge import merge_baselines

    try:
        path = merge_baselines(folders, out, command=command_line())
    except RunDirError as exc:
        _fail(str(exc))
    typer.echo(format_table(read_json(path / SUMMARY_JSON)))
    if plot:
        # lazy: matplotlib: ~0.7 s of start-up
        from colornav.plotting.baselines import plot_baselines

        typer.echo(str(plot_baselines(path)))
    typer.echo(str(path))


def plot_baselines_cmd(
    run_dir: Path = typer.Argument(..., help="A folder written by `colornav baseline`."),
    out: Path | None = typer.Option(
        None, "--out", help="The folder for the PNG \\[default: RUN/plots]."
    ),
) -> None:
    """Learning curves of every agent (median and range over seeds) as RUN/plots/baselines.png."""
    # lazy: matplotlib: ~0.7 s of start-up
    from colornav.plotting.baselines import (
        BaselinePlotError,
        plot_baselines,
    )

    try:
        typer.echo(str(plot_baselines(run_dir, out)))
    except BaselinePlotError as exc:
        _fail(str(exc))


def register(app: typer.Typer) -> None:
    """Add `baseline`, `baseline-summary`, `baseline-merge` and `plot-baselines` to the app."""
    app.command("baseline")(baseline)
    app.command("baseline-summary")(baseline_summary)
    app.command("baseline-merge")(baseline_merge)
    app.command("plot-baselines")(plot_baselines_cmd)
