"""Config schema of the `materials` section (CONTRACT: Config; PHYSICS §1)."""

from __future__ import annotations

from typing import Literal

from pydantic import Field, model_validator

from ..schema_base import Strict

HyperModel = Literal["yeoh", "neo_hooke", "mooney_rivlin", "ogden1", "ogden2", "ogden3"]


class RubberCfg(Strict):
    uniaxial_csv: str
    relaxation_csv: str
    equibiaxial_csv: str | None = None
    pure_shear_csv: str | None = None
    density_kg_m3: float = Field(1150.0, gt=100, lt=20000)
    bulk_to_shear_ratio: float = Field(20.0, gt=1, le=10000)
    hyperelastic_model: HyperModel = "yeoh"
    prony_terms: Literal["auto"] | int = "auto"
    max_strain: float | None = Field(None, gt=0, le=10)

    @model_validator(mode="after")
    def _terms(self) -> "RubberCfg":
        if self.prony_terms != "auto" and not (0 <= self.prony_terms <= 12):
            raise ValueError(f"prony_terms must be 'auto' or an integer 0..12, got {self.prony_terms}")
        return self


class CordCfg(Strict):
    cord_modulus_gpa: float = Field(gt=0, le=1000)
    cord_area_mm2: float = Field(gt=0, le=100)
    spacing_mm: float = Field(gt=0, le=100)
    angle_deg: float = Field(ge=-90, le=90)
    density_kg_m3: float = Field(gt=100, lt=30000)
    compression_factor: float = Field(1.0, ge=0, le=1)


class RayleighCfg(Strict):
    alpha_per_s: float | None = Field(None, ge=0)
    beta_s: float | None = Field(None, ge=0)
    damping_ratio: float | None = Field(None, ge=0, lt=1)
    frequencies_hz: tuple[float, float] | None = None

    @model_validator(mode="after")
    def _either(self) -> "RayleighCfg":
        direct = self.alpha_per_s is not None or self.beta_s is not None
        derived = self.damping_ratio is not None or self.frequencies_hz is not None
        if direct and derived:
            raise ValueError(
                "give either alpha_per_s/beta_s or damping_ratio with frequencies_hz, not both"
            )
        if derived and (self.damping_ratio is None or self.frequencies_hz is None):
            raise ValueError("damping_ratio and frequencies_hz [f1, f2] go together")
        if self.frequencies_hz is not None:
            f1, f2 = self.frequencies_hz
            if not (0 < f1 < f2):
                raise ValueError(f"frequencies_hz must be [f1, f2] with 0 < f1 < f2, got [{f1}, {f2}]")
        return self


class MaterialsCfg(Strict):
    rubbers: dict[str, RubberCfg] = {}
    reinforcements: dict[str, CordCfg] = {}
    rayleigh: RayleighCfg = RayleighCfg(alpha_per_s=0.0, beta_s=0.0)
