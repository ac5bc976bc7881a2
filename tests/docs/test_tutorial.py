"""docs/tutorial.md runs end to end, and `make docs` builds the API pages (issue 17)."""

from __future__ import annotations

import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

from tests.helpers import ROOT

TUTORIAL = ROOT / "docs" / "tutorial.md"


def python_blocks(text: str) -> list[str]:
    return re.findall(r"```python\n(.*?)```", text, flags=re.S)


def test_the_tutorial_runs(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    blocks = python_blocks(TUTORIAL.read_text(encoding="utf-8"))
    assert len(blocks) >= 4
    (tmp_path / "scenarios").symlink_to(ROOT / "scenarios")
    monkeypatch.chdir(tmp_path)  # its run folder goes to tmp_path/results/tutorial
    namespace: dict[str, object] = {}
    for block in blocks:
        exec(compile(block, str(TUTORIAL), "exec"), namespace)  # noqa: S102 - our own page
    assert (tmp_path / "results" / "tutorial" / "run" / "DONE").is_file()
    assert int(namespace["steps"]) > 0  # type: ignore[call-overload]


MKDOCS = Path(sys.executable).with_name("mkdocs")


@pytest.mark.skipif(not MKDOCS.exists(), reason="the docs extra is not installed")
def test_the_site_builds_with_the_api_pages(tmp_path: Path) -> None:
    mkdocs = str(MKDOCS)
    env = {**os.environ, "PYTHONPATH": str(ROOT), "NO_MKDOCS_2_WARNING": "1"}
    site = tmp_path / "site"
    done = subprocess.run(
        [mkdocs, "build", "-q", "-d", str(site)], cwd=ROOT, env=env, capture_output=True, text=True
    )
    assert done.returncode == 0, done.stderr
    for page, anchor in (
        ("scenario", "colornav.scenario.load.load_scenario"),
        ("runs", "colornav.run.evaluate.evaluate"),
        ("runs", "colornav.run.compare.compare"),
        ("envs", "colornav.envs.agent.load_agent"),
        ("envs", "colornav.envs.colornav_env.ColorNavEnv"),
        ("sweep", "colornav.sweep.run_jobs"),
    ):
        html = (site / "api" / page / "index.html").read_text(encoding="utf-8")
        assert f'id="{anchor}"' in html, (page, anchor)
    assert (site / "tutorial" / "index.html").is_file()
