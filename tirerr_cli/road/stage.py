"""gen-road: config -> RUN/road.h5 (CONTRACT: road.h5; PHYSICS §4).

Writes the profile along x (P Figs 10-11), the target PSD of the surface (P 11) beside a Welch
estimate of the stationary road actually generated, the section lengths, and the IRI of the
calculation section (ASTM E1926).
"""

from __future__ import annotations

import logging
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..config import ConfigError
from . import iri as iri_mod
from .estimate import welch_psd_m3
from .placement import Profile
from .profiles import build_profile
from .psd import surface_psd
from .sections import Sections, outer_diameter_m, road_sections
from .synth import MAX_SAMPLES, record_samples

log = logging.getLogger("tirerr")

# Config sections this stage reads (dotted); they enter its inputs hash (stages.STAGES).
CONFIG_SECTIONS = (
    "road",
    "vehicle.speed_kmh",
    "tyre.size",
)


def data_files(cfg) -> list[Path]:
    """The measured road, for profiles 'file' and 'crg' (its content enters the inputs hash)."""
    if cfg.road.profile not in ("file", "crg"):
        return []
    p = Path(cfg.road.file)
    if not p.is_file():
        what = ("an OpenCRG file" if cfg.road.profile == "crg"
                else "a CSV with header x_m,z_m (a profile) or x_m,y_m,z_m (a height grid)")
        raise ConfigError(f"road.file {p}: file not found; road.file must name {what}")
    return [p]


@dataclass
class Road:
    profile: Profile
    sections: Sections
    psd_n_cycles_per_m: np.ndarray
    psd_target_m3: np.ndarray
    psd_estimate_m3: np.ndarray
    psd_target_model: str
    variance_target_m2: float  # ∫ S over the band (psd), else nan
    variance_record_m2: float  # variance of the record whose PSD was estimated
    iri_m_per_km: float
    surface: str


def _check_size(cfg, sec: Sections) -> None:
    dx = cfg.road.spacing_mm * 1e-3
    n = sec.total_length_m / dx
    if cfg.road.profile == "psd":
        n = max(n, record_samples(sec.rough_length_m, dx, tuple(cfg.road.band_cycles_per_m)))
    if n > MAX_SAMPLES:
        raise ConfigError(
            f"road.spacing_mm: {cfg.road.spacing_mm} mm needs {n:.3g} samples for this road "
            f"(at most {MAX_SAMPLES:.0e}); use a coarser spacing or a higher band_cycles_per_m lower limit"
        )


START_GAP_M = 0.5e-3  # the simulate stage sets the datum this far below the inflated tread


def _check_start_clear(cfg, prof: Profile) -> None:
    """The tyre stands at x = 0 with its lowest tread point START_GAP_M above the datum; a
    road that rises into the tyre there (no flat length and no fade-in) would start the load
    step with the tread inside the road, which the penalty contact throws out (a blow-up).
    Refused here, with the nominal tread circle of diameter D as the tyre's shape."""
    r = 0.5 * outer_diameter_m(cfg.tyre.size)
    # a 3-D road: its highest point across the width at each x
    x, z = prof.x_m, (prof.z_m if prof.surface_z_m is None else prof.surface_z_m.max(axis=1))
    sel = np.abs(x) <= 0.5 * r
    if not sel.any():
        return
    clearance = START_GAP_M + r - np.sqrt(r * r - x[sel] ** 2)
    over = z[sel] - clearance
    i = int(np.argmax(over))
    if over[i] > 0.0:
        raise ConfigError(
            f"road: the road rises {z[sel][i] * 1e3:.2f} mm at x = {x[sel][i]:.3f} m, into the tyre "
            f"standing at the start (its tread is {clearance[i] * 1e3:.2f} mm above the datum there): "
            "give road.flat_length_m > 0 or a transition_length_m that fades the roughness in")


def build_road(cfg) -> Road:
    """Everything road.h5 holds, computed from the config (no file written)."""
    sec = road_sections(cfg)
    _check_size(cfg, sec)
    prof = build_profile(cfg, sec)
    _check_start_clear(cfg, prof)
    road = cfg.road
    dx = prof.spacing_m
    n, est = welch_psd_m3(prof.record_z_m, dx)
    if prof.kind == "psd":
        psd = surface_psd(road.surface)
        lo, hi = road.band_cycles_per_m
        target = np.where((n >= lo) & (n <= hi), psd.spatial_m3(np.where(n > 0, n, 1.0)), 0.0)
        model, var_t, surface = (
            f"{psd.name}: S = {psd.csp:g} n^-{psd.n_exponent:g}, band [{lo:g}, {hi:g}]",
            psd.band_variance_m2(lo, hi),
            road.surface,
        )
    elif prof.kind == "flat":
        target, model, var_t, surface = np.zeros_like(n), "flat: S = 0", 0.0, "flat"
    else:  # a cleat or a measured road has no model spectrum
        target, model, var_t, surface = np.full_like(n, np.nan), "none", float("nan"), prof.kind
    iri = iri_mod.iri_m_per_km(prof.uniform_z_m, dx, sec.calc_start_m, sec.calc_end_m, init="rest")
    return Road(
        prof, sec, n, target, est, model, var_t, float(np.var(prof.record_z_m)), iri, surface
    )


def write_road(f, cfg, r: Road) -> None:
    """Fill an open road.h5 (CONTRACT names, plus extras documented here)."""
    sec, prof, road = r.sections, r.profile, cfg.road
    g = f.create_group("profile")
    g.create_dataset("x_m", data=prof.x_m)
    g.create_dataset("z_m", data=prof.z_m)
    g.attrs["uniform_spacing"] = prof.kind != "cleat"
    p = f.create_group("psd")
    p.create_dataset("n_cycles_per_m", data=r.psd_n_cycles_per_m)
    p.create_dataset("target_m3", data=r.psd_target_m3)
    p.create_dataset("estimate_m3", data=r.psd_estimate_m3)
    p.attrs["one_sided"] = True
    p.attrs["estimator"] = "scipy.signal.welch, Hann, 50 % overlap, density, one-sided"
    p.attrs["target_model"] = r.psd_target_model
    p.attrs["variance_target_m2"] = r.variance_target_m2
    p.attrs["variance_record_m2"] = r.variance_record_m2
    p.attrs["record_length_m"] = prof.record_z_m.size * prof.spacing_m
    if prof.surface_z_m is not None:
        sg = f.create_group("surface")
        sg.create_dataset("x_m", data=prof.x_m)
        sg.create_dataset("y_m", data=prof.surface_y_m)
        sg.create_dataset("z_m", data=prof.surface_z_m)
        sg.attrs["layout"] = "z_m[i, j] at (x_m[i], y_m[j]), bilinear; y across the tread, 0 at its centre"
        sg.attrs["centre_track"] = "/profile/z_m is z(x, y = 0)"
    a = f.attrs
    a["profile"] = prof.kind
    a["transverse"] = ("isotropic" if prof.kind == "psd" and prof.surface_z_m is not None
                       else "measured" if prof.surface_z_m is not None else "coherent")
    if road.profile in ("file", "crg"):
        a["file"] = str(road.file)
    if road.profile == "crg":
        a["crg_lateral_offset_m"] = float(road.crg.lateral_offset_m)
    a["surface"] = r.surface
    a["seed"] = int(road.seed)
    a["spacing_m"] = prof.spacing_m
    a["band_cycles_per_m"] = np.asarray(road.band_cycles_per_m, dtype=float)
    a["flat_length_m"] = sec.flat_length_m
    a["transition_length_m"] = sec.transition_length_m
    a["fade_in_length_m"] = sec.fade_in_length_m
    a["calc_start_m"] = sec.calc_start_m
    a["calc_length_m"] = sec.calc_length_m
    a["calc_revolutions"] = float(road.calc_revolutions)
    a["run_out_m"] = sec.run_out_m
    a["total_length_m"] = float(prof.x_m[-1])
    a["outer_diameter_m"] = outer_diameter_m(cfg.tyre.size)
    a["circumference_m"] = sec.circumference_m
    a["flat_length_rule"] = (
        f"auto: v * flat_time_s ({road.flat_time_s:g} s, the rolling start's ring-down)" if road.flat_length_m == "auto" else "config"
    )
    a["transition_length_rule"] = (
        f"auto: {road.transition_revolutions:g} revolutions"
        if road.transition_length_m == "auto"
        else "config"
    )
    a["iri_m_per_km"] = r.iri_m_per_km
    a["iri_from_m"] = sec.calc_start_m
    a["iri_to_m"] = sec.calc_end_m
    if prof.kind == "cleat":
        c = road.cleat
        a["cleat_start_m"] = sec.flat_length_m
        a["cleat_width_m"] = c.width_mm * 1e-3
        a["cleat_height_m"] = c.height_mm * 1e-3
        a["cleat_corner_radius_m"] = c.corner_radius_mm * 1e-3


def run(ctx) -> None:
    r = build_road(ctx.cfg)
    s = r.sections
    log.info(
        "road %s: flat %.2f m, transition %.2f m, calc %.2f m from %.2f m, total %.2f m, IRI %.3g m/km",
        r.surface,
        s.flat_length_m,
        s.transition_length_m,
        s.calc_length_m,
        s.calc_start_m,
        float(r.profile.x_m[-1]),
        r.iri_m_per_km,
    )
    if s.transition_length_m == 0 and r.profile.kind in ("psd", "file", "crg"):
        log.warning(
            "road.transition_length_m = 0: the roughness starts with a step at the end of the flat length"
        )
    with ctx.open_artefact() as f:
        write_road(f, ctx.cfg, r)
