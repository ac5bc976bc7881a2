"""Tests of colornav.sweep."""
