"""Runs: one brain in one scenario's worlds, from a seed to a complete run folder.

`driver` is the paper's loop (sense -> brain -> turn -> move) that every caller runs, `fastloop`
its compiled spans between contacts; `training` runs it through a curriculum (`train`, `resume`),
`book` is that loop's per-stage bookkeeping, `evaluate` the learning-off passes, `context` the
set-up of a `Run` (seeds, brain, world, signals), `state` / `checkpoint` what a run saves to
resume bit-identically, and `rundir` the run folder's layout, logs and meta.json. Runs import the
world, the scenario and the brain; nothing here draws or parses command lines.
"""
