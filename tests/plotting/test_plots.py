"""plot and animate: the files appear, are real images of the expected size, and bad requests
are refused with one line."""

from __future__ import annotations

import shutil
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from colornav.plotting.animate import animate_pass, frame_rows
from colornav.plotting.runs import PlotError, choose_passes, plot_run
from colornav.run import rundir, training
from colornav.scenario import Scenario


@pytest.fixture(scope="module")
def run(tmp_path_factory: pytest.TempPathFactory, multi: Scenario) -> Path:
    out = tmp_path_factory.mktemp("plots") / "run"
    return training.train(multi, None, out, iterations_scale=0.3, checkpoint_every=0)


def test_plot_writes_every_figure(run: Path, tmp_path: Path) -> None:
    paths = plot_run(run, tmp_path / "figs")
    assert [p.name for p in paths] == [
        "trajectories_box.png",
        "trajectories_open.png",
        "learning_curves.png",
        "brain.png",
    ]
    for p in paths:
        with Image.open(p) as im:
            assert im.format == "PNG" and im.width > 600 and im.height > 400
            # Not blank: a real picture has many colours.
            assert len(np.unique(np.asarray(im.convert("L")))) > 20
    # The default folder is RUN/plots.
    assert plot_run(run)[0].parent == run / "plots"


def test_pass_choice(multi: Scenario) -> None:
    s = multi
    assert choose_passes(s, []) == {"box": [1, 2], "open": [1]}
    assert choose_passes(s, [(None, 2)]) == {"box": [2]}
    assert choose_passes(s, [("open", 1), ("box", 1)]) == {"open": [1], "box": [1]}
    # one negative, not two (issue 17: it read "no stage has no pass 3")
    with pytest.raises(PlotError, match="--pass 3: no stage has a pass 3"):
        choose_passes(s, [(None, 3)])
    # plot and animate say it alike (issue 17 item 7)
    with pytest.raises(PlotError, match="--pass open:2: stage 'open' has passes 1..1"):
        choose_passes(s, [("open", 2)])
    with pytest.raises(PlotError, match="no stage 'nope'"):
        choose_passes(s, [("nope", 1)])


def test_animate_gif(run: Path, tmp_path: Path) -> None:
    out = animate_pass(run, "box", 2, tmp_path / "a.gif", max_frames=12)
    with Image.open(out) as im:
        assert im.format == "GIF" and im.n_frames == 12
        first = np.asarray(im.convert("RGB")).copy()
        im.seek(11)
        last = np.asarray(im.convert("RGB"))
        assert (first != last).any()  # the robot moved
    assert [p.name for p in tmp_path.iterdir()] == ["a.gif"]  # no temp file left
    default = animate_pass(run, max_frames=3)
    assert default == run / "plots" / "open_p1.gif" and default.stat().st_size > 0


def test_frame_rows() -> None:
    assert frame_rows(391, 5) == [0, 98, 195, 292, 390]
    assert frame_rows(3, 100) == [0, 1, 2]


def test_refusals(run: Path, tmp_path: Path) -> None:
    with pytest.raises(PlotError, match=r"\.gif or \.mp4"):
        animate_pass(run, out=tmp_path / "a.avi")
    with pytest.raises(PlotError, match="passes 1..1"):
        animate_pass(run, "open", 2)
    unfinished = tmp_path / "u"
    unfinished.mkdir()
    for name in (rundir.CONFIG, rundir.META):
        (unfinished / name).write_bytes((run / name).read_bytes())
    with pytest.raises(rundir.RunDirError, match="incomplete"):
        plot_run(unfinished)
    with pytest.raises(rundir.RunDirError, match="incomplete"):
        animate_pass(unfinished)


def test_plot_and_animate_commands(run: Path, tmp_path: Path) -> None:
    from typer.testing import CliRunner

    from colornav.cli.main import app

    r = CliRunner().invoke(app, ["plot", str(run), "--out", str(tmp_path), "--pass", "box:2"])
    assert r.exit_code == 0, r.output
    printed = [Path(line) for line in r.stdout.splitlines()]
    assert [p.name for p in printed] == ["trajectories_box.png", "learning_curves.png", "brain.png"]
    assert all(p.stat().st_size > 0 for p in printed)
    r = CliRunner().invoke(
        app, ["animate", str(run), "--frames", "3", "--out", str(tmp_path / "x.gif")]
    )
    assert r.exit_code == 0 and r.stdout.strip() == str(tmp_path / "x.gif")
    r = CliRunner().invoke(app, ["plot", str(run), "--pass", "x"])
    assert r.exit_code == 2 and "--pass x" in r.stderr


@pytest.mark.skipif(shutil.which("ffmpeg") is None, reason="ffmpeg not on PATH")
def test_animate_mp4(run: Path, tmp_path: Path) -> None:
    out = animate_pass(run, out=tmp_path / "a.mp4", max_frames=5)
    assert out.stat().st_size > 0 and out.read_bytes()[4:8] == b"ftyp"
