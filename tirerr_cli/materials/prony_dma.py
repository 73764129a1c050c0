"""Prony series fitted to a DMA master curve in the frequency domain (PHYSICS §1.5).

Generalized Maxwell model, unnormalised (E for tension, G for shear, the same algebra):
    E'(ω)  = E∞ + Σ_i E_i ω²τ_i²/(1+ω²τ_i²),    E''(ω) = Σ_i E_i ωτ_i/(1+ω²τ_i²),
normalised by the instantaneous modulus E0 = E∞ + Σ E_i: g_i = E_i/E0 (PHYSICS §1.2 and §1.5;
g∞ = E∞/E0). Steps, as prony.fit does them for relaxation:
1. one τ per decade over the fitted window, τ = 10^k for k = floor(log10 1/ω_max) ..
   ceil(log10 1/ω_min);
2. for fixed τ the model is linear in (E∞, E_i): non-negative least squares (scipy nnls), E_i ≥ 0 and E∞ ≥ SUM_MARGIN·max E' (so Σ g_i < 1), on the relative
   residuals (model - data)/data of E' and E'' together (moduli span decades; a relative
   error weighs the rubbery and glassy ends alike);
3. the τ_i let move to the least-squares optimum (variable projection over log10 τ, with
   Kaufman's Jacobian, as prony.refine);
4. terms dropped while the RMS relative error stays within rel_tol·RMS_min + abs_tol of the
   minimum with every term (prony_rel_tolerance, prony_abs_tolerance), or to a fixed count.
The fit's error is reported on E' and E'' separately (RMS and max relative error).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.optimize import least_squares, nnls

from .prony import SUM_MARGIN, PronyFit


def _basis(w: np.ndarray, tau: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    wt = w[:, None] * tau[None, :]
    d = 1.0 + wt**2
    return wt**2 / d, wt / d


def _design(w, e1, e2, tau):
    s, l_ = _basis(w, tau)
    a1 = np.hstack([np.ones((w.size, 1)), s]) / e1[:, None]
    a2 = np.hstack([np.zeros((w.size, 1)), l_]) / e2[:, None]
    return np.vstack([a1, a2])


def _solve(w, e1, e2, tau, floor):
    A = _design(w, e1, e2, tau)
    b = np.ones(A.shape[0])
    # E∞ = floor + x0, every x ≥ 0: a plain non-negative least-squares problem (Lawson-Hanson;
    # exact active set, 50x faster here than BVLS with the floor as a bound)
    x, _ = nnls(A, b - A[:, 0] * floor, maxiter=50 * A.shape[1])
    p = x.copy()
    p[0] += floor
    return p, A @ p - b


def _rms(r) -> float:
    return float(np.sqrt(np.mean(r**2)))


def _refine(w, e1, e2, tau, floor, bounds):
    """Variable projection over log10 τ (as prony.refine); kept only if it lowers the residual."""
    p0, r0 = _solve(w, e1, e2, tau, floor)
    if tau.size == 0:
        return tau, p0, _rms(r0)
    ln10 = np.log(10.0)
    cache: dict[bytes, tuple] = {}

    def sol(x):
        k = x.tobytes()
        if k not in cache:
            cache.clear()
            cache[k] = _solve(w, e1, e2, 10.0**x, floor)
        return cache[k]

    def res(x):
        return sol(x)[1]

    def jac(x):
        p, _ = sol(x)
        tt = 10.0**x
        wt = w[:, None] * tt[None, :]
        d = 1.0 + wt**2
        # ∂/∂log10 τ of ω²τ²/(1+ω²τ²) and ωτ/(1+ω²τ²), times ln 10
        ds = 2 * wt**2 / d**2 * ln10
        dl = wt * (1 - wt**2) / d**2 * ln10
        D = np.vstack([ds / e1[:, None], dl / e2[:, None]]) * p[None, 1:]
        A = _design(w, e1, e2, tt)
        free = p > np.r_[floor, np.zeros(tt.size)] + 0.0
        if np.any(free):
            q, _ = np.linalg.qr(A[:, free])
            D = D - q @ (q.T @ D)
        return D

    x0 = np.clip(np.log10(tau), bounds[0] + 1e-9, bounds[1] - 1e-9)
    s = least_squares(res, x0, jac=jac, bounds=bounds, xtol=1e-12, ftol=1e-14, gtol=1e-14, max_nfev=100 * (tau.size + 1))
    tt = np.sort(10.0**s.x)
    p, r = _solve(w, e1, e2, tt, floor)
    if _rms(r) > _rms(r0):
        o = np.argsort(tau)
        return tau[o], np.r_[p0[0], p0[1:][o]], _rms(r0)
    return tt, p, _rms(r)


@dataclass
class DmaPronyFit:
    prony: PronyFit  # normalised g_i, τ_i at the fitted temperature
    e0_mpa: float  # instantaneous modulus E0 = E∞ + Σ E_i of the fitted window
    e_inf_mpa: float
    storage_rms_rel: float
    storage_max_rel: float
    loss_rms_rel: float
    loss_max_rel: float
    n_points: int

    def moduli_mpa(self, f_hz) -> tuple[np.ndarray, np.ndarray]:
        w = 2 * np.pi * np.asarray(f_hz, float)
        s, l_ = _basis(w, self.prony.tau_s)
        e = self.prony.g * self.e0_mpa
        return self.e_inf_mpa + s @ e, l_ @ e


def candidate_taus(f_hz: np.ndarray) -> np.ndarray:
    w = 2 * np.pi * np.asarray(f_hz, float)
    lo, hi = np.floor(np.log10(1.0 / w.max())), np.ceil(np.log10(1.0 / w.min()))
    return 10.0 ** np.arange(lo, hi + 1)


def fit(f_hz, storage, loss, n_terms: int | str = "auto", rel_tol: float = 0.05, abs_tol: float = 5e-4) -> DmaPronyFit:
    """Fit the generalized Maxwell model to E'(f), E''(f) (module docstring); moduli in any one unit."""
    f = np.asarray(f_hz, float)
    e1, e2 = np.asarray(storage, float), np.asarray(loss, float)
    w = 2 * np.pi * f
    floor = SUM_MARGIN * float(e1.max())
    cand = candidate_taus(f)
    target = None if n_terms == "auto" else int(n_terms)
    if target is not None and target > cand.size:
        cand = np.geomspace(1.0 / w.max(), 1.0 / w.min(), target)
    # τ stay within the candidates' decades: a term faster than the data would fit a rising E''
    # tail with a large E_i that no E' point constrains, and inflate E0 (so the time step) unseen
    bounds = (float(np.log10(cand.min())), float(np.log10(cand.max())))
    taus, p, rms_min = _refine(w, e1, e2, cand, floor, bounds)
    limit = rms_min * (1 + rel_tol) + abs_tol
    while taus.size > 0 and (target is None or taus.size > target):
        quick = []
        for j in range(taus.size):
            sub = np.delete(taus, j)
            quick.append((_rms(_solve(w, e1, e2, sub, floor)[1]), j))
        quick.sort()
        best = min((_refine(w, e1, e2, np.delete(taus, j), floor, bounds) for _, j in quick[:2]), key=lambda r: r[2])
        if target is None and best[2] > limit:
            break
        taus, p, _ = best
    if target is None:
        nz = np.r_[True, p[1:] > 0]
        taus, p = taus[nz[1:]], p[nz]
    _, r = _solve(w, e1, e2, taus, floor)
    n = f.size
    r1, r2 = r[:n], r[n:]
    e0 = float(p.sum())
    g = p[1:] / e0
    se_g, se_tau = _stderr(w, e1, e2, p, taus, r, e0)
    pf = PronyFit(g=g, tau_s=taus, stderr=se_g, tau_stderr_s=se_tau, rms=_rms(r), max_err=float(np.max(np.abs(r))),
                  rms_all_terms=rms_min, n_candidates=int(cand.size))
    return DmaPronyFit(pf, e0, float(p[0]), _rms(r1), float(np.max(np.abs(r1))), _rms(r2), float(np.max(np.abs(r2))), n)


def _stderr(w, e1, e2, p, tau, r, e0):
    """Standard errors of g_i (≈ se(E_i)/E0) and τ_i from the Jacobian in (E∞, E_i, log10 τ_i)."""
    k = tau.size
    m = r.size
    if k == 0:
        return np.zeros(0), np.zeros(0)
    if m <= 2 * k + 1:
        return np.full(k, np.nan), np.full(k, np.nan)
    ln10 = np.log(10.0)
    A = _design(w, e1, e2, tau)
    wt = w[:, None] * tau[None, :]
    d = 1.0 + wt**2
    D = np.vstack([2 * wt**2 / d**2 / e1[:, None], wt * (1 - wt**2) / d**2 / e2[:, None]]) * ln10 * p[None, 1:]
    J = np.hstack([A, D])
    s2 = float(r @ r) / (m - J.shape[1])
    sv = np.linalg.svd(J, compute_uv=False)
    if sv[-1] <= 1e-12 * sv[0]:
        return np.full(k, np.inf), np.full(k, np.inf)
    se = np.sqrt(np.clip(np.diag(np.linalg.inv(J.T @ J)) * s2, 0, None))
    return se[1:k + 1] / e0, se[k + 1:] * tau * ln10
