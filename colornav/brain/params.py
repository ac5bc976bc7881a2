"""Brain parameters: the scenario's `brain:` block. Defaults are the paper's (section IV)."""

from __future__ import annotations

from pydantic import BaseModel, ConfigDict, Field


class BrainParams(BaseModel):
    """Validated parameters of the network (initial version; the brain module extends it)."""

    model_config = ConfigDict(extra="forbid", frozen=True)

    columns: int = Field(25, ge=1, le=1000, description="q: columns in PI and CI")
    neurons: int = Field(12, ge=1, le=1000, description="l: neurons per column")
    eta: float = Field(0.4, gt=0, le=1, description="learning rate of every rule")
