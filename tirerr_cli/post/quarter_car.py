"""The vehicle side checked: a linear quarter car on the run's own road (issue 34, part 3;
PHYSICS §5.5).

Sprung mass m_s on the suspension (k_s, c_s) over the unsprung mass m_u (rim and tyre), the
tyre a point spring k_t on the road height under the axle, z_r(x) at x = v t:

    m_s z_s'' = -k_s (z_s - z_u) - c_s (z_s' - z_u')
    m_u z_u'' =  k_s (z_s - z_u) + c_s (z_s' - z_u') - k_t (z_u - z_r)

from rest at the static equilibrium on the flat start. The damper dissipates c_s (z_s' - z_u')²;
per metre over a window [x_lo, x_hi] that is (c_s / (x_hi - x_lo)) ∫ (z_s' - z_u')² dt. The
road enters as the polyline it is sampled as (a first-order hold: scipy's lsim is exact for it),
so the linear model sees every wavelength the FE tyre sees and none it does not, and what
parts the two is the tyre: its contact length filters short waves (enveloping), it leaves the
road where the linear spring would pull, and it damps itself.

A sine road z_r = A sin(2π x / λ) gives the closed form of :func:`sine_dissipation_per_m`
(the steady-state transfer from road height to relative velocity), which the test holds the
time-domain result to.
"""

from __future__ import annotations

import numpy as np
from scipy import signal

# the time grid: at least this many samples a second (the wheel hop is ~15 Hz, the road's band
# at 90 km/h reaches ~110 Hz), and never coarser than the road's own samples
MIN_RATE_HZ = 10_000.0


def state_space(m_s: float, m_u: float, k_s: float, c_s: float, k_t: float) -> signal.StateSpace:
    """States (z_s, z_u, z_s', z_u'), input z_r, output the suspension's relative velocity."""
    A = np.array([
        [0.0, 0.0, 1.0, 0.0],
        [0.0, 0.0, 0.0, 1.0],
        [-k_s / m_s, k_s / m_s, -c_s / m_s, c_s / m_s],
        [k_s / m_u, -(k_s + k_t) / m_u, c_s / m_u, -c_s / m_u],
    ])
    B = np.array([[0.0], [0.0], [0.0], [k_t / m_u]])
    C = np.array([[0.0, 0.0, 1.0, -1.0]])
    return signal.StateSpace(A, B, C, np.zeros((1, 1)))


def relative_velocity(x_m: np.ndarray, z_m: np.ndarray, speed_m_s: float, m_s: float, m_u: float,
                      k_s: float, c_s: float, k_t: float, x_end_m: float | None = None):
    """(x, z_s' - z_u') along the road from its first sample to x_end_m, from rest."""
    x_m = np.asarray(x_m, float)
    z_m = np.asarray(z_m, float) - float(z_m[0])   # the static state on the start's height
    x_end = float(x_m[-1] if x_end_m is None else min(x_end_m, x_m[-1]))
    # the road's typical spacing, not its shortest segment (a cleat's 1 um drafts would ask for
    # millions of samples): the grid resolves every wavelength the road is sampled at
    dx = min(float(np.median(np.diff(x_m))), speed_m_s / MIN_RATE_HZ)
    n = int(np.ceil((x_end - x_m[0]) / dx)) + 1
    xs = np.linspace(x_m[0], x_end, n)
    # the polyline's own vertices are on the grid only where the grid is finer than the road;
    # between them the input is linear, as lsim's first-order hold takes it
    zs = np.interp(xs, x_m, z_m)
    t = (xs - xs[0]) / speed_m_s
    _, y, _ = signal.lsim(state_space(m_s, m_u, k_s, c_s, k_t), zs, t, interp=True)
    return xs, np.asarray(y, float).ravel()


def damper_dissipation_per_m(x_m, z_m, speed_m_s: float, m_s: float, m_u: float, k_s: float, c_s: float,
                             k_t: float, x_lo_m: float, x_hi_m: float) -> float:
    """The linear quarter car's damper dissipation per metre (J/m) over [x_lo_m, x_hi_m]."""
    if not (x_hi_m > x_lo_m):
        raise ValueError(f"empty window [{x_lo_m}, {x_hi_m}] m")
    xs, y = relative_velocity(x_m, z_m, speed_m_s, m_s, m_u, k_s, c_s, k_t, x_end_m=x_hi_m)
    inside = (xs >= x_lo_m) & (xs <= x_hi_m)
    t = xs[inside] / speed_m_s
    return float(c_s * np.trapezoid(y[inside] ** 2, t) / (x_hi_m - x_lo_m))


def sine_dissipation_per_m(amplitude_m: float, wavelength_m: float, speed_m_s: float, m_s: float,
                           m_u: float, k_s: float, c_s: float, k_t: float) -> float:
    """Closed form for a sine road at steady state: ½ c_s |H(iω)|² A² / v per metre, with
    ω = 2π v / λ and H the transfer from road height to relative velocity (the 2-DOF system's
    frequency response, solved directly)."""
    w = 2.0 * np.pi * speed_m_s / wavelength_m
    # (-ω² M + iω C + K) Z = F z_r, Z = (z_s, z_u)
    K = np.array([[k_s, -k_s], [-k_s, k_s + k_t]])
    C = np.array([[c_s, -c_s], [-c_s, c_s]])
    M = np.diag([m_s, m_u])
    Z = np.linalg.solve(-w * w * M + 1j * w * C + K, np.array([0.0, k_t]))
    h = 1j * w * (Z[0] - Z[1])
    return float(0.5 * c_s * abs(h) ** 2 * amplitude_m ** 2 / speed_m_s)
