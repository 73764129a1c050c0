"""Incompressible hyperelastic models and their nominal stress in the three homogeneous tests.

PHYSICS §1.1. The paper (P 1) uses Yeoh; its Fig. 2 compares Yeoh with Neo-Hooke,
Mooney-Rivlin and Ogden fitted on the same uniaxial data, which is what this module offers.

Each test is a path of principal stretches (λ1, λ2, λ3) with λ1 = λ the stretch of the
loaded direction, λ3 the stress-free direction and λ1 λ2 λ3 = 1:

=============  ==========  ==========  =================================
mode           λ2          λ3          nominal stress P (loaded direction)
=============  ==========  ==========  =================================
uniaxial       λ^-1/2      λ^-1/2      P = dW/dλ
equibiaxial    λ           λ^-2        P = ½ dW/dλ   (two loaded directions do the work)
pure shear     1           λ^-1        P = dW/dλ     (λ2 = 1 does no work)
=============  ==========  ==========  =================================

With σ3 = 0 the loaded true stress is σ1 = λ1 ∂W/∂λ1 - λ3 ∂W/∂λ3, hence P = σ1/λ.
For invariant models this is P = 2 (λ1² - λ3²)(W1 + λ2² W2)/λ1, which gives PHYSICS's
  uniaxial    P = 2 (λ - λ⁻²) (W1 + W2/λ)
  equibiaxial P = 2 (λ - λ⁻⁵) (W1 + λ² W2)
  pure shear  P = 2 (λ - λ⁻³) (W1 + W2).
For Ogden (ABAQUS form W = Σ 2μ_k/α_k² (λ1^α + λ2^α + λ3^α - 3)): P = (1/λ) Σ (2μ_k/α_k)(λ^α_k - λ3^α_k).

Units: whatever the parameters are in (the fitter works in MPa, the artefact stores Pa);
stretches and Ogden exponents are dimensionless.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

MODES = ("uniaxial", "equibiaxial", "pure_shear")


def stretches(mode: str, lam):
    """Principal stretches (λ1, λ2, λ3) along a mode's incompressible path."""
    lam = np.asarray(lam, dtype=float)
    if mode == "uniaxial":
        lat = lam**-0.5
        return lam, lat, lat
    if mode == "equibiaxial":
        return lam, lam, lam**-2.0
    if mode == "pure_shear":
        return lam, np.ones_like(lam), 1.0 / lam
    raise ValueError(f"unknown mode {mode!r}; allowed: {', '.join(MODES)}")


def work_factor(mode: str) -> float:
    """dW/dλ = work_factor · P along the mode's path (two loaded directions in equibiaxial)."""
    return 2.0 if mode == "equibiaxial" else 1.0


@dataclass(frozen=True)
class Model:
    """An incompressible strain energy W with closed-form nominal stresses.

    `linear` models have P linear in the parameters (so the fit is a linear least-squares
    problem solved exactly); Ogden is nonlinear in its exponents.
    """

    name: str
    label: str
    param_names: tuple[str, ...]
    # Parameters with a stress unit (converted MPa <-> Pa); the others are dimensionless.
    stress_params: tuple[bool, ...]
    linear: bool = True

    @property
    def n_params(self) -> int:
        return len(self.param_names)

    # -- to be provided by subclasses -------------------------------------------------
    def energy(self, l1, l2, l3, p):  # pragma: no cover - abstract
        raise NotImplementedError

    def nominal_stress(self, mode: str, lam, p):  # pragma: no cover - abstract
        raise NotImplementedError

    def initial_shear_modulus(self, p) -> float:  # pragma: no cover - abstract
        raise NotImplementedError

    # -- shared ----------------------------------------------------------------------
    def energy_along(self, mode: str, lam, p):
        return self.energy(*stretches(mode, lam), p)

    def design_matrix(self, mode: str, lam) -> np.ndarray:
        """P = A p for linear models: column k is the stress of the unit parameter vector e_k."""
        if not self.linear:
            raise TypeError(f"{self.name} is not linear in its parameters")
        lam = np.asarray(lam, dtype=float)
        cols = [self.nominal_stress(mode, lam, e) for e in np.eye(self.n_params)]
        return np.stack(cols, axis=-1)

    def si_names(self) -> tuple[str, ...]:
        """Attribute names in the artefact: stress parameters carry the `_pa` suffix."""
        return tuple(n + ("_pa" if s else "") for n, s in zip(self.param_names, self.stress_params))


class InvariantModel(Model):
    """W(I1, I2) models: P from W1 = ∂W/∂I1, W2 = ∂W/∂I2 (see module docstring)."""

    def dW(self, i1, i2, p):  # pragma: no cover - abstract
        raise NotImplementedError

    def nominal_stress(self, mode, lam, p):
        l1, l2, l3 = stretches(mode, lam)
        i1 = l1**2 + l2**2 + l3**2
        i2 = (l1 * l2) ** 2 + (l2 * l3) ** 2 + (l3 * l1) ** 2
        w1, w2 = self.dW(i1, i2, p)
        return 2.0 * (l1**2 - l3**2) * (w1 + l2**2 * w2) / l1

    def energy(self, l1, l2, l3, p):
        i1 = l1**2 + l2**2 + l3**2
        i2 = (l1 * l2) ** 2 + (l2 * l3) ** 2 + (l3 * l1) ** 2
        return self.W(i1, i2, p)


class NeoHooke(InvariantModel):
    def __init__(self):
        super().__init__("neo_hooke", "Neo-Hooke", ("C10",), (True,))

    def W(self, i1, i2, p):
        return p[0] * (i1 - 3.0)

    def dW(self, i1, i2, p):
        return p[0] + 0.0 * i1, 0.0 * i1

    def initial_shear_modulus(self, p):
        return 2.0 * p[0]


class MooneyRivlin(InvariantModel):
    def __init__(self):
        super().__init__("mooney_rivlin", "Mooney-Rivlin", ("C10", "C01"), (True, True))

    def W(self, i1, i2, p):
        return p[0] * (i1 - 3.0) + p[1] * (i2 - 3.0)

    def dW(self, i1, i2, p):
        return p[0] + 0.0 * i1, p[1] + 0.0 * i1

    def initial_shear_modulus(self, p):
        return 2.0 * (p[0] + p[1])


class Yeoh(InvariantModel):
    """P 1: U = C10 (I1-3) + C20 (I1-3)² + C30 (I1-3)³ (deviatoric part; D1 handled apart)."""

    def __init__(self):
        super().__init__("yeoh", "Yeoh", ("C10", "C20", "C30"), (True, True, True))

    def W(self, i1, i2, p):
        x = i1 - 3.0
        return p[0] * x + p[1] * x**2 + p[2] * x**3

    def dW(self, i1, i2, p):
        # PHYSICS §1.1: W'(I1) = C10 + 2 C20 (I1-3) + 3 C30 (I1-3)²
        x = i1 - 3.0
        return p[0] + 2.0 * p[1] * x + 3.0 * p[2] * x**2, 0.0 * i1

    def initial_shear_modulus(self, p):
        return 2.0 * p[0]


def _ogden_basis(lam, lfree, alpha):
    """(2/α)(λ^α - λ3^α)/λ, written with expm1 so that α → 0 has its finite limit."""
    a = float(alpha)
    la, lf = np.log(lam), np.log(lfree)
    if abs(a) < 1e-10:
        return 2.0 * (la - lf) / lam
    return 2.0 * (np.expm1(a * la) - np.expm1(a * lf)) / (a * lam)


class Ogden(Model):
    """ABAQUS form W = Σ_k 2μ_k/α_k² (λ1^α_k + λ2^α_k + λ3^α_k - 3), μ0 = Σ μ_k.

    Parameters are ordered (μ1, α1, μ2, α2, ...). For fixed α the stress is linear in μ, which
    the fitter uses (variable projection)."""

    def __init__(self, n: int):
        names: list[str] = []
        units: list[bool] = []
        for k in range(1, n + 1):
            names += [f"mu{k}", f"alpha{k}"]
            units += [True, False]
        super().__init__(f"ogden{n}", f"Ogden N={n}", tuple(names), tuple(units), linear=False)
        object.__setattr__(self, "n_terms", n)

    def split(self, p):
        p = np.asarray(p, dtype=float)
        return p[0::2], p[1::2]

    def basis(self, mode, lam, alphas) -> np.ndarray:
        """Columns: stress per unit μ_k for the given exponents."""
        l1, _, l3 = stretches(mode, lam)
        return np.stack([_ogden_basis(l1, l3, a) for a in alphas], axis=-1)

    def nominal_stress(self, mode, lam, p):
        mu, al = self.split(p)
        return self.basis(mode, np.asarray(lam, dtype=float), al) @ mu

    def energy(self, l1, l2, l3, p):
        mu, al = self.split(p)
        out = 0.0
        for m, a in zip(mu, al):
            out = out + 2.0 * m / a**2 * (l1**a + l2**a + l3**a - 3.0)
        return out

    def initial_shear_modulus(self, p):
        return float(np.sum(self.split(p)[0]))


MODELS: dict[str, Model] = {
    m.name: m for m in (NeoHooke(), MooneyRivlin(), Yeoh(), Ogden(1), Ogden(2), Ogden(3))
}


def get_model(name: str) -> Model:
    try:
        return MODELS[name]
    except KeyError:
        raise ValueError(f"unknown hyperelastic model {name!r}; allowed: {', '.join(MODELS)}") from None
