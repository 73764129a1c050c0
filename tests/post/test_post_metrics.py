"""Rolling-resistance metrics against hand calculations (PHYSICS §5)."""

import numpy as np
import pytest

from tirerr_cli.post import metrics


def test_constant_force_energy_is_force_times_distance():
    x = np.linspace(0, 10, 1001)
    e = metrics.energy_abs_fx(x, np.full_like(x, -250.0))
    assert e[-1] == pytest.approx(2500.0, rel=1e-12)
    assert metrics.rr_over(x, e, 2.0, 7.0) == pytest.approx(250.0, rel=1e-12)


def test_sinusoidal_force_abs_and_signed_metrics():
    # Fx = A sin(2πx/λ) over whole periods: mean |Fx| = 2A/π, mean Fx = 0 (P 3 vs signed mean)
    A, lam = 100.0, 0.5
    x = np.linspace(0, 10 * lam, 200001)
    fx = A * np.sin(2 * np.pi * x / lam)
    e = metrics.energy_abs_fx(x, fx)
    w = metrics.work_signed_fx(x, fx)
    L = x[-1]
    assert e[-1] / L == pytest.approx(2 * A / np.pi, rel=1e-6)
    assert abs(w[-1] / L) < 1e-6 * A


def test_revolutions_from_rim_angle():
    R = 0.35
    x = np.linspace(0, 10, 5001)
    ang = x / R
    b = metrics.revolution_bounds(x, ang, 1.0, 3)
    for k, (lo, hi) in enumerate(b):
        assert lo == pytest.approx(1.0 + 2 * np.pi * R * k, abs=1e-9)
        assert hi - lo == pytest.approx(2 * np.pi * R, abs=1e-9)
    with pytest.raises(ValueError, match="revolutions"):
        metrics.revolution_bounds(x, ang, 1.0, 5)


def test_effective_rr_is_mean_of_three_revolutions():
    R = 0.35
    x = np.linspace(0, 8, 80001)
    c = 2 * np.pi * R
    # a different constant resistance in each revolution after x0 = 1
    fx = np.where(x < 1 + c, 30.0, np.where(x < 1 + 2 * c, 40.0, 50.0))
    out = metrics.effective_rr(x, fx, x / R, 1.0, 3)
    assert out["rr_per_revolution_n"] == pytest.approx([30, 40, 50], rel=2e-3)
    assert out["rr_effective_n"] == pytest.approx(40.0, rel=2e-3)


def test_wong_fr_values_quoted_in_physics():
    assert metrics.wong_fr(30) == pytest.approx(0.013636)
    assert round(metrics.wong_fr(90), 4) == 0.0139


def test_settle_length_of_a_damped_oscillation():
    # d = A e^{-x/l} cos(2πx/λ): the last exceedance of 5 % lies where the envelope hits 5 %,
    # at most half a period earlier.
    A, ell, lam = 0.01, 1.5, 0.8
    x = np.linspace(0, 20, 200001)
    d = A * np.exp(-x / ell) * np.cos(2 * np.pi * x / lam)
    xs = metrics.settle_length(x, d, A, 0.05)
    x_env = -ell * np.log(0.05)
    assert x_env - lam / 2 <= xs <= x_env
    cr = metrics.equilibrium_crossings(x, d)
    assert cr[:3] == pytest.approx([lam / 4, 3 * lam / 4, 5 * lam / 4], abs=1e-4)


def test_steady_length_of_a_running_mean():
    x = np.linspace(0.01, 20, 2000)
    rr = 50 * (1 - np.exp(-x / 2.0))
    s = metrics.steady_length(x, rr, 0.0, 0.05)
    # |rr - rr_final| <= 5 % of rr_final where exp(-x/2) <= 0.05 (plus exp(-10) of final)
    assert s == pytest.approx(-2 * np.log(0.05 * (1 - np.exp(-10)) + np.exp(-10)), abs=0.02)


def test_folded_normal_mean_closed_forms_and_sampling():
    """E|X| of N(0, s^2) is s sqrt(2/pi) (exact); |mu| >> s gives |mu|; and a large Gaussian
    sample agrees with the formula (independent Monte Carlo check, 0.5 %)."""
    assert metrics.folded_normal_mean(0.0, 3.0) == pytest.approx(3.0 * np.sqrt(2 / np.pi), rel=1e-14)
    assert metrics.folded_normal_mean(-50.0, 1.0) == pytest.approx(50.0, rel=1e-12)
    rng = np.random.default_rng(4)
    mu, sd = 20.0, 470.0
    s = rng.normal(mu, sd, 400_000)
    assert metrics.folded_normal_mean(mu, sd) == pytest.approx(np.abs(s).mean(), rel=5e-3)


def test_fluctuation_finds_the_tone_and_the_abs_mean():
    """A 22 Hz tone plus noise about a 15 N mean: the PSD peak is within one bin of 22 Hz; for
    Gaussian noise alone the |Fx| metric (sum |Fx||dx| / L) equals the folded-normal mean."""
    rng = np.random.default_rng(5)
    fs, T, v = 5000.0, 0.8, 8.33
    t = np.arange(0.0, T, 1 / fs)
    x = v * t
    fx = 15.0 + 300.0 * np.sin(2 * np.pi * 22.0 * t) + 50.0 * rng.standard_normal(t.size)
    fl = metrics.fluctuation(t, x, fx, x[0], x[-1])
    assert abs(fl["peak_frequency_hz"] - 22.0) <= fl["psd_resolution_hz"]
    assert fl["std"] == pytest.approx(np.sqrt(300.0**2 / 2 + 50.0**2), rel=0.03)
    t = np.arange(0.0, 20.0, 1 / fs)
    x = v * t
    fx = 20.0 + 470.0 * rng.standard_normal(t.size)
    fl = metrics.fluctuation(t, x, fx, x[0], x[-1])
    rr = metrics.rr_over(x, metrics.energy_abs_fx(x, fx), x[0], x[-1])
    assert fl["gaussian_abs_mean"] == pytest.approx(rr, rel=0.01)
    with pytest.raises(ValueError):
        metrics.fluctuation(t, x, fx, 1e6, 2e6)


def test_window_mean_is_the_travel_average():
    x = np.linspace(0.0, 4.0, 401)
    y = 3000.0 + 50.0 * np.sin(2 * np.pi * x)  # whole periods between 0.5 and 2.5
    assert metrics.window_mean(x, y, 0.5, 2.5) == pytest.approx(3000.0, rel=1e-6)
    # a linear ramp: the mean is the value at the middle of the window, ends interpolated
    assert metrics.window_mean(x, 10.0 * x, 0.123, 3.377) == pytest.approx(10.0 * 1.75, rel=1e-12)
    with pytest.raises(ValueError):
        metrics.window_mean(x, y, 2.0, 2.0)


def test_stationarity_sees_a_decaying_oscillation():
    x = np.linspace(0.0, 9.0, 9001)
    steady = 10.0 + 5.0 * np.sin(2 * np.pi * 7 * x)
    b = [(0.0, 3.0), (3.0, 6.0), (6.0, 9.0)]
    st = metrics.stationarity(x, steady, b)
    assert abs(st["fx_mean_drift"]) < 1e-3 and abs(st["fx_std_drift"]) < 1e-3
    ringing = steady + 40.0 * np.exp(-x / 2.0) * np.sin(2 * np.pi * 1.3 * x)
    st = metrics.stationarity(x, ringing, b)
    assert st["fx_std_drift"] < -0.5  # the ring-down shows as a falling deviation
    assert len(st["fx_mean_per_revolution_n"]) == 3
