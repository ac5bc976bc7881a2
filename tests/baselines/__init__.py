"""Tests of colornav.baselines."""
