"""The linear quarter car of postprocess (post/quarter_car.py) against closed forms."""

import numpy as np
import pytest

from tirerr_cli.post import quarter_car as qc

# the paper tyre's quarter car: chassis 270 kg, rim + tyre 24.4 kg, 30 kN/m, 1500 N s/m, 195.5 N/mm
CAR = dict(m_s=270.0, m_u=24.4, k_s=30_000.0, c_s=1500.0, k_t=195_500.0)


@pytest.mark.parametrize("wavelength_m, speed_m_s", [(5.0, 16.7), (0.8, 25.0), (20.0, 8.3)])
def test_sine_road_meets_the_closed_form(wavelength_m, speed_m_s):
    """Time domain from rest, a window far after the start (the slowest mode, ~1.5 Hz with
    ζ ≈ 0.25, has decayed), against ½ c_s |H|² A² / v: within 0.5 %."""
    A = 0.005
    x = np.arange(0.0, 150.0, 0.005)
    z = A * np.sin(2 * np.pi * x / wavelength_m)
    x_lo = 100.0
    x_hi = x_lo + wavelength_m * np.floor(40.0 / wavelength_m)   # whole periods
    got = qc.damper_dissipation_per_m(x, z, speed_m_s, x_lo_m=x_lo, x_hi_m=x_hi, **CAR)
    want = qc.sine_dissipation_per_m(A, wavelength_m, speed_m_s, **CAR)
    assert got == pytest.approx(want, rel=5e-3)


def test_frequency_response_limits():
    """Independent checks of the closed form: a stiff tyre (k_t -> inf) is the single-mass
    car on the road, |H|² = ω² r⁴ / ((1 - r²)² + (2ζr)²) with r = ω/ω_n, ζ = c/(2 sqrt(k m))."""
    v, lam, A = 10.0, 3.0, 0.01
    stiff = dict(CAR, k_t=1e12)
    w = 2 * np.pi * v / lam
    wn = np.sqrt(CAR["k_s"] / CAR["m_s"])
    zeta = CAR["c_s"] / (2 * np.sqrt(CAR["k_s"] * CAR["m_s"]))
    r = w / wn
    h2 = w ** 2 * r ** 4 / ((1 - r ** 2) ** 2 + (2 * zeta * r) ** 2)
    want = 0.5 * CAR["c_s"] * h2 * A ** 2 / v
    assert qc.sine_dissipation_per_m(A, lam, v, **stiff) == pytest.approx(want, rel=1e-6)


def test_a_flat_road_dissipates_nothing_and_scales_with_amplitude_squared():
    x = np.arange(0.0, 50.0, 0.005)
    assert qc.damper_dissipation_per_m(x, np.zeros_like(x), 16.7, x_lo_m=10, x_hi_m=40, **CAR) == 0.0
    rng = np.random.default_rng(3)
    z = np.convolve(rng.standard_normal(x.size), np.ones(40) / 40, mode="same") * 1e-3
    e1 = qc.damper_dissipation_per_m(x, z, 16.7, x_lo_m=10, x_hi_m=40, **CAR)
    e2 = qc.damper_dissipation_per_m(x, 2 * z, 16.7, x_lo_m=10, x_hi_m=40, **CAR)
    assert e1 > 0 and e2 == pytest.approx(4 * e1, rel=1e-9)
    with pytest.raises(ValueError):
        qc.damper_dissipation_per_m(x, z, 16.7, x_lo_m=20, x_hi_m=20, **CAR)
