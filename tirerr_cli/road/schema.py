"""Config schema of the `road` section (CONTRACT: Config; PHYSICS §4)."""

from __future__ import annotations

from typing import Literal

from pydantic import Field, model_validator

from ..schema_base import Strict

WONG_SURFACES = (
    "smooth_runway",
    "rough_runway",
    "smooth_highway",
    "highway_with_gravel",
    "pasture",
    "plowed_field",
)
ISO_CLASSES = tuple(f"iso8608_{c}" for c in "ABCDEFGH")
Surface = Literal[
    "smooth_runway",
    "rough_runway",
    "smooth_highway",
    "highway_with_gravel",
    "pasture",
    "plowed_field",
    "iso8608_A",
    "iso8608_B",
    "iso8608_C",
    "iso8608_D",
    "iso8608_E",
    "iso8608_F",
    "iso8608_G",
    "iso8608_H",
]


class CleatCfg(Strict):
    width_mm: float = Field(25.0, gt=0, le=1000)
    height_mm: float = Field(10.0, gt=0, le=200)
    corner_radius_mm: float = Field(2.0, ge=0, le=50)


class RoadCfg(Strict):
    profile: Literal["psd", "cleat", "flat", "file"] = "psd"
    surface: Surface = "smooth_runway"
    seed: int = Field(1, ge=0)
    band_cycles_per_m: tuple[float, float] = (0.09, 4.5)
    spacing_mm: float = Field(5.0, gt=0, le=1000)
    cleat: CleatCfg = CleatCfg()
    file: str | None = None
    flat_length_m: Literal["auto"] | float = "auto"
    transition_length_m: Literal["auto"] | float = "auto"
    calc_revolutions: float = Field(3, gt=0, le=100)
    run_out_m: float = Field(1.0, ge=0, le=100)

    @model_validator(mode="after")
    def _check(self) -> "RoadCfg":
        lo, hi = self.band_cycles_per_m
        if not (lo > 0 and hi > lo):
            raise ValueError(
                f"band_cycles_per_m must be [lo, hi] with 0 < lo < hi, got [{lo}, {hi}]"
            )
        nyquist = 1.0 / (2.0 * self.spacing_mm * 1e-3)
        if hi > nyquist:
            raise ValueError(
                f"band_cycles_per_m upper limit {hi} is above the Nyquist frequency "
                f"{nyquist:g} cycles/m of spacing_mm={self.spacing_mm}; lower it or refine spacing_mm"
            )
        for key in ("flat_length_m", "transition_length_m"):
            v = getattr(self, key)
            if v != "auto" and v < 0:
                raise ValueError(f"{key} must be 'auto' or a length >= 0, got {v}")
        if self.profile == "file" and not self.file:
            raise ValueError("profile 'file' needs road.file (a CSV with header x_m,z_m)")
        return self
