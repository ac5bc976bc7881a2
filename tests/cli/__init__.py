"""Tests of the command line (colornav.cli) as real processes."""
