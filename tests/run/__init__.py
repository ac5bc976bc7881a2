"""Tests of colornav.run."""
