"""Runs: one brain in one scenario's worlds, from a seed to a complete run folder.

`training` is the loop (`train`, `resume`), `book` its per-stage bookkeeping, `fastloop` the
compiled spans between contacts, `evaluate` the learning-off passes, `context` the set-up of a
`Run` (seeds, brain, world, signals), `state` / `checkpoint` what a run saves to resume
bit-identically, and `rundir` the run folder's layout, logs and meta.json. Runs import the world,
the scenario and the brain; nothing here draws or parses command lines.
"""
