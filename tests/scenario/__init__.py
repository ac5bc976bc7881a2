"""Tests of colornav.scenario."""
