"""PSD models (P 11-12, PHYSICS §4 tables) and the time/space equivalence of the synthesis."""

import numpy as np
import pytest
from scipy.integrate import quad

from tirerr_cli.road.psd import SURFACE_PSD, surface_psd
from tirerr_cli.road.schema import SURFACES
from tirerr_cli.road.synth import StationaryRoad, synthesize

WONG_TABLE = {  # PHYSICS §4 (the paper's Table 3)
    "smooth_runway": (3.8, 4.3e-11),
    "rough_runway": (2.1, 8.1e-6),
    "smooth_highway": (2.1, 4.8e-7),
    "highway_with_gravel": (2.1, 4.4e-6),
    "pasture": (1.6, 3.0e-4),
    "plowed_field": (1.6, 6.5e-4),
}
ISO_GD_N0 = dict(
    zip("ABCDEFGH", (16e-6, 64e-6, 256e-6, 1024e-6, 4096e-6, 16384e-6, 65536e-6, 262144e-6))
)


def test_every_schema_surface_has_a_psd():
    assert set(SURFACES) == set(SURFACE_PSD)


@pytest.mark.parametrize("name", list(WONG_TABLE))
def test_wong_constants(name):
    n, csp = WONG_TABLE[name]
    p = surface_psd(name)
    assert (p.n_exponent, p.csp) == (n, csp)
    assert p.spatial_m3(1.0) == pytest.approx(csp)
    assert p.spatial_m3(0.5) == pytest.approx(csp * 0.5**-n)


@pytest.mark.parametrize("cls", list(ISO_GD_N0))
def test_iso8608_one_sided_gd(cls):
    # Gd(n) = Gd(n0) (n/n0)^-2 with n0 = 0.1 cycles/m, one-sided: used as S(Ω) unchanged.
    p = surface_psd(f"iso8608_{cls}")
    for n in (0.05, 0.1, 1.0, 3.0):
        assert p.spatial_m3(n) == pytest.approx(ISO_GD_N0[cls] * (n / 0.1) ** -2, rel=1e-12)


@pytest.mark.parametrize("name", SURFACES)
@pytest.mark.parametrize("speed_m_s", [30 / 3.6, 90 / 3.6])
def test_time_form_carries_the_same_power(name, speed_m_s):
    p = surface_psd(name)
    lo, hi = 0.09, 4.5
    # pointwise: S(f) = S(Ω) / v at f = v Ω, so S(f) df = S(Ω) dΩ
    om = np.geomspace(lo, hi, 7)
    np.testing.assert_allclose(
        p.temporal_m2_per_hz(speed_m_s * om, speed_m_s) * speed_m_s, p.spatial_m3(om), rtol=1e-12
    )
    # integrated over corresponding bands, by quadrature of each form on its own variable
    var_t = quad(
        lambda f: p.temporal_m2_per_hz(f, speed_m_s), lo * speed_m_s, hi * speed_m_s, limit=200
    )[0]
    var_s = quad(p.spatial_m3, lo, hi, limit=200)[0]
    assert var_t == pytest.approx(var_s, rel=1e-8)
    assert p.band_variance_m2(lo, hi) == pytest.approx(var_s, rel=1e-8)


@pytest.mark.parametrize("speed_kmh", [20.0, 30.0, 90.0])
def test_time_synthesis_at_any_speed_gives_the_spatial_road(speed_kmh):
    # P 13-19 in time at v (Δt = Δx / v, band v·[lo, hi], S(f) of P 12) and in space give the
    # same samples: one spatial road serves every speed.
    v = speed_kmh / 3.6
    p = surface_psd("rough_runway")
    dx, n, band = 0.005, 40000, (0.09, 4.5)
    z_space = synthesize(p.spatial_m3, n, dx, band, seed=5)
    z_time = synthesize(
        lambda f: p.temporal_m2_per_hz(f, v), n, dx / v, (band[0] * v, band[1] * v), seed=5
    )
    np.testing.assert_allclose(z_time, z_space, rtol=0, atol=1e-12 * np.abs(z_space).max())


def test_unknown_surface_names_the_choices():
    with pytest.raises(KeyError, match="rough_runway"):
        surface_psd("moon")


def test_record_has_no_power_outside_the_band():
    p = surface_psd("pasture")
    band = (0.2, 3.0)
    road = StationaryRoad.generate(p.spatial_m3, 300.0, 0.005, band, seed=2)
    spec = np.abs(np.fft.rfft(road.samples())) ** 2
    f = np.fft.rfftfreq(road.n_samples, 0.005)
    outside = (f < band[0]) | (f > band[1])
    assert spec[outside].max() < 1e-20 * spec[~outside].max()
