"""Least-squares fits of hyperelastic models to homogeneous test data (PHYSICS §1.1, P 1).

The residual is the absolute nominal-stress error in MPa (what a test engineer reads off a
plot, and what the RMS / max errors below report). When several modes are fitted together
each mode's residuals are scaled by sqrt(w_m N / (n_m Σw)), so that a mode counts by its
weight w_m rather than by how many points its file happens to have; with one mode the scale
is 1 and the fit is the plain least-squares one.

- Neo-Hooke, Mooney-Rivlin and Yeoh are linear in their constants: solved exactly by linear
  least squares (so noise-free data give the constants to round-off).
- Ogden is linear in μ_k for fixed exponents α_k: variable projection, i.e. a bounded
  nonlinear least-squares search over the α_k alone (from several starts, the best kept), with
  the μ_k solved linearly at every step under μ_k α_k ≥ 0. That constraint (each term
  stable on its own, Ogden 1972) stops the fit from pairing nearly equal exponents with huge
  opposite moduli, which on 100 %-strain data fits no better and extrapolates wildly; the
  classical Ogden fit of Treloar's data (α = 1.3, 5.0, -2.0) satisfies it.

Standard errors come from the Jacobian J of the weighted residual at the optimum:
cov = s² (JᵀJ)⁻¹, s² = SSR / (n - p). A rank-deficient J (parameters the data cannot
separate, e.g. a 3-term Ogden on 100 % strain data) gives infinite standard errors.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass, field

import numpy as np
from scipy.optimize import least_squares, lsq_linear

from .data import Curve
from .drucker import DEFAULT_RANGE, is_stable, unstable_ranges
from .hyperelastic import MODES, Model, Ogden, get_model


@dataclass
class FitResult:
    model: Model
    params: np.ndarray  # stress parameters in MPa, exponents dimensionless
    stderr: np.ndarray
    fitted_modes: tuple[str, ...]
    n_points: int
    rms_mpa: float  # over the fitted points, unweighted
    max_err_mpa: float
    mode_errors: dict[str, tuple[float, float, int]] = field(default_factory=dict)  # mode -> (rms, max, n)
    drucker: dict[str, list[tuple[float, float]]] = field(default_factory=dict)
    stretch_range: tuple[float, float] = DEFAULT_RANGE

    def stress(self, mode: str, lam) -> np.ndarray:
        return self.model.nominal_stress(mode, np.asarray(lam, dtype=float), self.params)

    @property
    def stable(self) -> bool:
        return is_stable(self.drucker)

    def params_si(self) -> dict[str, float]:
        """Constants keyed by their artefact names (stress parameters in Pa)."""
        return {
            n: float(v * (1e6 if s else 1.0))
            for n, v, s in zip(self.model.si_names(), self.params, self.model.stress_params)
        }

    def stderr_si(self) -> np.ndarray:
        return np.asarray(self.stderr) * np.where(self.model.stress_params, 1e6, 1.0)

    def summary(self) -> str:
        cs = ", ".join(
            f"{n}={v:.4g}±{e:.2g}" for n, v, e in zip(self.model.param_names, self.params, self.stderr)
        )
        return f"{self.model.label}: {cs} MPa; RMS {self.rms_mpa:.3g} MPa, max {self.max_err_mpa:.3g} MPa"

    def plot(self, ax, mode: str, lam, **kw):
        """Draw this model's nominal stress in `mode` over stretches `lam` on a matplotlib axis."""
        fitted = mode in self.fitted_modes
        ls = "-" if fitted else "--"
        kw.setdefault("label", self.model.label + ("" if fitted else " (predicted)"))
        return ax.plot(lam, self.stress(mode, lam), ls, **kw)


def select(curve: Curve, max_strain: float | None) -> tuple[np.ndarray, np.ndarray]:
    """Points used for a curve: all, or those with stretch ≤ 1 + max_strain (the fit's range)."""
    keep = np.ones(curve.stretch.shape, bool) if max_strain is None else curve.stretch <= 1.0 + max_strain + 1e-12
    return curve.stretch[keep], curve.stress_mpa[keep]


def _stderr(J: np.ndarray, r: np.ndarray) -> np.ndarray:
    n, p = J.shape
    if n <= p:
        return np.full(p, np.nan)
    s2 = float(r @ r) / (n - p)
    _, sv, vt = np.linalg.svd(J, full_matrices=False)
    if sv[-1] <= 1e-12 * sv[0]:
        return np.full(p, np.inf)
    cov = (vt.T / sv**2) @ vt * s2
    return np.sqrt(np.clip(np.diag(cov), 0.0, None))


def _blocks(curves: dict[str, Curve], modes, weights, max_strain):
    sel = {m: select(curves[m], max_strain) for m in modes}
    n_tot = sum(len(sel[m][0]) for m in modes)
    w_tot = sum(weights.get(m, 1.0) for m in modes)
    out = []
    for m in modes:
        lam, y = sel[m]
        scale = np.sqrt(weights.get(m, 1.0) * n_tot / (len(lam) * w_tot))
        out.append((m, lam, y, scale))
    return out


def _ogden_starts(n: int) -> list[tuple[float, ...]]:
    """Starting exponents: values seen in published rubber fits (Ogden 1972 on Treloar's data:
    1.3, 5.0, -2.0; the neo-Hookean α = 2; negative α for the equibiaxial side), a few spreads."""
    if n == 1:
        return [(-2.0,), (1.0,), (2.0,), (3.0,), (5.0,), (8.0,)]
    if n == 2:
        return [(-2.0, 2.0), (1.3, 5.0), (2.0, 8.0), (-2.0, 5.0), (1.0, 3.0), (-1.0, 8.0)]
    return [(1.3, 5.0, -2.0), (2.0, 4.0, -2.0), (1.0, 3.0, 8.0), (-1.0, 2.0, 8.0), (0.5, 3.0, 10.0), (-3.0, 2.0, 6.0)]


def _fit_ogden(model: Ogden, blocks) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    y = np.concatenate([b[2] * b[3] for b in blocks])

    def basis(al):
        return np.concatenate([model.basis(m, lam, al) * s for m, lam, _, s in blocks])

    def mu_of(al):
        # μ_k α_k ≥ 0: μ_k = sign(α_k) m_k with m_k ≥ 0, a bounded linear problem for fixed α.
        sg = np.sign(al)
        m = lsq_linear(basis(al) * sg, y, bounds=(0.0, np.inf), method="bvls").x
        return sg * m

    def res_alpha(al):
        return basis(al) @ mu_of(al) - y

    sols = []
    for a0 in _ogden_starts(model.n_terms):
        try:
            sol = least_squares(res_alpha, np.asarray(a0), bounds=(-25.0, 25.0), xtol=1e-12, ftol=1e-12, gtol=1e-12, max_nfev=500)
        except (ValueError, np.linalg.LinAlgError):
            continue
        if np.isfinite(sol.cost):
            sols.append((sol.cost, sol.x, mu_of(sol.x)))
    if not sols:
        raise RuntimeError(f"{model.name}: no Ogden start converged")
    # Several starts often reach the same residual; among those within 0.1 % of the best,
    # keep the least extreme one (smallest Σ|μ|): nearly equal exponents with huge opposite
    # moduli fit no better and extrapolate wildly.
    c_best = min(s[0] for s in sols)
    _, al, mu = min((s for s in sols if s[0] <= c_best * (1 + 1e-3) + 1e-30), key=lambda s: np.sum(np.abs(s[2])))
    p = np.empty(2 * model.n_terms)
    p[0::2], p[1::2] = mu, al

    def res_full(q):
        return np.concatenate([(model.nominal_stress(m, lam, q) - yy) * s for m, lam, yy, s in blocks])

    r = res_full(p)
    # Central-difference Jacobian in all parameters (μ and α) for the standard errors.
    J = np.empty((r.size, p.size))
    for k in range(p.size):
        h = 1e-6 * max(abs(p[k]), 1e-3)
        dp = np.zeros_like(p)
        dp[k] = h
        J[:, k] = (res_full(p + dp) - res_full(p - dp)) / (2 * h)
    return p, J, r


def fit(
    model: Model | str,
    curves: dict[str, Curve],
    fit_modes: tuple[str, ...] = ("uniaxial",),
    weights: dict[str, float] | None = None,
    max_strain: float | None = None,
    stretch_range: tuple[float, float] = DEFAULT_RANGE,
) -> FitResult:
    """Fit `model` to the `fit_modes` curves; errors are then reported for every curve given."""
    model = get_model(model) if isinstance(model, str) else model
    weights = weights or {}
    blocks = _blocks(curves, fit_modes, weights, max_strain)
    n = sum(len(b[1]) for b in blocks)
    if n < model.n_params:
        raise ValueError(f"{model.name}: {n} data points for {model.n_params} constants")
    if model.linear:
        A = np.concatenate([model.design_matrix(m, lam) * s for m, lam, _, s in blocks])
        y = np.concatenate([yy * s for _, _, yy, s in blocks])
        p = np.linalg.lstsq(A, y, rcond=None)[0]
        J, r = A, A @ p - y
    else:
        p, J, r = _fit_ogden(model, blocks)
    se = _stderr(J, r)
    raw = np.concatenate([model.nominal_stress(m, lam, p) - yy for m, lam, yy, _ in blocks])
    errs = {}
    for m in MODES:
        if m in curves:
            lam, yy = select(curves[m], max_strain)
            e = model.nominal_stress(m, lam, p) - yy
            errs[m] = (float(np.sqrt(np.mean(e**2))), float(np.max(np.abs(e))), int(e.size))
    return FitResult(
        model=model,
        params=p,
        stderr=se,
        fitted_modes=tuple(fit_modes),
        n_points=n,
        rms_mpa=float(np.sqrt(np.mean(raw**2))),
        max_err_mpa=float(np.max(np.abs(raw))),
        mode_errors=errs,
        drucker=unstable_ranges(model, p, stretch_range),
        stretch_range=tuple(stretch_range),
    )


MODE_TITLES = {"uniaxial": "Uniaxial tension", "equibiaxial": "Equibiaxial tension", "pure_shear": "Pure shear"}


def plot_fits(fits: list[FitResult], curves: dict[str, Curve], title: str = "", max_strain: float | None = None):
    """Paper Fig. 2 analogue: test data and every model, one panel per mode. Modes that were not
    fitted show the models' predictions (dashed), over the real data where they exist."""
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 3, figsize=(14, 4.3))
    fitted = set(itertools.chain.from_iterable(f.fitted_modes for f in fits))
    lam_top = max(float(select(c, max_strain)[0].max()) for c in curves.values())
    colors = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for ax, mode in zip(axes, MODES):
        if mode in curves:
            lam_d, y_d = select(curves[mode], max_strain)
            lam = np.linspace(min(1.0, lam_d.min()), lam_d.max(), 200)
            ax.plot(lam_d, y_d, "ko", ms=4, mfc="none", label="test data", zorder=5)
        else:
            lam = np.linspace(1.0, lam_top, 200)
        for i, f in enumerate(fits):
            f.plot(ax, mode, lam, color=colors[i % len(colors)], lw=1.4)
        state = "fitted" if mode in fitted else "predicted"
        ax.set_title(f"{MODE_TITLES[mode]} ({state})")
        ax.set_xlabel("stretch λ")
        ax.set_ylabel("nominal stress P [MPa]")
        ax.grid(alpha=0.3)
        # Unstable fits can shoot off; keep the axis on the data's scale.
        if mode in curves:
            ymax = float(np.max(np.abs(select(curves[mode], max_strain)[1])))
            ax.set_ylim(min(0.0, -0.05 * ymax), 1.5 * ymax if ymax > 0 else 1.0)
    axes[0].legend(fontsize=8)
    if title:
        fig.suptitle(title)
    fig.tight_layout()
    return fig
