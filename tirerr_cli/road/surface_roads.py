"""3-D roads: a height field z(x, y) across the tyre's width instead of a profile extruded
along y (issue 19; the paper's §2.4 notes that a real road "is randomly uneven, not only in
the longitudinal direction but also in the transverse direction", then extrudes a 2-D profile).

Three sources, each on the road's own x grid (uniform at `spacing_mm` from x = 0, flat on the
flat length, faded in over the transition exactly as the 2-D profiles are, :mod:`.placement`):

* ``profile: psd`` with ``transverse: isotropic``: a random surface whose every track has the
  surface's PSD S(n) and whose tracks decorrelate with distance as an isotropic surface's do
  (:mod:`.surface3d`), on tracks ``spacing_mm`` apart over ±SURFACE_HALF_WIDTH · W (W the
  section width of ``tyre.size``).
* ``profile: crg``: an ASAM OpenCRG file read through pycrg (:mod:`.grid`); the wheel's track
  centre at ``road.crg.lateral_offset_m`` on the file's v axis; heights on the file's (u, v)
  grid, so a curved reference line is read with one warning (its curvature is not simulated)
  and its slope and banking are not applied (a grade is not roughness; :func:`.grid.read_crg`
  warns).
* ``profile: file`` with a CSV whose header is ``x_m,y_m,z_m``: the same grid in long format.

A measured grid (:func:`measured_strip`) is cut to the tyre's strip (±REQUIRED_HALF_WIDTH · W
about the track centre, one column beyond each side) and to the cross sections the run uses
(the transition, calculation and run-out lengths after the flat length: a shorter grid is
refused with both lengths). Of those heights:

* non-physical ones (|z| > MAX_HEIGHT_M, ±inf) are refused with their count and first place,
  and so are steps of more than MAX_STEP_M between neighbouring grid points (:mod:`.grid`);
  nothing of a misread file reaches the solver;
* NaN (missing data) matters only in the band the tyre covers: the track ± half the tread
  width (tyre.mesh.construction.tread_width_ratio · W) + BAND_MARGIN_M, with the column beyond
  each edge that a bilinear read there touches. NaN in it is refused with its count and first
  place, unless ``road.crg.nan_mode`` fills it as OpenCRG's own grid NaN modes do
  (``keep_last``, ``set_zero``; the file is read again with that mode). NaN beside the band
  takes the nearest height of its cross section (no tread node reaches it);
* an OpenCRG file's datum is their mean: OpenCRG stores heights relative to the reference
  line, often with an offset (the ASAM belgian_block's are near 2.1 m), and a constant is not
  roughness; left in, the fade-in would turn it into a ramp. A grid CSV's heights are heights
  above the flat datum, as a profile CSV's are.

The band decides only whether a road is refused; the heights a road gets depend on the strip
alone (tyre.size), which the stage's inputs hash holds.

The strip is shifted so its first u sits at the end of the flat length, linearly resampled in u
to the spacing and faded in like a profile. Its track under the wheel centre (y = 0, linear in
y between columns) is the profile every 2-D consumer reads (PSD estimate, IRI, figures); the
PSD shown is that track's over the cross sections the run uses.
"""

from __future__ import annotations

import logging
import math
from pathlib import Path

import numpy as np

from ..config import ConfigError
from .grid import (
    RoadGrid,
    band_columns,
    check_heights,
    check_steps,
    coord,
    crop_along,
    fill_nearest_along_v,
    place,
    read_crg,
    read_grid_csv,
    resample_along,
    track_strip,
)
from .placement import Profile, check_covers, fade_in, place_record, uniform_x
from .psd import surface_psd
from .sections import Sections, section_width_m

# The tread's contact nodes span ±0.49 W on the built meshes; a grid must cover ±0.55 W (the
# tread spreads a little under load) and a synthetic one is drawn over ±0.6 W.
REQUIRED_HALF_WIDTH = 0.55
SURFACE_HALF_WIDTH = 0.6
# The band whose heights a measured road must have: the track ± half the tread width and this
# margin (the tread spreads a little under load; issue 34).
BAND_MARGIN_M = 5e-3
GRID_CSV_HEADER = "x_m,y_m,z_m"

log = logging.getLogger("tirerr")


def is_grid_csv(path) -> bool:
    """Whether road.file is a height grid (header x_m,y_m,z_m) rather than a profile."""
    if not path or not Path(path).is_file():
        return False
    try:
        with open(path, encoding="utf-8-sig", errors="replace") as f:  # a BOM is not a header
            for line in f:
                s = line.strip()
                if s and not s.startswith("#"):
                    return [p.strip() for p in s.split(",")] == GRID_CSV_HEADER.split(",")
    except OSError:
        return False
    return False


def required_half_width_m(cfg) -> float:
    return REQUIRED_HALF_WIDTH * section_width_m(cfg.tyre.size)


def lateral_tracks_m(cfg) -> np.ndarray:
    """An odd number of tracks `spacing_mm` apart, symmetric about y = 0 (the centre track is
    a grid column, so the profile under the wheel centre is exact)."""
    dy = cfg.road.spacing_mm * 1e-3
    n_half = math.ceil(SURFACE_HALF_WIDTH * section_width_m(cfg.tyre.size) / dy - 1e-9)
    return dy * np.arange(-n_half, n_half + 1)


def centre_track(y_m: np.ndarray, zs: np.ndarray) -> np.ndarray:
    """z(x, 0): linear in y between the two columns either side of y = 0 (bilinear, as the
    contact reads the surface)."""
    j = int(np.clip(np.searchsorted(y_m, 0.0) - 1, 0, len(y_m) - 2))
    t = (0.0 - y_m[j]) / (y_m[j + 1] - y_m[j])
    return zs[:, j] * (1.0 - t) + zs[:, j + 1] * t


def isotropic_profile(cfg, sec: Sections) -> Profile:
    from .surface3d import StationarySurface

    road = cfg.road
    dx = road.spacing_mm * 1e-3
    x = uniform_x(sec.total_length_m, dx)
    y = lateral_tracks_m(cfg)
    psd = surface_psd(road.surface)
    try:
        surf = StationarySurface.generate(psd, sec.rough_length_m + 2 * dx, dx,
                                          tuple(road.band_cycles_per_m), road.seed, y)
    except ValueError as exc:
        raise ConfigError(f"road.transverse: isotropic: {exc}; use a coarser road.spacing_mm or a "
                          "higher band_cycles_per_m lower limit") from None
    zs, record = place_record(x, sec, dx, surf.samples)
    c = len(y) // 2
    z = zs[:, c].copy()
    return Profile("psd", x, z, dx, z, record[:, c].copy(), None, y, zs)


def band_half_width_m(cfg) -> float:
    """Half the width of the band the tyre covers: half the tread width
    (tyre.mesh.construction.tread_width_ratio · W) + BAND_MARGIN_M."""
    return 0.5 * cfg.tyre.mesh.construction.tread_width_ratio * section_width_m(cfg.tyre.size) + BAND_MARGIN_M


def _refuse_missing(strip, band_half_m: float, where: str, offset: float) -> None:
    cols = band_columns(strip, band_half_m)
    miss = np.isnan(strip.z_m[:, cols])
    i, j = (int(k) for k in np.argwhere(miss)[0])
    v = strip.v_m[cols]
    raise ConfigError(
        f"{where}: {int(miss.sum())} heights are missing (NaN) in the band the tyre covers (v = "
        f"{coord(v[0] + offset)}..{coord(v[-1] + offset)} m: the track ± half the tread width + "
        f"{BAND_MARGIN_M * 1e3:g} mm, over the {strip.length_m:.3f} m the run uses), the first at "
        f"{place(strip, i, cols[j], offset)}; set road.crg.nan_mode: keep_last "
        "or set_zero to fill them as OpenCRG does, move road.crg.lateral_offset_m, or give a file "
        "with heights there")


def measured_strip(cfg, sec: Sections):
    """The measured grid's columns under the tyre over the length the run uses, checked
    (module docstring: the band rule, nan_mode, non-physical heights, the length), NaN outside
    the band filled, and its datum (mean height) removed: (strip, datum_m)."""
    road = cfg.road
    where = f"road.file {road.file}"
    crg = road.profile == "crg"
    if crg:
        grid, offset, key = read_crg(road.file), road.crg.lateral_offset_m, "road.crg.lateral_offset_m"
    else:  # a grid CSV: finite heights, the wheel on its y = 0
        grid, offset, key = read_grid_csv(road.file), 0.0, None
    strip = track_strip(grid, offset, required_half_width_m(cfg), where, offset_key=key)
    check_covers(where, strip.length_m, sec, "grid")
    strip = crop_along(strip, sec.rough_length_m)
    check_heights(strip, where, offset)  # before the NaN rule: a misread file says so first
    band = band_half_width_m(cfg)
    miss = np.isnan(strip.z_m[:, band_columns(strip, band)])
    if miss.any():
        if road.crg.nan_mode == "refuse" or not crg:
            _refuse_missing(strip, band, where, offset)
        filled = crop_along(track_strip(read_crg(road.file, road.crg.nan_mode, warn=False), offset,
                                        required_half_width_m(cfg), where, offset_key=key),
                            sec.rough_length_m)
        log.info("%s: %d missing heights in the tyre's band filled by OpenCRG's nan_mode %s",
                 where, int(miss.sum()), road.crg.nan_mode)
        strip = filled
        if np.isnan(strip.z_m[:, band_columns(strip, band)]).any():  # a cross section all NaN
            _refuse_missing(strip, band, where, offset)
    n_out = int(np.isnan(strip.z_m).sum())
    if n_out:
        log.info("%s: %d missing heights beside the tyre's band (outside ±%.1f mm) take the "
                 "nearest height of their cross section", where, n_out, band * 1e3)
        strip = RoadGrid(strip.u_m, strip.v_m, fill_nearest_along_v(strip.z_m), strip.source)
    check_heights(strip, where, offset)  # what a nan_mode filled in
    check_steps(strip, where, offset)
    # an OpenCRG file's heights are relative to its reference line, often with an offset: the
    # mean is taken off; a grid CSV's are heights above the flat datum, as a profile CSV's are
    # (a road constant across y then rolls as its profile: tests/sim/test_sim_surface_road.py)
    datum = float(np.mean(strip.z_m)) if crg else 0.0
    if crg:
        log.info("%s: heights taken relative to their mean under the tyre, %.6g m", where, datum)
    return strip, datum


def grid_profile(cfg, sec: Sections) -> Profile:
    road = cfg.road
    kind = "crg" if road.profile == "crg" else "file"
    strip, datum = measured_strip(cfg, sec)
    dx = road.spacing_mm * 1e-3
    x = uniform_x(sec.total_length_m, dx)
    xi = x - sec.flat_length_m
    zs = (resample_along(strip, np.clip(xi, 0.0, None)) - datum) * fade_in(xi, sec.fade_in_length_m)[:, None]
    y = np.asarray(strip.v_m, float)
    z = centre_track(y, zs)
    xi_rec = np.arange(math.floor(strip.length_m / dx + 1e-9) + 1) * dx
    record = centre_track(y, resample_along(strip, xi_rec)) - datum
    return Profile(kind, x, z, dx, z, record, None, y, zs)
