"""Config schema of the `materials` section (CONTRACT: Config; PHYSICS §1)."""

from __future__ import annotations

import re
from typing import Literal

from pydantic import Field, field_validator, model_serializer, model_validator

from ..schema_base import Strict, drop_new_defaults

# The solver implements the Yeoh form of PHYSICS §1.1 (Neo-Hooke is Yeoh with C20 = C30 = 0),
# so only these can be the model a run uses; the others are fitted for comparison (P Fig. 2).
RunModel = Literal["yeoh", "neo_hooke"]
HyperModel = Literal["yeoh", "neo_hooke", "mooney_rivlin", "ogden1", "ogden2", "ogden3"]
Mode = Literal["uniaxial", "equibiaxial", "pure_shear"]
ALL_MODELS = ["yeoh", "neo_hooke", "mooney_rivlin", "ogden1", "ogden2", "ogden3"]

NAME = re.compile(r"^[A-Za-z][A-Za-z0-9_]*$")

# Keys added for DMA input and the running temperature (issue 36). A key at its default is left
# out of the dumped config, so every config written before them keeps its resolved config and
# its inputs hash (and with them every archived run's answer); stated, they are dumped as usual.
NEW_RUBBER_DEFAULTS = {
    "dma_csv": None, "dma_mode": "tension", "relaxation_temperature_c": None, "tref_c": None,
    "shift_law": "auto", "shift_tolerance_decades": 0.1, "dma_fit_window_hz": (1.0e-3, 1.0e4),
}
NEW_MATERIALS_DEFAULTS = {"temperature_c": None}


class RubberCfg(Strict):
    uniaxial_csv: str
    # The normalised relaxation comes from one of two tests (PHYSICS §1.2, §1.5): a stress
    # relaxation (time_s,normalized_stress) or a DMA sweep at several temperatures
    # (temperature_c,frequency_hz,storage_modulus_mpa,loss_modulus_mpa), exactly one of them.
    relaxation_csv: str | None = None
    dma_csv: str | None = None
    dma_mode: Literal["tension", "shear"] = "tension"  # E', E'' (tension) or G', G'' (shear)
    # The temperature the relaxation test was run at, when known (no shift law comes with it:
    # such a rubber can only run at this temperature).
    relaxation_temperature_c: float | None = Field(None, gt=-273.15, lt=500)
    # DMA: the master curve's reference temperature (default: the measured one nearest the
    # running temperature), the shift law (auto: WLF where it fits the measured shift factors
    # within shift_tolerance_decades RMS, else a polynomial in T), and the reduced-frequency
    # window at the running temperature over which the Prony series is fitted (null: all).
    tref_c: float | None = Field(None, gt=-273.15, lt=500)
    shift_law: Literal["auto", "wlf", "polynomial"] = "auto"
    shift_tolerance_decades: float = Field(0.1, gt=0, le=10)
    dma_fit_window_hz: tuple[float, float] | None = (1.0e-3, 1.0e4)
    # Further homogeneous tests: fitted with the uniaxial data (fit_modes) or, if left out of
    # fit_modes, shown as the models' predictions against them.
    equibiaxial_csv: str | None = None
    pure_shear_csv: str | None = None
    fit_modes: list[Mode] | None = None  # default: every mode with a data file
    mode_weights: dict[Mode, float] = {}  # relative weight of each fitted mode (default 1)
    density_kg_m3: float = Field(1150.0, gt=100, lt=20000)
    # K0/μ0 (PHYSICS §1.1): D1 = 2/K0 with K0 = ratio · 2 C10. Sets the explicit time step.
    bulk_to_shear_ratio: float = Field(20.0, gt=1, le=10000)
    hyperelastic_model: RunModel = "yeoh"
    compare_models: list[HyperModel] = Field(default_factory=lambda: list(ALL_MODELS))
    # What the uniaxial test measured (as ABAQUS's MODULI=LONG TERM | INSTANTANEOUS):
    # "long_term" for a quasi-static test that is nearly relaxed, or "instantaneous". The
    # artefact's C10..C30 are the instantaneous constants the solver's S0 needs (PHYSICS
    # §1.2: long-term stress = g∞ S0_dev), so long-term fits are divided by g∞ = 1 - Σ g_i.
    hyperelastic_moduli: Literal["long_term", "instantaneous"] = "long_term"
    max_strain: float | None = Field(None, gt=0, le=10)  # fit only stretches ≤ 1 + max_strain
    drucker_stretch_range: tuple[float, float] = (0.1, 10.0)
    prony_terms: Literal["auto"] | int = "auto"
    prony_rel_tolerance: float = Field(0.05, ge=0, le=10)
    prony_abs_tolerance: float = Field(5e-4, ge=0, le=0.1)

    @model_serializer(mode="wrap")
    def _dump(self, handler):
        return drop_new_defaults(handler(self), NEW_RUBBER_DEFAULTS)

    @model_validator(mode="after")
    def _check(self) -> RubberCfg:
        if (self.relaxation_csv is None) == (self.dma_csv is None):
            which = "both" if self.relaxation_csv else "neither"
            raise ValueError(f"give exactly one of relaxation_csv and dma_csv, got {which}")
        if self.dma_fit_window_hz is not None:
            lo, hi = self.dma_fit_window_hz
            if not (0 < lo < hi):
                raise ValueError(f"dma_fit_window_hz must be [lo, hi] with 0 < lo < hi, got [{lo}, {hi}]")
        if self.prony_terms != "auto" and not (0 <= self.prony_terms <= 12):
            raise ValueError(f"prony_terms must be 'auto' or an integer 0..12, got {self.prony_terms}")
        have = {"uniaxial": True, "equibiaxial": bool(self.equibiaxial_csv), "pure_shear": bool(self.pure_shear_csv)}
        for m in self.fit_modes or []:
            if not have[m]:
                raise ValueError(f"fit_modes lists {m} but {m}_csv is not given")
        if self.fit_modes is not None and not self.fit_modes:
            raise ValueError("fit_modes must list at least one mode (uniaxial, equibiaxial, pure_shear)")
        for m, w in self.mode_weights.items():
            if not w > 0:
                raise ValueError(f"mode_weights.{m} must be > 0, got {w}")
        lo, hi = self.drucker_stretch_range
        if not (0 < lo < 1 < hi):
            raise ValueError(f"drucker_stretch_range must be [lo, hi] with 0 < lo < 1 < hi, got [{lo}, {hi}]")
        return self

    def modes_with_data(self) -> list[str]:
        return ["uniaxial"] + [m for m in ("equibiaxial", "pure_shear") if getattr(self, f"{m}_csv")]

    def fitted_modes(self) -> list[str]:
        return list(self.fit_modes) if self.fit_modes is not None else self.modes_with_data()


class CordCfg(Strict):
    cord_modulus_gpa: float = Field(gt=0, le=1000)
    cord_area_mm2: float = Field(gt=0, le=100)
    spacing_mm: float = Field(gt=0, le=100)
    angle_deg: float = Field(ge=-90, le=90)  # to the circumferential direction
    density_kg_m3: float = Field(gt=100, lt=30000)
    compression_factor: float = Field(1.0, ge=0, le=1)  # cord stiffness in compression / tension


class RayleighCfg(Strict):
    alpha_per_s: float | None = Field(None, ge=0)
    beta_s: float | None = Field(None, ge=0)
    damping_ratio: float | None = Field(None, ge=0, lt=1)
    frequencies_hz: tuple[float, float] | None = None

    @model_validator(mode="after")
    def _either(self) -> RayleighCfg:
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
    # The tyre's uniform running temperature (no thermal model): every rubber's Prony series is
    # put at it (PHYSICS §1.5). Default: the temperature of each rubber's own data.
    temperature_c: float | None = Field(None, gt=-273.15, lt=500)
    rubbers: dict[str, RubberCfg] = {}
    reinforcements: dict[str, CordCfg] = {}
    rayleigh: RayleighCfg = RayleighCfg(alpha_per_s=0.0, beta_s=0.0)

    @model_serializer(mode="wrap")
    def _dump(self, handler):
        return drop_new_defaults(handler(self), NEW_MATERIALS_DEFAULTS)

    @field_validator("rubbers", "reinforcements")
    @classmethod
    def _names(cls, v: dict) -> dict:
        # The names become HDF5 group names and mesh component names.
        for k in v:
            if not NAME.match(k):
                raise ValueError(f"name '{k}' must be a letter followed by letters, digits or _")
        return v
