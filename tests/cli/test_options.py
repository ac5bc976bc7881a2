"""Consistent options (issue 17): --seeds as sweep reads it in baseline; --pass STAGE:K in
animate as in plot."""

from __future__ import annotations

from pathlib import Path

import pytest
from typer.testing import CliRunner

from colornav.cli.main import app
from colornav.run import rundir, training
from colornav.scenario import Scenario
from tests.helpers.run import MULTI


@pytest.fixture(scope="module")
def run(tmp_path_factory: pytest.TempPathFactory, multi: Scenario) -> Path:
    out = tmp_path_factory.mktemp("options") / "run"
    return training.train(multi, None, out, iterations_scale=0.05, checkpoint_every=0)


def test_baseline_seeds_range_and_list(tmp_path: Path) -> None:
    path = tmp_path / "multi.yaml"
    path.write_text(MULTI)
    args = ["baseline", str(path), "-a", "random", "--steps", "50", "--window", "50", "-q"]
    r = CliRunner().invoke(app, [*args, "--seeds", "4:6,9", "--no-plot", "--out", str(tmp_path)])
    assert r.exit_code == 0, r.output
    folder = Path(r.stdout.strip().splitlines()[-1])
    assert rundir.read_meta(folder)["seeds"] == [4, 5, 9]
    bad = CliRunner().invoke(app, [*args, "--seeds", "5:2", "--out", str(tmp_path)])
    assert bad.exit_code == 2 and "empty range" in bad.output


def test_animate_pass_stage_k(run: Path, tmp_path: Path) -> None:
    out = tmp_path / "a.gif"
    r = CliRunner().invoke(app, ["animate", str(run), "--pass", "box:2", "--out", str(out)])
    assert r.exit_code == 0, r.output
    assert out.is_file()
    r = CliRunner().invoke(app, ["animate", str(run), "--pass", "box:3", "--out", str(out)])
    assert r.exit_code == 2 and "has passes 1..2" in r.output
    r = CliRunner().invoke(app, ["animate", str(run), "--stage", "open", "--pass", "box:1"])
    assert r.exit_code == 2 and "--stage is 'open'" in r.output


def test_animate_dpi_sets_the_frame_size(run: Path, tmp_path: Path) -> None:
    from PIL import Image

    widths = []
    for dpi in ("72", "144"):
        out = tmp_path / f"a{dpi}.gif"
        args = ["animate", str(run), "--frames", "3", "--dpi", dpi, "--out", str(out)]
        r = CliRunner().invoke(app, args)
        assert r.exit_code == 0, r.output
        with Image.open(out) as im:
            widths.append(im.width)
    assert widths[1] == 2 * widths[0]
    r = CliRunner().invoke(app, ["animate", str(run), "--dpi", "5"])
    assert r.exit_code == 2 and "--dpi 5: must be 20 to 600" in r.output
