"""The variants' specs of one run share their resolved scenario texts (`variant_spec(texts=)`):
the same specs, so the same job ids, as each variant resolving its own."""

from __future__ import annotations

import json
from pathlib import Path

from colornav.reproduce import study


def test_shared_texts_give_the_same_specs_and_jobs() -> None:
    vs = study.variants()
    alone = {v.name: study.variant_spec(v, True) for v in vs}
    texts: dict[str, str] = {}
    shared = {v.name: study.variant_spec(v, True, texts=texts) for v in vs}
    assert json.dumps(shared, sort_keys=True) == json.dumps(alone, sort_keys=True)
    assert 0 < len(texts) < sum(len(s["train"]) + len(s["tests"]) for s in alone.values())
    ids = [j.job_id for j in study.make_jobs(vs, [0, 1], Path("x"), True)]
    assert [j.job_id for j in study.make_jobs(vs, [0, 1], Path("x"), True, 1.0, shared)] == ids
