"""Road profiles along x (P Figs 10-11): `psd`, `flat`, `cleat`, `file`.

Every profile starts at x = 0 on the flat road datum z = 0 and runs over the sections of
:mod:`.sections`. z is the road height above the datum, in m.

* psd: a stationary random road r(ξ) (P 13-19), ξ = x - flat_length_m, faded in by
  w(ξ) = (1 - cos(π ξ / L_fade)) / 2 over the first `fade_in_fraction` of the transition,
  and 0 on the flat length. r is evaluated exactly at ξ (band-limited Fourier shift), so the
  unevenness under the tyre is the same function of ξ whatever the flat length (speed) is.
* flat: z = 0.
* cleat: a rectangle `width_mm` × `height_mm` from x = flat_length_m (P Figs 4-6), top corners
  rounded with `corner_radius_mm`. Its faces are vertical up to a draft of CLEAT_DRAFT_M, so x
  stays strictly increasing; the outline is sampled exactly (arcs by ARC_SEGMENTS chords) and
  the rest of the road at the spacing, so x is not uniform on this profile.
* file: a measured profile (CSV `x_m,z_m`, heights above the flat datum), shifted so that its
  first point sits at the end of the flat length, linearly resampled to the spacing and faded
  in like a psd road. It must cover the transition, calculation and run-out lengths.

Every profile but the cleat is sampled uniformly at `spacing_mm` from x = 0.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from ..config import ConfigError
from . import surface_roads
from .placement import Profile, check_covers, fade_in, place_record, uniform_x
from .psd import surface_psd
from .sections import Sections
from .synth import StationaryRoad

CLEAT_DRAFT_M = 1e-6
ARC_SEGMENTS = 16


def psd_profile(cfg, sec: Sections) -> Profile:
    road = cfg.road
    dx = road.spacing_mm * 1e-3
    x = uniform_x(sec.total_length_m, dx)
    psd = surface_psd(road.surface)
    stationary = StationaryRoad.generate(
        psd.spatial_m3, sec.rough_length_m + 2 * dx, dx, tuple(road.band_cycles_per_m), road.seed
    )
    z, record = place_record(x, sec, dx, stationary.samples)
    return Profile("psd", x, z, dx, z, record, stationary)


def flat_profile(cfg, sec: Sections) -> Profile:
    dx = cfg.road.spacing_mm * 1e-3
    x = uniform_x(sec.total_length_m, dx)
    z = np.zeros_like(x)
    return Profile("flat", x, z, dx, z, z)


def cleat_outline(
    x0_m: float, width_m: float, height_m: float, radius_m: float
) -> tuple[np.ndarray, np.ndarray]:
    """Points of the cleat from its front foot (x0, 0) to its rear foot (x0 + width, 0)."""
    e, r, h = CLEAT_DRAFT_M, radius_m, height_m
    x1 = x0_m + width_m
    th_front = np.linspace(np.pi, np.pi / 2, ARC_SEGMENTS + 1)
    th_rear = np.linspace(np.pi / 2, 0.0, ARC_SEGMENTS + 1)
    cx_f, cx_r, cz = x0_m + e + r, x1 - e - r, h - r
    xs = [np.array([x0_m]), cx_f + r * np.cos(th_front), cx_r + r * np.cos(th_rear), np.array([x1])]
    zs = [np.array([0.0]), cz + r * np.sin(th_front), cz + r * np.sin(th_rear), np.array([0.0])]
    if cx_r - cx_f <= 1e-12:  # r = width/2: the two arcs meet at the top
        xs[2], zs[2] = xs[2][1:], zs[2][1:]
    x, z = np.concatenate(xs), np.concatenate(zs)
    if r >= h - 1e-12:  # r = height: the vertical faces vanish, the arcs start at the feet
        x, z = x[1:-1], z[1:-1]
    return x, z


def cleat_profile(cfg, sec: Sections) -> Profile:
    road = cfg.road
    dx = road.spacing_mm * 1e-3
    xu = uniform_x(sec.total_length_m, dx)
    c = road.cleat
    x0, w = sec.flat_length_m, c.width_mm * 1e-3
    xc, zc = cleat_outline(x0, w, c.height_mm * 1e-3, c.corner_radius_mm * 1e-3)
    gap = 0.1 * CLEAT_DRAFT_M  # grid points this close to a foot would duplicate it
    keep = (xu < x0 - gap) | (xu > x0 + w + gap)
    x = np.concatenate([xu[keep & (xu < x0)], xc, xu[keep & (xu > x0)]])
    z = np.concatenate(
        [
            np.zeros(np.count_nonzero(keep & (xu < x0))),
            zc,
            np.zeros(np.count_nonzero(keep & (xu > x0))),
        ]
    )
    assert np.all(np.diff(x) > 0), "cleat profile x must be strictly increasing"
    zu = np.interp(xu, x, z)
    return Profile("cleat", x, z, dx, zu, zu)


def read_profile_csv(path: str | Path) -> tuple[np.ndarray, np.ndarray]:
    """A measured profile: header `x_m,z_m`, `#` comment lines and blank lines allowed,
    x strictly increasing, finite values, at least two points. Errors name file:line."""
    from .csv_rows import numeric_rows

    where = f"road.file {Path(path)}"
    xs: list[float] = []
    zs: list[float] = []
    for i, (xv, zv) in numeric_rows(path, ("x_m", "z_m"), "a CSV with header x_m,z_m"):
        if xs and not xv > xs[-1]:
            raise ConfigError(
                f"{where}:{i}: x_m must be strictly increasing, got {xv:g} after {xs[-1]:g}"
            )
        xs.append(xv)
        zs.append(zv)
    if len(xs) < 2:
        raise ConfigError(f"{where}: needs at least two data lines, got {len(xs)}")
    return np.asarray(xs), np.asarray(zs)


def file_profile(cfg, sec: Sections) -> Profile:
    road = cfg.road
    dx = road.spacing_mm * 1e-3
    xf, zf = read_profile_csv(road.file)
    xi_f = xf - xf[0]
    check_covers(f"road.file {road.file}", float(xi_f[-1]), sec, "profile")
    x = uniform_x(sec.total_length_m, dx)
    xi = x - sec.flat_length_m
    z = np.interp(xi, xi_f, zf) * fade_in(xi, sec.fade_in_length_m)
    # The measured profile itself, resampled from its first point, is the record whose PSD is shown.
    record = np.interp(np.arange(math.floor(xi_f[-1] / dx + 1e-9) + 1) * dx, xi_f, zf)
    return Profile("file", x, z, dx, z, record)


BUILDERS = {"psd": psd_profile, "flat": flat_profile, "cleat": cleat_profile, "file": file_profile}


def build_profile(cfg, sec: Sections) -> Profile:
    road = cfg.road
    if road.profile == "psd" and road.transverse == "isotropic":
        return surface_roads.isotropic_profile(cfg, sec)
    if road.profile == "crg" or (road.profile == "file" and surface_roads.is_grid_csv(road.file)):
        return surface_roads.grid_profile(cfg, sec)
    return BUILDERS[road.profile](cfg, sec)
