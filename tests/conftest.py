"""Fixtures shared by several test folders; plain helpers (text, paths, runners) are in
tests/helpers/ and are imported where needed.

Each fixture here is module-scoped, as the per-file copies it replaces were: a test module that
builds a run from it gets its own, so no module sees another's changes.
"""

from __future__ import annotations

from pathlib import Path

import pytest

from colornav.scenario import Scenario, parse_scenario
from tests.helpers.run import MULTI, write


@pytest.fixture(scope="module")
def multi() -> Scenario:
    """The MULTI scenario of tests/helpers/run.py, parsed (two stages, every path of the loop)."""
    return parse_scenario(MULTI, "multi.yaml")


@pytest.fixture(scope="module")
def multi_yaml(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """The MULTI scenario written to a file, for the commands that read one."""
    return write(tmp_path_factory.mktemp("scen"), "multi", MULTI)
