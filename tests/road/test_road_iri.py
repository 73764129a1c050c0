"""IRI (ASTM E1926 golden car) against the closed-form steady state of the linear 2-dof model.

Reference: the golden car's equations of motion per unit sprung mass,
    z̈s = -k2 (zs - zu) - c (żs - żu)
    μ z̈u = k2 (zs - zu) + c (żs - żu) - k1 (zu - zr),
solved in the frequency domain as a complex 2x2 system at the sinusoid's temporal frequency
ω = 2π v / λ (an independent path from the expm state-transition code). A sinusoid z = a sin
has the 250 mm moving-average slope amplitude 2π a/λ · |sinc(L/λ)|; the rectified relative
velocity of a sinusoidal steady state averages 2/π of its amplitude.
"""

import numpy as np
import pytest

from tirerr_cli.road import iri

K1, K2, MU, C = 653.0, 63.3, 0.15, 6.0
V = 80.0 / 3.6


def closed_form_iri_m_per_km(amplitude_m: float, wavelength_m: float) -> float:
    w = 2.0 * np.pi * V / wavelength_m
    jw = 1j * w
    m = np.array(
        [[-(w**2) + jw * C + K2, -(jw * C + K2)], [-(jw * C + K2), -MU * w**2 + jw * C + K2 + K1]]
    )
    zs, zu = np.linalg.solve(m, np.array([0.0, K1]))  # per unit road elevation
    rel_velocity = abs(jw * (zs - zu))  # |żs - żu| per metre of elevation
    smoothed_amplitude = amplitude_m * abs(
        np.sinc(0.25 / wavelength_m)
    )  # moving average of base 0.25 m
    return 1000.0 * (2.0 / np.pi) * rel_velocity * smoothed_amplitude / V


@pytest.mark.parametrize("wavelength_m", [20.0, 5.0, 1.3, 0.6])
@pytest.mark.parametrize("init", ["rest", "e1926"])
def test_sinusoid_matches_closed_form(wavelength_m, init):
    dx, a = 0.005, 0.004
    x = np.arange(int(400.0 / dx) + 1) * dx
    z = a * np.sin(2.0 * np.pi * x / wavelength_m)
    # Average over a whole number of wavelengths, long after the start transient (the slowest
    # mode, ~1.3 Hz with ζ ≈ 0.3, decays by e^-20 over the first 200 m).
    n_periods = int(150.0 / wavelength_m)
    got = iri.iri_m_per_km(z, dx, 220.0, 220.0 + n_periods * wavelength_m, init=init)
    ref = closed_form_iri_m_per_km(a, wavelength_m)
    # ZOH of the slope and sampling of |.| differ from the continuous answer by ~1e-5.
    assert got == pytest.approx(ref, rel=2e-4)


def test_flat_road_is_zero():
    z = np.zeros(20001)
    assert iri.iri_m_per_km(z, 0.005) == 0.0
    assert iri.iri_m_per_km(z, 0.005, init="e1926") == 0.0


def test_constant_grade_is_zero_with_e1926_start():
    # E1926 starts the car in the steady state of the initial grade: a constant slope gives no
    # relative motion, hence IRI 0 (up to rounding).
    x = np.arange(4001) * 0.005
    assert iri.iri_m_per_km(0.02 * x, 0.005, init="e1926") < 1e-9


def test_window_selection_and_units():
    dx = 0.01
    x = np.arange(int(420.0 / dx) + 1) * dx  # past the window by more than half the 250 mm base
    z = np.where(x > 150.0, 0.003 * np.sin(2 * np.pi * x / 4.0), 0.0)
    assert iri.iri_m_per_km(z, dx, 0.0, 140.0) == 0.0  # the car has not met the waves yet
    # 150 m (6.8 s) after the waves start, the transient has decayed by e^-20
    got = iri.iri_m_per_km(z, dx, 300.0, 400.0)
    assert got == pytest.approx(closed_form_iri_m_per_km(0.003, 4.0), rel=2e-4)
