"""The protocol file (colornav.reproduce.plan): bad input is one `FILE:LINE: field: message`
per problem, and --seeds names the protocol's seed sets."""

from __future__ import annotations

import shutil
from pathlib import Path

import pytest

from colornav.reproduce.plan import PROTOCOL, ProtocolError, parse_protocol, resolve_seeds

SHIPPED = PROTOCOL.read_text(encoding="utf-8")


def _line_of(text: str, needle: str) -> int:
    return next(i for i, t in enumerate(text.splitlines(), 1) if needle in t)


def _problems(text: str) -> list[str]:
    with pytest.raises(ProtocolError) as err:
        parse_protocol(text, "p.yaml")
    return err.value.problems


@pytest.mark.parametrize(
    ("old", "new", "field", "message"),
    [
        (
            "metric: last_over_first",
            "metric: last_over_furst",
            "claims[0].metric",
            "unknown metric",
        ),
        ('confirmation: "300:340"', 'confirmation: "30:60"', "seeds.confirmation", "overlaps"),
        (
            'retired: ["100:140", "200:240"]',
            'retired: ["320:330"]',
            "seeds.retired[0]",
            "reuses these retired",
        ),
        (
            "nulls: [literal, random, avoider]",
            "nulls: [literall, random, avoider]",
            "claims[0].nulls[0]",
            "unknown variant",
        ),
        (
            "nulls: [literal, random, avoider]",
            "nulls: [control, random, avoider]",
            "claims[0].nulls[0]",
            "does not train",
        ),
        ("    test: training", "    test: transfer", "claims[0].test", "measured on 'training'"),
        (
            "    threshold: 0.25",
            "    threshold: 0.25\n    thresold: 1",
            "claims[0].thresold",
            "unknown key",
        ),
        ("    threshold: 0.25", "    threshold: a quarter", "claims[0].threshold", "valid number"),
        ('  tuning: "0:40"', '  tuning: "0-40"', "seeds.tuning", "should match pattern"),
    ],
)
def test_a_bad_protocol_names_file_line_and_field(
    old: str, new: str, field: str, message: str
) -> None:
    assert old in SHIPPED
    text = SHIPPED.replace(old, new, 1)
    line = _line_of(text, new.strip().splitlines()[-1])
    (problem,) = _problems(text)
    assert problem.startswith(f"p.yaml:{line}: {field}: "), problem
    assert message in problem


def test_yaml_errors_and_unsafe_tags_are_refused() -> None:
    (problem,) = _problems("version: 1\nseeds: [\n")
    assert problem.startswith("p.yaml:")
    problems = _problems("version: !!python/object:os.system 1\n")
    assert any("!!python/object" in p for p in problems)


def test_seeds_argument() -> None:
    from colornav.reproduce.plan import load_protocol

    p = load_protocol()
    assert resolve_seeds("confirmation", p) == ("confirmation", list(range(300, 340)))
    assert resolve_seeds("tuning", p) == ("tuning", list(range(40)))
    assert resolve_seeds("0:40", p) == ("0:40", list(range(40)))
    assert resolve_seeds("300:340", p) == ("confirmation", list(range(300, 340)))
    assert resolve_seeds("200:240", p) == ("200:240", list(range(200, 240)))  # retired
    assert resolve_seeds("100:140", p) == ("100:140", list(range(100, 140)))  # a retired set
    assert resolve_seeds("3", p) == ("tuning[:3]", [0, 1, 2])
    assert resolve_seeds("0,3,7", p) == ("0,3,7", [0, 3, 7])  # lists, as every command reads them
    for bad in ("0", "41", "4:2", "x", "1,1", "tunning"):
        with pytest.raises(ValueError, match="--seeds"):
            resolve_seeds(bad, p)


def test_protocol_worlds_resolve_beside_the_file(tmp_path: Path) -> None:
    from colornav.reproduce.plan import load_protocol
    from colornav.reproduce.study import variants

    vs = {v.name: v for v in variants(protocol=load_protocol())}
    assert Path(vs["main"].train[0]) == PROTOCOL.parent.parent / "corridors.yaml"
    assert vs["u-frozen"].brain == {"preset": "default", "ablation": "proximity_frozen"}
    assert vs["literal"].brain == {"preset": "literal"}
    assert "literal" not in {v.name for v in variants("literal", protocol=load_protocol())}
    # a protocol elsewhere names its worlds relative to itself
    (tmp_path / "w").mkdir()
    (tmp_path / "w" / "p.yaml").write_text(SHIPPED)
    with pytest.raises(ProtocolError) as err:
        load_protocol(tmp_path / "w" / "p.yaml")
    line = _line_of(SHIPPED, "train: [../corridors.yaml")
    assert err.value.problems[0] == (
        f"{tmp_path / 'w' / 'p.yaml'}:{line}: variants.main.train[0]: no scenario file "
        "../corridors.yaml"
    )
    for f in PROTOCOL.parent.parent.glob("*.yaml"):
        (tmp_path / f.name).write_text(f.read_text())
    for f in PROTOCOL.parent.glob("*.yaml"):  # the test worlds beside the protocol (issue 15)
        if f != PROTOCOL:
            (tmp_path / "w" / f.name).write_text(f.read_text())
    shutil.copytree(PROTOCOL.parent / "heldout", tmp_path / "w" / "heldout")  # issue 15, item 5
    vs2 = variants(protocol=load_protocol(tmp_path / "w" / "p.yaml"))
    assert Path(vs2[0].train[0]) == tmp_path / "corridors.yaml"


def test_adjacent_seed_sets_do_not_overlap() -> None:
    # half-open ranges: 0:40 and 40:80 share no seed
    p = parse_protocol(SHIPPED.replace('confirmation: "300:340"', 'confirmation: "40:80"'), "p")
    assert p.seed_set("confirmation") == list(range(40, 80))
    assert p.seed_set("tuning")[-1] == 39
