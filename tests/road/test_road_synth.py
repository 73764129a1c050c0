"""The synthesised road (P 13-19) against its target PSD (P 11) and its band variance.

References: the target S(Ω) of PHYSICS §4, its closed-form integral over the band, and an
independent evaluation of the road as an explicit sum of cosines.
"""

import numpy as np
import pytest

from tirerr_cli.road.estimate import octave_edges, welch_psd_m3
from tirerr_cli.road.psd import surface_psd
from tirerr_cli.road.synth import StationaryRoad

DX = 0.005
BAND = (0.09, 4.5)
SEEDS = range(30)
NPERSEG = 2**16  # 328 m segments: ≥ 29 Welch bins in the lowest octave


# One per distinct slope N: 3.8, 2.1, 1.6, and ISO's 2.
@pytest.mark.parametrize("surface", ["smooth_runway", "rough_runway", "pasture", "iso8608_C"])
def test_mean_welch_psd_within_10_percent_in_every_octave(surface):
    psd = surface_psd(surface)
    est = []
    for seed in SEEDS:
        road = StationaryRoad.generate(psd.spatial_m3, 1000.0, DX, BAND, seed)
        n, s = welch_psd_m3(road.samples(), DX, NPERSEG)
        est.append(s)
    mean = np.mean(est, axis=0)
    octaves = octave_edges(BAND)
    assert len(octaves) == 6
    for a, b in octaves:
        sel = (n >= a) & ((n < b) if b < BAND[1] else (n <= b))
        assert sel.sum() >= 5
        ratio = mean[sel].mean() / psd.spatial_m3(n[sel]).mean()
        assert abs(ratio - 1.0) < 0.10, (
            f"octave [{a:.3g}, {b:.3g}] cycles/m: estimate/target = {ratio:.3f}"
        )


@pytest.mark.parametrize(
    "surface", ["smooth_runway", "highway_with_gravel", "plowed_field", "iso8608_F"]
)
def test_variance_equals_band_integral(surface):
    psd = surface_psd(surface)
    target = psd.band_variance_m2(*BAND)  # ∫_lo^hi Csp Ω^-N dΩ in closed form
    var = [
        np.var(StationaryRoad.generate(psd.spatial_m3, 1000.0, DX, BAND, s).samples())
        for s in SEEDS
    ]
    assert np.mean(var) == pytest.approx(target, rel=0.05)
    assert max(abs(v / target - 1) for v in var) < 0.05


def test_same_seed_same_road_bit_for_bit_and_seeds_differ():
    psd = surface_psd("rough_runway")
    a = StationaryRoad.generate(psd.spatial_m3, 200.0, DX, BAND, 7).samples()
    b = StationaryRoad.generate(psd.spatial_m3, 200.0, DX, BAND, 7).samples()
    c = StationaryRoad.generate(psd.spatial_m3, 200.0, DX, BAND, 8).samples()
    assert a.tobytes() == b.tobytes()
    assert a.shape == c.shape and not np.allclose(a, c)
    assert abs(np.corrcoef(a, c)[0, 1]) < 0.2  # independent phases: uncorrelated roads


def test_fourier_samples_equal_the_sum_of_cosines_also_when_delayed():
    psd = surface_psd("pasture")
    road = StationaryRoad.generate(psd.spatial_m3, 60.0, 0.02, (0.2, 4.0), 3)
    j = np.array([0, 1, 17, 500, road.n_samples - 1])
    for delay in (0.0, 0.0037):
        got = road.samples(delay_m=delay)[j]
        ref = road.evaluate(j * road.spacing_m - delay)
        np.testing.assert_allclose(got, ref, rtol=0, atol=1e-10 * np.abs(ref).max())


def test_record_length_does_not_depend_on_short_road_lengths():
    # Every road shorter than one record unit (50/lo) is cut from the same record.
    psd = surface_psd("rough_runway")
    a = StationaryRoad.generate(psd.spatial_m3, 12.0, DX, BAND, 4)
    b = StationaryRoad.generate(psd.spatial_m3, 40.0, DX, BAND, 4)
    assert a.n_samples == b.n_samples and a.samples().tobytes() == b.samples().tobytes()
    assert a.length_m >= 50.0 / BAND[0]
