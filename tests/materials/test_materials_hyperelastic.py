"""Closed-form nominal stresses against a numerical derivative of the strain energy.

Reference: for an incompressible solid driven along a homogeneous path the work done per unit
reference volume is dW = Σ P_i dλ_i over the loaded directions, so P = dW/dλ in uniaxial
tension and pure shear (λ2 = 1 does no work) and 2P = dW/dλ in equibiaxial tension (two
equal loaded directions). W is evaluated from its definition (invariants or principal
stretches), independently of the closed-form stresses in PHYSICS §1.1.
"""

import numpy as np
import pytest

from tirerr_cli.materials.hyperelastic import MODELS, MODES, Yeoh, get_model, stretches, work_factor

PARAMS = {
    "neo_hooke": [0.4],
    "mooney_rivlin": [0.3, 0.08],
    "yeoh": [0.55, -0.1, 0.03],
    "ogden1": [0.8, 2.6],
    "ogden2": [0.6, 1.3, 0.002, 5.0],
    "ogden3": [0.63, 1.3, 0.0012, 5.0, -0.01, -2.0],
}
LAM = np.concatenate([np.linspace(0.5, 0.95, 10), np.linspace(1.05, 4.0, 20)])


@pytest.mark.parametrize("name", list(MODELS))
@pytest.mark.parametrize("mode", MODES)
def test_nominal_stress_is_derivative_of_energy(name, mode):
    m = get_model(name)
    p = PARAMS[name]
    h = 1e-5
    dW = (m.energy_along(mode, LAM + h, p) - m.energy_along(mode, LAM - h, p)) / (2 * h)
    P = m.nominal_stress(mode, LAM, p)
    np.testing.assert_allclose(work_factor(mode) * P, dW, rtol=1e-7, atol=1e-9)


@pytest.mark.parametrize("mode", MODES)
def test_paths_are_isochoric_and_undeformed_state_is_stress_free(mode):
    l1, l2, l3 = stretches(mode, LAM)
    np.testing.assert_allclose(l1 * l2 * l3, 1.0, rtol=1e-14)
    for name, m in MODELS.items():
        assert abs(float(m.nominal_stress(mode, np.array([1.0]), PARAMS[name])[0])) < 1e-14


def test_yeoh_matches_physics_formulas():
    """PHYSICS §1.1 written out: P = 2(λ - λ^-k) W'(I1) with each mode's I1."""
    c10, c20, c30 = PARAMS["yeoh"]
    lam = LAM

    def wp(i1):
        return c10 + 2 * c20 * (i1 - 3) + 3 * c30 * (i1 - 3) ** 2

    ref = {
        "uniaxial": 2 * (lam - lam**-2) * wp(lam**2 + 2 / lam),
        "equibiaxial": 2 * (lam - lam**-5) * wp(2 * lam**2 + lam**-4),
        "pure_shear": 2 * (lam - lam**-3) * wp(lam**2 + 1 + lam**-2),
    }
    for mode, r in ref.items():
        np.testing.assert_allclose(Yeoh().nominal_stress(mode, lam, PARAMS["yeoh"]), r, rtol=1e-13)


@pytest.mark.parametrize("mode", MODES)
def test_ogden_alpha2_is_neo_hooke(mode):
    # W = 2μ/4 (I1 - 3) = C10 (I1 - 3) with C10 = μ/2.
    np.testing.assert_allclose(
        get_model("ogden1").nominal_stress(mode, LAM, [0.8, 2.0]),
        get_model("neo_hooke").nominal_stress(mode, LAM, [0.4]),
        rtol=1e-12,
    )


def test_initial_shear_modulus_from_small_strain_slope():
    # Uniaxial small-strain Young's modulus E = 3 μ0 for an incompressible solid.
    eps = 1e-6
    for name, m in MODELS.items():
        p = PARAMS[name]
        E = float(m.nominal_stress("uniaxial", np.array([1 + eps]), p)[0]) / eps
        assert E == pytest.approx(3 * m.initial_shear_modulus(p), rel=1e-5), name
