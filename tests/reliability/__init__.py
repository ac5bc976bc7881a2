"""The reliability tests (make reliability runs them at full size; tests/helpers/reliability.py)."""
