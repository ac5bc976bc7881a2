"""Tests of colornav.world."""
