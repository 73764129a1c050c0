"""International Roughness Index (ASTM E1926; PHYSICS §4).

The "golden car": a quarter car per unit sprung mass, k1 = 653 s⁻² (tyre), k2 = 63.3 s⁻²
(suspension), μ = 0.15 (unsprung / sprung mass), c = 6.0 s⁻¹ (damper), driven at 80 km/h
over the profile smoothed with a 250 mm moving average. IRI is the mean absolute relative
velocity of its suspension divided by the speed, mean|ż_s - ż_u| / v, in m/km.

As E1926 does, the model is driven by the *slope* of the smoothed profile, so its states are
slopes, Z = (ż_s, z̈_s, ż_u, z̈_u) / v, and |Z1 - Z3| is the rectified slope. The slope is
constant over each sample interval, so the exact discrete update is

    Z(i+1) = ST Z(i) + PR u(i),   ST = expm(A Δt),   PR = A⁻¹ (ST - I) B,   Δt = Δx / v.

The moving-average slope over the base L = K Δx is u(i) = (z(i+K) - z(i)) / L, the slope of
the smoothed profile at x(i) + L/2.
"""

from __future__ import annotations

import math

import numpy as np
from scipy.linalg import expm

K1_PER_S2 = 653.0
K2_PER_S2 = 63.3
MU = 0.15
C_PER_S = 6.0
SPEED_M_S = 80.0 / 3.6
BASE_LENGTH_M = 0.25
INIT_LENGTH_M = 11.0  # E1926: initial slope from the first 11 m (0.5 s at 80 km/h)


def golden_car_matrices() -> tuple[np.ndarray, np.ndarray]:
    """A, B of ẏ = A y + B z_r with y = (z_s, ż_s, z_u, ż_u), per unit sprung mass."""
    k1, k2, mu, c = K1_PER_S2, K2_PER_S2, MU, C_PER_S
    a = np.array(
        [
            [0.0, 1.0, 0.0, 0.0],
            [-k2, -c, k2, c],
            [0.0, 0.0, 0.0, 1.0],
            [k2 / mu, c / mu, -(k1 + k2) / mu, -c / mu],
        ]
    )
    b = np.array([0.0, 0.0, 0.0, k1 / mu])
    return a, b


def transition_matrices(spacing_m: float) -> tuple[np.ndarray, np.ndarray]:
    """ST = expm(A Δt), PR = A⁻¹ (ST - I) B for Δt = Δx / v (E1926)."""
    a, b = golden_car_matrices()
    st = expm(a * (spacing_m / SPEED_M_S))
    pr = np.linalg.solve(a, (st - np.eye(4)) @ b)
    return st, pr


def base_samples(spacing_m: float) -> int:
    """K: samples spanned by the 250 mm moving average (1 where the spacing is coarser)."""
    return max(1, round(BASE_LENGTH_M / spacing_m))


def smoothed_slope(z_m: np.ndarray, spacing_m: float) -> np.ndarray:
    """u(i) = (z(i+K) - z(i)) / (K Δx): slope of the 250 mm moving average (E1926)."""
    k = base_samples(spacing_m)
    z = np.asarray(z_m, dtype=float)
    return (z[k:] - z[:-k]) / (k * spacing_m)


def rectified_slope(z_m: np.ndarray, spacing_m: float, init: str = "rest") -> np.ndarray:
    """|Z1 - Z3| after each step (m/m), one value per smoothed-slope sample.

    init="rest": the car starts at rest on a level road, exact for roads that begin flat (all
    roads of this stage do). init="e1926": Z1 = Z3 = slope over the first 11 m, Z2 = Z4 = 0,
    the standard's start on a profile of unknown lead-in.
    """
    st, pr = transition_matrices(spacing_m)
    u = smoothed_slope(z_m, spacing_m)
    if init == "rest":
        z1 = z2 = z3 = z4 = 0.0
    elif init == "e1926":
        a = min(round(INIT_LENGTH_M / spacing_m), len(z_m) - 1)
        z1 = z3 = float((z_m[a] - z_m[0]) / (a * spacing_m)) if a > 0 else 0.0
        z2 = z4 = 0.0
    else:
        raise ValueError(f"init must be 'rest' or 'e1926', got {init!r}")
    (s00, s01, s02, s03), (s10, s11, s12, s13), (s20, s21, s22, s23), (s30, s31, s32, s33) = (
        st.tolist()
    )
    p0, p1, p2, p3 = pr.tolist()
    out = []
    append = out.append
    # A plain scalar loop: a 4-state recursion is cheap, and this is the E1926 algorithm as written.
    for ui in u.tolist():
        z1, z2, z3, z4 = (
            s00 * z1 + s01 * z2 + s02 * z3 + s03 * z4 + p0 * ui,
            s10 * z1 + s11 * z2 + s12 * z3 + s13 * z4 + p1 * ui,
            s20 * z1 + s21 * z2 + s22 * z3 + s23 * z4 + p2 * ui,
            s30 * z1 + s31 * z2 + s32 * z3 + s33 * z4 + p3 * ui,
        )
        append(abs(z1 - z3))
    return np.asarray(out)


def iri_m_per_km(
    z_m: np.ndarray,
    spacing_m: float,
    x_from_m: float | None = None,
    x_to_m: float | None = None,
    init: str = "rest",
) -> float:
    """IRI (m/km) of a profile sampled at `spacing_m` from x = 0, averaged over the steps whose
    smoothed-slope position x(i) + L/2 lies in [x_from_m, x_to_m) (the whole profile by default).
    The golden car runs over the whole profile, so it enters the window with the state the road
    before it left."""
    k = base_samples(spacing_m)
    z = np.asarray(z_m, dtype=float)
    if x_to_m is not None:  # the car need not run past the window
        z = z[: max(0, math.ceil(x_to_m / spacing_m)) + k + 2]
    rs = rectified_slope(z, spacing_m, init)
    if rs.size == 0:
        raise ValueError("profile shorter than the 250 mm moving-average base")
    x_c = (np.arange(rs.size) + 0.5 * k) * spacing_m
    sel = np.ones(rs.size, dtype=bool)
    if x_from_m is not None:
        sel &= x_c >= x_from_m
    if x_to_m is not None:
        sel &= x_c < x_to_m
    if not sel.any():
        raise ValueError(f"no profile samples in [{x_from_m}, {x_to_m}) m")
    return float(1000.0 * rs[sel].mean())
