"""Tests of colornav.brain."""
