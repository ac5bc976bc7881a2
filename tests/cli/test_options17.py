"""Consistent options (issue 17 item 7) and animate's fonts (item 6): one --seeds reader in
every command, --iterations-scale in sweep, baseline and reproduce, what each --out names, one
--pass syntax in plot and animate, readable sweep run folders, legible animation text."""

from __future__ import annotations

import json
import re
from pathlib import Path

import pytest
from matplotlib.text import Text
from typer.testing import CliRunner

from colornav.cli.main import app
from colornav.reproduce.plan import load_protocol, resolve_seeds
from colornav.run import rundir, training
from colornav.scenario import Scenario, load_scenario
from colornav.sweep import SeedsError, SweepError, build_jobs, parse_seeds, parse_set
from colornav.sweep.job import job_command, run_job
from tests.helpers.run import MULTI

TINY = Path(__file__).resolve().parents[2] / "scenarios" / "tiny.yaml"


def _err_line(r: object) -> str:
    lines = [ln for ln in r.output.splitlines() if ln.strip()]  # type: ignore[attr-defined]
    assert len(lines) == 1, r.output  # type: ignore[attr-defined]
    assert "Traceback" not in r.output  # type: ignore[attr-defined]
    return lines[0]


# --------------------------------------------------------------------------- --seeds


def test_one_seed_reader_for_every_form() -> None:
    assert parse_seeds("4") == [0, 1, 2, 3]
    assert parse_seeds("2:5") == [2, 3, 4]
    assert parse_seeds("0,3,7") == [0, 3, 7]
    assert parse_seeds("0:2,9") == [0, 1, 9]
    with pytest.raises(SeedsError, match=r"^--oat-seeds 3,3: seed 3 listed twice$"):
        parse_seeds("3,3", "--oat-seeds")
    # the studies read the same forms (plus the protocol's names and their own N)
    p = load_protocol()
    assert resolve_seeds("0,3,7", p) == ("0,3,7", [0, 3, 7])
    assert resolve_seeds("2:5", p) == ("2:5", [2, 3, 4])
    with pytest.raises(ValueError, match=r"^--lhs-seeds 5:2: empty range 5:2"):
        resolve_seeds("5:2", p, "--lhs-seeds")


BAD = "5:2"
EXPECTED = f"--seeds {BAD}: empty range {BAD} (A:B means A..B-1)"


@pytest.mark.parametrize(
    "args",
    [
        ["baseline", "SCN", "--seeds", BAD],
        ["sweep", "SCN", "--seeds", BAD],
        ["reproduce", "--seeds", BAD],
        ["audit", "--seeds", BAD],
        ["sensitivity", "--oat-seeds", BAD],
        ["sensitivity", "--lhs-seeds", BAD],
    ],
)
def test_bad_seeds_one_line_exit_2(args: list[str], tmp_path: Path) -> None:
    if args[0] == "sweep":
        pytest.importorskip("distributed")
    args = [str(TINY) if a == "SCN" else a for a in args]
    out = tmp_path / "out"
    r = CliRunner().invoke(app, [*args, "--out", str(out)])
    assert r.exit_code == 2
    line = _err_line(r)
    option = args[args.index(BAD) - 1]
    assert line == EXPECTED.replace("--seeds", option)
    assert not out.exists()  # refused before anything is written


# --------------------------------------------------------------------------- --iterations-scale


@pytest.mark.parametrize("cmd", [["baseline", "SCN"], ["sweep", "SCN"], ["reproduce"]])
@pytest.mark.parametrize("value", ["0", "-1", "nan", "inf"])
def test_iterations_scale_refused(cmd: list[str], value: str, tmp_path: Path) -> None:
    args = [str(TINY) if a == "SCN" else a for a in cmd]
    r = CliRunner().invoke(app, [*args, "--iterations-scale", value, "--out", str(tmp_path / "o")])
    assert r.exit_code == 2
    assert _err_line(r).startswith("--iterations-scale: must be a finite number > 0")


def test_baseline_iterations_scale_recorded(tmp_path: Path) -> None:
    scn = tmp_path / "multi.yaml"
    scn.write_text(MULTI)
    args = ["baseline", str(scn), "-a", "random", "--steps", "40", "--window", "20", "-q"]
    args += ["--iterations-scale", "0.5", "--no-plot", "--out", str(tmp_path)]
    r = CliRunner().invoke(app, args)
    assert r.exit_code == 0, r.output
    folder = Path(r.stdout.strip().splitlines()[-1])
    assert rundir.read_meta(folder)["iterations_scale"] == 0.5
    ran = load_scenario(folder / rundir.CONFIG)
    assert [st.iterations for st in ran.curriculum] == [650, 850]  # 1300 and 1700 halved


def test_sweep_iterations_scale_in_the_job(tmp_path: Path) -> None:
    (one,) = build_jobs([TINY], [0], [], tmp_path, iterations_scale=0.5)
    (full,) = build_jobs([TINY], [0], [], tmp_path)
    assert one.job_id != full.job_id and "-scale=0.5-" in one.job_id
    assert "--iterations-scale 0.5" in job_command(one)
    with pytest.raises(SweepError, match="--iterations-scale"):
        build_jobs([TINY], [0], [], tmp_path, iterations_scale=float("nan"))
    rec = run_job(one)
    assert rec["status"] == "ok" and rec["job"]["iterations_scale"] == 0.5
    ran = load_scenario(one.run_dir / rundir.CONFIG)
    assert ran.curriculum[0].iterations == 100  # tiny.yaml's 200, halved
    assert rundir.read_meta(one.run_dir)["iterations_scale"] == 0.5
    # the evaluation ran the scaled stages too: 100 iterations, not 200
    assert rec["eval"]["trained"]["total"]["iterations"] == 100
    on_disk = json.loads((one.run_dir / "job.json").read_text())
    assert on_disk["job"]["iterations_scale"] == 0.5


def test_reproduce_scale_in_jobs_and_claims() -> None:
    from colornav.reproduce.report import claims_json
    from colornav.reproduce.study import make_jobs, variant_spec, variants

    (main, *_) = variants()
    full, half = variant_spec(main, False), variant_spec(main, False, iterations_scale=0.5)
    it = re.compile(r"iterations: (\d+)")
    f = [int(x) for x in it.findall(full["train"][0])]
    h = [int(x) for x in it.findall(half["train"][0])]
    assert h == [max(1, round(x * 0.5)) for x in f]
    # --quick and --iterations-scale multiply; the same lengths give the same jobs
    q = variant_spec(main, True, iterations_scale=0.5)
    assert q["train"] == variant_spec(main, False, iterations_scale=0.05)["train"]
    ids = [j.job_id for j in make_jobs([main], [0], Path("x"), False)]
    assert ids != [j.job_id for j in make_jobs([main], [0], Path("x"), False, 0.5)]
    meta = {"seeds": 1, "quick": False, "iterations_scale": 0.5, "scale": 0.5}
    got = claims_json([], meta)
    assert got["iterations_scale"] == 0.5 and got["protocol_size"] is False
    assert "not the protocol's size" in got["size_note"]
    ok = claims_json([], {"seeds": 1, "quick": False, "iterations_scale": 1.0, "scale": 1.0})
    assert ok["protocol_size"] is True and "size_note" not in ok


# --------------------------------------------------------------------------- --out


def test_every_out_says_what_it_names() -> None:
    import typer.main

    group = typer.main.get_command(app)
    seen = []
    for name, cmd in group.commands.items():  # type: ignore[attr-defined]
        for param in cmd.params:
            if "--out" in getattr(param, "opts", []):
                seen.append(name)
                text = (param.help or "").lower()
                assert re.search(r"\b(folder|file)\b", text), f"{name} --out: {param.help}"
    assert {"train", "sweep", "baseline", "reproduce", "plot", "animate", "show"} <= set(seen)


# --------------------------------------------------------------------------- --pass


@pytest.fixture(scope="module")
def run(tmp_path_factory: pytest.TempPathFactory, multi: Scenario) -> Path:
    out = tmp_path_factory.mktemp("options17") / "run"
    return training.train(multi, None, out, iterations_scale=0.05, checkpoint_every=0)


def test_pass_said_alike_in_plot_and_animate(run: Path, tmp_path: Path) -> None:
    lines = []
    for cmd in ("plot", "animate"):
        r = CliRunner().invoke(app, [cmd, str(run), "--pass", "box:3", "--out", str(tmp_path)])
        assert r.exit_code == 2
        lines.append(_err_line(r))
    assert lines == ["--pass box:3: stage 'box' has passes 1..2"] * 2
    for cmd in ("plot", "animate"):
        r = CliRunner().invoke(app, [cmd, str(run), "--pass", "box:x"])
        assert r.exit_code == 2
        assert _err_line(r) == "--pass box:x: expected K or STAGE:K (K a pass number, from 1)"


# --------------------------------------------------------------------------- sweep run folders


def test_sweep_run_folders_name_their_settings(tmp_path: Path) -> None:
    sets = [parse_set("brain.eta=0.2,0.4"), parse_set("curriculum[0].world.size=[20, 5],[22,5]")]
    jobs = build_jobs([TINY], [3, 11], sets, tmp_path)
    names = [j.run_dir.name for j in jobs]
    assert re.fullmatch(r"tiny-eta=0\.2-size=20_5-s3-[0-9a-f]{12}", names[0]), names[0]
    assert len(set(names)) == len(names)
    assert all(re.fullmatch(r"[A-Za-z0-9.=+_-]+", n) for n in names)
    # stable: the same command finds the same folders
    assert names == [j.run_dir.name for j in build_jobs([TINY], [3, 11], sets, tmp_path)]
    # values cut short still give distinct folders (the digest), and the name stays short
    long = [parse_set("name=" + ",".join("x" * 60 + str(k) for k in range(3)))]
    cut = [j.run_dir.name for j in build_jobs([TINY], [0], long, tmp_path)]
    assert len(set(cut)) == 3 and all(len(n) < 200 for n in cut)


# --------------------------------------------------------------------------- animate's text


def test_animation_text_is_legible_at_the_default_size(multi: Scenario) -> None:
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    from colornav.plotting.animate import FRAME_DPI, frame_figure

    for stage in multi.curriculum:
        fig, scene = frame_figure(multi, stage)
        assert fig.dpi == FRAME_DPI
        scene.title.set_text("a title\nits second line")
        canvas = FigureCanvasAgg(fig)
        canvas.draw()
        box, ax = fig.bbox, scene.ax
        texts: list[Text] = [ax.title, ax.xaxis.label, ax.yaxis.label]
        texts += [t for lg in fig.legends for t in lg.get_texts()]
        for axis, (lo, hi) in ((ax.xaxis, ax.get_xlim()), (ax.yaxis, ax.get_ylim())):
            ticks = zip(axis.get_ticklocs(), axis.get_ticklabels(), strict=True)
            texts += [t for at, t in ticks if lo <= at <= hi]  # the labels drawn
        assert len(texts) > 10 and all(t.get_text().strip() for t in texts)
        for t in texts:
            assert t.get_fontsize() >= 10, (t.get_text(), t.get_fontsize())
            ext = t.get_window_extent(canvas.get_renderer())
            inside = ext.x0 >= box.x0 - 1 and ext.x1 <= box.x1 + 1
            assert inside and ext.y0 >= box.y0 - 1 and ext.y1 <= box.y1 + 1, t.get_text()
