"""Scenarios: the declarative language of worlds, robots, hues and curricula (docs/scenarios.md).

    from colornav.scenario import load_scenario
    s = load_scenario("scenarios/corridors.yaml")     # or parse_scenario(text, source)

The package's public face. Inside it: `schema` (the pydantic models and cross-field checks),
`yamlsafe` (the bounded safe YAML reader), `errors` (`FILE:LINE: field: message` lines), `load`
(files, includes, validation) and `edit` (dumping, hashing, `--set` overrides). It imports the
brain's parameters (a scenario carries them) and nothing of the world or the runs.
"""

from colornav.scenario.edit import (
    apply_overrides,
    dump_scenario_yaml,
    parse_override,
    scenario_hash,
    scenario_to_dict,
)
from colornav.scenario.errors import Where
from colornav.scenario.hints import scenario_warnings
from colornav.scenario.load import check_data, load_scenario, parse_scenario, validate_data
from colornav.scenario.schema import (
    CircleSpec,
    ClassSpec,
    ObjectSpec,
    RectSpec,
    RobotSpec,
    Scenario,
    ScenarioError,
    SensorSpec,
    StageSpec,
    StartSpec,
    UnknownStageError,
    WorldSpec,
)

__all__ = [
    "CircleSpec",
    "ClassSpec",
    "ObjectSpec",
    "RectSpec",
    "RobotSpec",
    "Scenario",
    "ScenarioError",
    "SensorSpec",
    "StageSpec",
    "StartSpec",
    "UnknownStageError",
    "Where",
    "WorldSpec",
    "apply_overrides",
    "check_data",
    "dump_scenario_yaml",
    "load_scenario",
    "parse_override",
    "parse_scenario",
    "scenario_hash",
    "scenario_to_dict",
    "scenario_warnings",
    "validate_data",
]
