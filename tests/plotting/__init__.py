"""Tests of colornav.plotting."""
