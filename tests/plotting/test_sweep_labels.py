"""plot-sweep's legend names each --set path by the shortest tail that tells them apart, a
stage selector by the stage (issue 17: two stages' `iterations=600` read the same)."""

from __future__ import annotations

from colornav.plotting.sweep import Setting, short_names


def test_short_names() -> None:
    assert short_names(["brain.eta", "brain.theta"]) == ["eta", "theta"]
    assert short_names(["curriculum[explore].iterations", "curriculum[targets].iterations"]) == [
        "explore.iterations",
        "targets.iterations",
    ]
    assert short_names(["curriculum[0].repeat"]) == ["repeat"]
    assert short_names([]) == []


def test_setting_label_names_the_stage() -> None:
    s = Setting("room", ("600", "600"))
    label = s.label(["curriculum[explore].iterations", "curriculum[targets].iterations"])
    assert label == "room, explore.iterations=600, targets.iterations=600"
