"""Hyperelastic fitting: recovery of known constants, standard errors, Drucker check, and
Treloar's (1944) real data."""

import numpy as np
import pytest
from scipy.optimize import brentq

from tirerr_cli.materials import drucker
from tirerr_cli.materials.data import Curve, read_curve
from tirerr_cli.materials.fit import fit
from tirerr_cli.materials.hyperelastic import get_model


def curve(mode, lam, y):
    return Curve(mode, np.asarray(lam, float), np.asarray(y, float), None, "")


LAM_U = np.linspace(1.0, 2.0, 41)  # ASTM D412 to 100 % strain


@pytest.mark.parametrize(
    "name, p",
    [("yeoh", [0.55, -0.10, 0.030]), ("yeoh", [1.6, -0.4, 0.12]), ("neo_hooke", [0.4]), ("mooney_rivlin", [0.3, 0.08])],
)
def test_noise_free_uniaxial_recovers_constants(name, p):
    m = get_model(name)
    c = {"uniaxial": curve("uniaxial", LAM_U, m.nominal_stress("uniaxial", LAM_U, p))}
    r = fit(name, c)
    np.testing.assert_allclose(r.params, p, rtol=1e-6)
    assert r.rms_mpa < 1e-9


def test_noise_free_multimode_yeoh_recovers_constants():
    m, p = get_model("yeoh"), [0.45, -0.05, 0.012]
    lam = {"uniaxial": LAM_U, "equibiaxial": np.linspace(1, 1.6, 12), "pure_shear": np.linspace(1, 1.8, 9)}
    c = {k: curve(k, v, m.nominal_stress(k, v, p)) for k, v in lam.items()}
    r = fit("yeoh", c, ("uniaxial", "equibiaxial", "pure_shear"), weights={"equibiaxial": 3.0})
    np.testing.assert_allclose(r.params, p, rtol=1e-6)
    assert set(r.mode_errors) == {"uniaxial", "equibiaxial", "pure_shear"}


def test_noise_free_ogden2_recovers_constants():
    # Variable projection from the built-in starts must find an exact 2-term solution.
    m, p = get_model("ogden2"), [0.6, 1.5, 0.01, 6.0]
    lam = np.linspace(1.0, 3.0, 40)
    r = fit("ogden2", {"uniaxial": curve("uniaxial", lam, m.nominal_stress("uniaxial", lam, p))})
    np.testing.assert_allclose(r.params, p, rtol=1e-5)


def test_standard_errors_match_monte_carlo_scatter():
    """The Jacobian standard error of C10 should predict the scatter of C10 over repeated
    noisy experiments (reference: 400 synthetic repeats with sd 0.01 MPa noise)."""
    m, p = get_model("yeoh"), np.array([0.55, -0.10, 0.030])
    y0 = m.nominal_stress("uniaxial", LAM_U, p)
    rng = np.random.default_rng(0)
    est, se = [], []
    for _ in range(400):
        r = fit("yeoh", {"uniaxial": curve("uniaxial", LAM_U, y0 + rng.normal(0, 0.01, y0.size))})
        est.append(r.params)
        se.append(r.stderr)
    scatter, mean_se = np.std(est, axis=0), np.mean(se, axis=0)
    # With 400 repeats the sample sd is within ~±7 % (2 sigma) of the true sd.
    np.testing.assert_allclose(mean_se, scatter, rtol=0.1)
    # Linear least squares is unbiased: the mean lies within 4 standard errors of the mean.
    assert np.all(np.abs(np.mean(est, axis=0) - p) < 4 * scatter / np.sqrt(400))


def test_drucker_flags_yeoh_softening_where_slope_vanishes():
    """Yeoh with C20 < 0, C30 = 0 softens: reference is the root of the analytic uniaxial
    dP/dλ = 2(1 + 2λ⁻³) W' + 2(λ - λ⁻²)(2λ - 2λ⁻²) W'', W' = C10 + 2C20 x, W'' = 2 C20."""
    c10, c20 = 0.5, -0.05
    m, p = get_model("yeoh"), [c10, c20, 0.0]

    def dP(lam):
        x = lam**2 + 2 / lam - 3
        return 2 * (1 + 2 * lam**-3) * (c10 + 2 * c20 * x) + 2 * (lam - lam**-2) * (2 * lam - 2 * lam**-2) * 2 * c20

    lam_crit = brentq(dP, 1.0, 10.0)
    ranges = drucker.unstable_ranges(m, p)
    lo, hi = ranges["uniaxial"][-1]
    assert lo == pytest.approx(lam_crit, rel=0.01)  # grid resolution ~0.4 %
    assert hi == pytest.approx(10.0)
    assert not drucker.is_stable(ranges)
    assert "uniaxial" in drucker.describe(ranges)


def test_drucker_neo_hooke_stable_and_negative_c01_unstable():
    assert drucker.is_stable(drucker.unstable_ranges(get_model("neo_hooke"), [0.4]))
    r = drucker.unstable_ranges(get_model("mooney_rivlin"), [0.4, -0.3])
    assert not drucker.is_stable(r)


def test_treloar_uniaxial_yeoh_and_equibiaxial_prediction(data_dir):
    """Yeoh fitted to Treloar's (1944) uniaxial data alone (λ to 7.6, absolute stress residual),
    then used to predict his equibiaxial test.

    Recorded when written (tirerr 0.1.0): C10 = 0.1755, C20 = -1.879e-3, C30 = 4.632e-5 MPa;
    uniaxial RMS 0.103 MPa (max 0.36); equibiaxial prediction RMS 0.394 MPa (max 1.17 MPa, at
    the largest stretches: uniaxial-only Yeoh over-stiffens equibiaxial tension beyond λ ≈ 4,
    the known weakness of I1-only models). The bounds below are those numbers with ~5 %
    margin, so a change of fitting method that shifts them shows up here."""
    c = {m: read_curve(data_dir / f"treloar1944_{m}.csv", m) for m in ("uniaxial", "equibiaxial", "pure_shear")}
    r = fit("yeoh", c, ("uniaxial",))
    np.testing.assert_allclose(r.params, [0.1755, -1.879e-3, 4.632e-5], rtol=2e-3)
    assert r.stable
    assert r.rms_mpa < 0.108
    rms_eb, max_eb, n_eb = r.mode_errors["equibiaxial"]
    assert n_eb == 14
    assert 0.37 < rms_eb < 0.415
    assert max_eb < 1.23
    # Up to λ = 3.5 (I1 ≈ 24, well past tyre strains) the prediction is close to the data:
    # recorded max |error| 0.057 MPa (at λ = 1.14).
    lam, y = c["equibiaxial"].stretch, c["equibiaxial"].stress_mpa
    low = lam <= 3.5
    assert np.max(np.abs(r.stress("equibiaxial", lam[low]) - y[low])) < 0.06
    # The joint fit of all three modes is, as it should be, better on equibiaxial.
    r3 = fit("yeoh", c, ("uniaxial", "equibiaxial", "pure_shear"))
    assert r3.mode_errors["equibiaxial"][0] < rms_eb


def test_max_strain_trims_the_fitted_range(data_dir):
    c = {"uniaxial": read_curve(data_dir / "treloar1944_uniaxial.csv", "uniaxial")}
    r = fit("yeoh", c, max_strain=1.0)
    assert r.n_points == int(np.sum(c["uniaxial"].stretch <= 2.0))
