"""Plain helpers shared by several test folders (fixtures are in tests/conftest.py)."""

from __future__ import annotations

from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]  # the repository (tests/helpers/ is two below it)
SCENARIOS = ROOT / "scenarios"
