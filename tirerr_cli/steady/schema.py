"""The `steady` config section (CONTRACT: Steady state)."""

from __future__ import annotations

from typing import Literal

from pydantic import Field, field_validator

from ..schema_base import Strict


class LabelCfg(Strict):
    """The tyre's ISO 28580 test conditions, from its load index (steady/label.py): set, they
    replace vehicle.wheel_load_n, tyre.inflation_kpa, vehicle.speed_kmh and steady.speeds_kmh
    (config.py applies them before validation, so every stage sees the same config)."""

    load_index: int = Field(..., ge=60, le=126)
    # standard-load (210 kPa) or extra-load / reinforced (250 kPa) C1 tyre (ISO 28580 §7.3)
    load_version: Literal["standard", "extra_load"] = "standard"
    tyre_class: Literal["C1"] = "C1"


class SteadyCfg(Strict):
    # the speeds at which the loaded state's strain cycle is evaluated (one static state serves all)
    speeds_kmh: list[float] = Field([30.0, 60.0, 90.0], min_length=1, max_length=50)
    label: LabelCfg | None = None

    @field_validator("speeds_kmh")
    @classmethod
    def _positive(cls, v: list[float]) -> list[float]:
        bad = [s for s in v if not (s > 0 and s <= 300)]
        if bad:
            raise ValueError(f"every speed must be > 0 and <= 300 km/h (got {bad[0]!r})")
        if len(set(v)) != len(v):
            raise ValueError("speeds must be distinct")
        return [float(s) for s in v]
