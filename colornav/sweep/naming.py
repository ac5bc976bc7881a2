"""Readable names of sweep settings: a run folder, a TensorBoard run, a legend entry.

A sweep's run folder is `<scenario>-<setting>...-s<seed>-<digest>` (`colornav.sweep.job.
make_job_id`), e.g. `room-eta=0.2-theta=3-s3-1f0c2a9b8e7d`: the settings say which point of the
grid it is, the digest (of the scenario, seed, settings and scale) keeps two jobs apart whose
readable parts agree (a value cut short, two scenario files with one name) and makes the name
stable: the same job gets the same folder on every resume.
"""

from __future__ import annotations

import json
import re
from collections.abc import Sequence
from typing import Any

MAX_VALUE = 24  # characters of one value in a name
MAX_SETTINGS = 120  # characters of all settings in a name (file names stop at 255 bytes)


def short_names(params: Sequence[str]) -> list[str]:
    """The shortest dotted tails that tell the `--set` paths apart, a stage selector read as its
    name: `brain.eta` -> `eta`, but `curriculum[explore].iterations` and
    `curriculum[targets].iterations` -> `explore.iterations`, `targets.iterations`."""
    parts = [[re.sub(r"^\w+\[(.+)\]$", r"\1", q) for q in p.split(".")] for p in params]
    for k in range(1, max((len(x) for x in parts), default=1) + 1):
        names = [".".join(x[-k:]) for x in parts]
        if len(set(names)) == len(names):
            return names
    return list(params)


def safe_part(text: str) -> str:
    """Text as part of one file name: letters, digits and `. = + -`, anything else as `_`."""
    return re.sub(r"[^A-Za-z0-9.=+-]+", "_", text).strip("_")


def value_text(value: Any) -> str:
    """A --set value as a person wrote it: `0.2`, `literal`, `true`, `[40, 30]`."""
    return value if isinstance(value, str) else json.dumps(value)


def setting_parts(overrides: Sequence[tuple[str, Any]], scale: float = 1.0) -> list[str]:
    """`["eta=0.2", "theta=3"]` for a job's settings, in --set order, file-name safe; a scale
    other than 1 adds `scale=0.1`."""
    names = short_names([p for p, _ in overrides])
    parts = [
        f"{safe_part(n)}={safe_part(value_text(v)[:MAX_VALUE])}"
        for n, (_, v) in zip(names, overrides, strict=True)
    ]
    if scale != 1.0:
        parts.append(f"scale={scale:g}")
    out: list[str] = []
    for p in parts:  # whole settings only, as many as fit
        if sum(len(q) + 1 for q in [*out, p]) > MAX_SETTINGS:
            break
        out.append(p)
    return out
