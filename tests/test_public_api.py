"""`colornav.__all__` (issue 17): the public API at the top level, loaded on first use."""

from __future__ import annotations

import subprocess
import sys

import pytest

import colornav
from tests.helpers import ROOT


def test_every_public_name_resolves() -> None:
    assert {"load_scenario", "train", "evaluate", "load_agent", "ColorNavEnv"} <= set(
        colornav.__all__
    )
    assert {"run_jobs", "build_jobs", "parse_seeds"} <= set(colornav.__all__)  # the sweep API
    for name in colornav.__all__:
        assert getattr(colornav, name) is not None, name
    assert colornav.evaluate.__module__ == "colornav.run.evaluate"
    with pytest.raises(AttributeError, match="no attribute 'nope'"):
        _ = colornav.nope  # type: ignore[attr-defined]


def test_import_stays_light() -> None:
    code = "import sys, colornav; print(any(m.startswith('colornav.') for m in sys.modules))"
    out = subprocess.run([sys.executable, "-c", code], cwd=ROOT, capture_output=True, text=True)
    assert out.stdout.strip() == "False", out.stderr
