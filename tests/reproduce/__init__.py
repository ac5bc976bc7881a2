"""Tests of colornav.reproduce."""
