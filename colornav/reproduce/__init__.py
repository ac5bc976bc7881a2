"""The reproduction study: the paper's claims, measured over seeds against controls and ablations.

`protocol` runs one job (train, then the claim's tests); `claims` holds the statistics and
`claimset` the verdict of each claim; `study` drives the whole study through the sweep engine;
`report` writes report.md and `figures` its pictures. `colornav reproduce` is its command.
"""
