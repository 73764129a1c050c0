"""What every road profile shares (:mod:`.profiles` and the 3-D roads of :mod:`.surface_roads`
build on it, so imports run one way): the Profile record, the uniform x grid, the raised-cosine
fade-in, placing a stationary record after the flat length, and the length check of a measured
road.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..config import ConfigError
from .sections import Sections
from .synth import StationaryRoad


@dataclass
class Profile:
    kind: str
    x_m: np.ndarray  # strictly increasing, from 0
    z_m: np.ndarray
    spacing_m: float
    uniform_z_m: np.ndarray  # the profile on x = i · spacing (equal to z_m except for cleats)
    record_z_m: np.ndarray  # the stationary record whose PSD is estimated (before fade-in)
    stationary: StationaryRoad | None = None  # psd profiles only
    # a 3-D road (surface_roads.py): heights (len(x_m), len(surface_y_m)) on the tracks y; z_m
    # is then its track under the wheel's centre (y = 0)
    surface_y_m: np.ndarray | None = None
    surface_z_m: np.ndarray | None = None


def uniform_x(length_m: float, spacing_m: float) -> np.ndarray:
    """x = i Δx from 0 to the first sample at or past `length_m`."""
    n = math.ceil(length_m / spacing_m - 1e-9) + 1
    return np.arange(n) * spacing_m


def fade_in(xi_m: np.ndarray, fade_m: float) -> np.ndarray:
    """Raised-cosine ramp: 0 for ξ <= 0, (1 - cos(π ξ / L)) / 2 on [0, L], 1 after."""
    xi = np.asarray(xi_m, dtype=float)
    if fade_m <= 0:
        return (xi >= 0).astype(float)
    s = np.clip(xi / fade_m, 0.0, 1.0)
    return 0.5 * (1.0 - np.cos(np.pi * s))


def _grid_offset(flat_m: float, dx: float) -> tuple[int, float]:
    """flat = m Δx + δ with 0 <= δ < Δx (a flat length on the grid gives δ = 0 exactly)."""
    q = flat_m / dx
    m = round(q) if abs(q - round(q)) < 1e-9 else math.floor(q)
    return m, max(0.0, flat_m - m * dx)


def place_record(x: np.ndarray, sec: Sections, dx: float, samples) -> tuple[np.ndarray, np.ndarray]:
    """A stationary record (``samples(delay_m)``: its samples, 1-D, or one column per track)
    on the road's grid x: zero on the flat length, faded in after it; and the undelayed record
    (whose PSD is estimated)."""
    m, delta = _grid_offset(sec.flat_length_m, dx)
    # x_i - flat = (i - m) Δx - δ: sample j = i - m of the record delayed by δ.
    r = samples(delta)
    w = fade_in(x[m:] - sec.flat_length_m, sec.fade_in_length_m)
    z = np.zeros((x.size,) + r.shape[1:])
    z[m:] = r[: x.size - m] * w.reshape((-1,) + (1,) * (r.ndim - 1))
    return z, (r if delta == 0.0 else samples(0.0))


def check_covers(where: str, length_m: float, sec: Sections, what: str) -> None:
    """A measured road must cover the transition, calculation and run-out lengths."""
    need = sec.rough_length_m
    if length_m < need - 1e-9:
        raise ConfigError(
            f"{where}: the {what} is {length_m:.3f} m long but the road needs {need:.3f} m after "
            "the flat length (transition + calculation + run-out); give a longer one or shorten "
            "road.transition_length_m, road.calc_revolutions or road.run_out_m")
