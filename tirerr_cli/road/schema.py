"""Config schema of the `road` section (CONTRACT: Config; PHYSICS §4).

Road sections (P Fig. 11), measured along x from the start of the road (x = 0):

    [0, flat)                      flat length: z = 0, the chassis settles on its suspension
    [flat, flat + transition)      transition: roughness fades in (raised cosine over the
                                   first `fade_in_fraction` of it), then rolls at full amplitude
    [calc_start, calc_start + L)   calculation length L = calc_revolutions · π · D
    [.., .. + run_out_m)           run-out: the road continues so the contact patch at the
                                   end of the calculation length is still on it

Automatic lengths (until the simulate stage measures them, PHYSICS §5):

* ``flat_length_m: auto`` = v · ``flat_time_s``. The simulate stage starts the chassis at
  its static equilibrium under the wheel load, so the flat length is not needed for the
  chassis to settle (the paper's point D, P Fig. 12) but for the start of rolling to ring
  down: the wheel's rotational mode in contact (22-25 Hz measured, PHYSICS §6: 25-40 Hz,
  ζ ≈ 0.05) falls to 5 % of its start amplitude after 3 / (2π ζ f0) = 0.38 s at f0 = 25 Hz,
  ζ = 0.05, the default ``flat_time_s``. The length grows linearly with speed, as the paper's
  does (P Fig. 13): 3.2 m at 30 km/h, 9.5 m at 90 km/h.
* ``transition_length_m: auto`` = ``transition_revolutions`` · π · D (default 2): the
  roughness fades in over the first half; every tread point then rolls once through the
  contact on the full-amplitude road before the calculation starts, so the viscoelastic
  state has built up (P Fig. 14).

D is the unloaded outer diameter from ``tyre.size`` (W/AR R rim: D = rim·25.4 mm + 2·W·AR/100,
235/60R18 → 739.2 mm). The stage reads the config sections listed in
:data:`tirerr_cli.road.stage.CONFIG_SECTIONS`.
"""

from __future__ import annotations

from typing import Literal

from pydantic import Field, ValidationInfo, field_validator, model_serializer, model_validator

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
SURFACES = WONG_SURFACES + ISO_CLASSES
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
    """A rectangular cleat (P Figs 4-6) whose two top corners are rounded with
    `corner_radius_mm`, so the road's outward normal is defined everywhere the tyre touches."""

    width_mm: float = Field(25.0, gt=0, le=1000)
    height_mm: float = Field(10.0, gt=0, le=200)
    corner_radius_mm: float = Field(2.0, gt=0, le=50)

    @model_validator(mode="after")
    def _corner_fits(self) -> CleatCfg:
        r_max = min(self.width_mm / 2.0, self.height_mm)
        if self.corner_radius_mm > r_max:
            raise ValueError(
                f"corner_radius_mm={self.corner_radius_mm} does not fit the cleat; allowed "
                f"0 < corner_radius_mm <= min(width_mm/2, height_mm) = {r_max:g}"
            )
        return self


class CrgCfg(Strict):
    """Where the wheel runs on an OpenCRG road: its track centre at v = lateral_offset_m of the
    file's reference line (v positive to the left, as OpenCRG's); and what to do with missing
    heights (NaN) inside the tyre's band (road/surface_roads.py): `refuse` (exit 2, the count
    and the first place), or fill them as OpenCRG's own grid NaN modes do (its loader,
    crgLoaderHandleNaNs): `keep_last` (grid_nan_mode 2: each NaN takes the height of its
    neighbour towards the cross section's right, v decreasing, or at the right edge the first
    height to its left) or `set_zero` (grid_nan_mode 1: 0 m, OpenCRG's grid_nan_offset at its
    default)."""

    lateral_offset_m: float = Field(0.0, ge=-100, le=100)
    nan_mode: Literal["refuse", "keep_last", "set_zero"] = "refuse"


class RoadCfg(Strict):
    profile: Literal["psd", "cleat", "flat", "file", "crg"] = "psd"
    # across the tread: `coherent` = the profile extruded along y (the paper's road); `isotropic`
    # = a 2-D random field whose every track has the surface's PSD and whose tracks decorrelate
    # with distance as an isotropic surface's do (road/surface3d.py; psd profiles only)
    transverse: Literal["coherent", "isotropic"] = "coherent"
    surface: Surface = "smooth_runway"
    seed: int = Field(1, ge=0)
    # spacing_mm comes before band_cycles_per_m: the band's Nyquist check reads it.
    spacing_mm: float = Field(5.0, gt=0, le=1000)
    band_cycles_per_m: tuple[float, float] = (0.09, 4.5)
    cleat: CleatCfg = CleatCfg()
    crg: CrgCfg = CrgCfg()
    file: str | None = Field(None, validate_default=True)
    flat_length_m: Literal["auto"] | float = "auto"
    # 3 / (2π ζ f0) with f0 = 25 Hz, ζ = 0.05: the start's ring-down (PHYSICS §5.3)
    flat_time_s: float = Field(0.382, gt=0, le=100)
    transition_length_m: Literal["auto"] | float = "auto"
    transition_revolutions: float = Field(2.0, gt=0, le=100)
    fade_in_fraction: float = Field(0.5, gt=0, le=1)
    # a whole number of revolutions, or below 1 for a short check run (validator below)
    calc_revolutions: float = Field(3, ge=0.25, le=100)
    run_out_m: float = Field(1.0, ge=0, le=100)

    @field_validator("band_cycles_per_m")
    @classmethod
    def _band(cls, v: tuple[float, float], info: ValidationInfo) -> tuple[float, float]:
        lo, hi = v
        if not (lo > 0 and hi > lo):
            raise ValueError("must be two frequencies lo, hi with 0 < lo < hi, in cycles/m")
        spacing_mm = info.data.get("spacing_mm")
        if spacing_mm is not None:
            nyquist = 1.0 / (2.0 * spacing_mm * 1e-3)
            if hi > nyquist:
                raise ValueError(
                    f"upper limit {hi} cycles/m is above the Nyquist frequency {nyquist:g} "
                    f"cycles/m of spacing_mm={spacing_mm}; lower it or refine spacing_mm"
                )
        return v

    @field_validator("flat_length_m", "transition_length_m")
    @classmethod
    def _length(cls, v, info: ValidationInfo):
        if v != "auto" and not (v >= 0 and v < 1e5):
            raise ValueError("must be 'auto' or a length >= 0 m (and below 1e5 m)")
        return v

    @field_validator("calc_revolutions")
    @classmethod
    def _whole_revolutions(cls, v: float) -> float:
        # the metric sums whole revolutions (P 21-22): the fraction of 2.5 would be simulated and
        # dropped; below one revolution postprocess takes the calculation length as one window
        if v >= 1 and abs(v - round(v)) > 1e-9:
            raise ValueError("must be a whole number of revolutions (the paper uses 3), or below 1 "
                             "for a short check run (one partial-revolution window)")
        return float(round(v)) if v >= 1 else float(v)

    @model_validator(mode="after")
    def _cleat_is_sampled(self) -> RoadCfg:
        if self.profile == "cleat" and self.cleat.width_mm < 2 * self.spacing_mm:
            raise ValueError(
                f"cleat.width_mm = {self.cleat.width_mm:g} mm is narrower than two road samples "
                f"(spacing_mm = {self.spacing_mm:g} mm): the profile could not draw it; refine "
                f"spacing_mm to <= {self.cleat.width_mm / 2:g} mm")
        return self

    @field_validator("file")
    @classmethod
    def _file(cls, v: str | None, info: ValidationInfo) -> str | None:
        if info.data.get("profile") == "file" and not v:
            raise ValueError("profile 'file' needs road.file: a CSV with header x_m,z_m (a profile) "
                             "or x_m,y_m,z_m (a height grid)")
        if info.data.get("profile") == "crg" and not v:
            raise ValueError("profile 'crg' needs road.file: an OpenCRG file (.crg)")
        return v

    @model_validator(mode="after")
    def _transverse_needs_psd(self) -> RoadCfg:
        if self.transverse == "isotropic" and self.profile != "psd":
            raise ValueError(
                f"road.transverse = isotropic synthesises a random surface and needs road.profile: psd "
                f"(got {self.profile!r}); a measured 3-D road is road.profile: crg or a file with "
                "header x_m,y_m,z_m")
        return self

    @model_serializer(mode="wrap")
    def _nan_mode_for_measured_roads_only(self, handler):
        # crg.nan_mode enters the dump (and so the stage's inputs hash, config.section) only for
        # the measured roads, whose reading it came with (issue 34: the band rule, the datum):
        # their road.h5 changed, so their hash does; every other road keeps the hash it had, and
        # the archived studies still match.
        data = handler(self)
        if self.profile not in ("crg", "file"):
            data["crg"].pop("nan_mode", None)
        return data
