"""Tests of colornav.envs."""
