"""Prony series fitted to a normalised stress-relaxation curve (PHYSICS §1.2, P 2).

    g_R(t) = 1 - Σ_i g_i (1 - exp(-t/τ_i)),   g_i ≥ 0,  Σ g_i < 1

Plain steps, as pyvisco does them:
1. load the curve (data.read_relaxation);
2. discretise: one relaxation time per decade over the data window,
   τ = 10^k for k = floor(log10 t_min) .. ceil(log10 t_max) (t_min the first positive time);
3. fit the g_i: for fixed τ the model is linear in g, a bounded linear least-squares problem
   min ||A g - (1 - y)||, A_ji = 1 - exp(-t_j/τ_i), 0 ≤ g_i ≤ 1 (scipy lsq_linear, BVLS);
   the sum constraint Σ g_i ≤ 1 - ε is enforced by SLSQP only when the bounded solution
   violates it (the problem is convex, so if the bounded optimum satisfies it, it is the
   constrained optimum too);
   then let the τ_i move from their decade positions to the least-squares optimum (variable
   projection: a bounded search over log10 τ, the g solved as above at every trial). Why:
   with τ pinned one per decade, a single true term lying between two grid times leaves
   errors of ~5 % of its strength (0.01-0.02 in g_R for typical rubber), which is larger
   than a relaxation test's noise;
4. reduce the number of terms: repeatedly drop the term whose removal (with a refit) raises
   the RMS residual least, while the RMS stays within rel_tol·RMS_min + abs_tol of the
   minimum found with all terms ("drop terms that do not reduce the residual"); or, with a
   fixed count, drop until that many remain.

The loss factor implied by the series (generalized Maxwell model, G0 the instantaneous
shear modulus, ω = 2πf):
    G'(ω)/G0  = 1 - Σ g_i / (1 + ω²τ_i²)
    G''(ω)/G0 = Σ g_i ωτ_i / (1 + ω²τ_i²)
    tan δ = G''/G'.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.optimize import least_squares, lsq_linear, minimize

SUM_MARGIN = 1e-6  # Σ g ≤ 1 - SUM_MARGIN: some long-term stiffness must remain (P 2: Σ g < 1)


def g_r(t, g, tau) -> np.ndarray:
    """Normalised relaxation modulus g_R(t) (P 2)."""
    t = np.asarray(t, dtype=float)[..., None]
    g, tau = np.asarray(g, float), np.asarray(tau, float)
    return 1.0 - np.sum(g * (1.0 - np.exp(-t / tau)), axis=-1)


def moduli(f_hz, g, tau) -> tuple[np.ndarray, np.ndarray]:
    """Storage and loss moduli normalised by the instantaneous modulus, G'/G0 and G''/G0."""
    w = 2 * np.pi * np.asarray(f_hz, dtype=float)[..., None]
    wt = w * np.asarray(tau, float)
    g = np.asarray(g, float)
    return 1.0 - np.sum(g / (1 + wt**2), axis=-1), np.sum(g * wt / (1 + wt**2), axis=-1)


def tan_delta(f_hz, g, tau) -> np.ndarray:
    gp, gpp = moduli(f_hz, g, tau)
    return gpp / gp


def decade_taus(t: np.ndarray) -> np.ndarray:
    """One relaxation time per decade spanning the data window."""
    tp = t[t > 0]
    lo, hi = np.floor(np.log10(tp.min())), np.ceil(np.log10(tp.max()))
    return 10.0 ** np.arange(lo, hi + 1)


def solve_g(t: np.ndarray, y: np.ndarray, tau: np.ndarray) -> np.ndarray:
    """Least-squares g ≥ 0 with Σ g ≤ 1 - SUM_MARGIN for fixed τ."""
    if tau.size == 0:
        return np.zeros(0)
    A = 1.0 - np.exp(-t[:, None] / tau[None, :])
    b = 1.0 - y
    g = lsq_linear(A, b, bounds=(0.0, 1.0), method="bvls", tol=1e-14).x
    if g.sum() <= 1.0 - SUM_MARGIN:
        return g
    # Sum constraint active: small convex QP, started from the scaled-down bounded solution.
    g0 = g * (1.0 - SUM_MARGIN) / g.sum()
    res = minimize(
        lambda x: 0.5 * np.sum((A @ x - b) ** 2),
        g0,
        jac=lambda x: A.T @ (A @ x - b),
        bounds=[(0.0, 1.0)] * tau.size,
        constraints=[{"type": "ineq", "fun": lambda x: 1.0 - SUM_MARGIN - x.sum(), "jac": lambda x: -np.ones_like(x)}],
        method="SLSQP",
        options={"ftol": 1e-15, "maxiter": 500},
    )
    return np.clip(res.x, 0.0, None)


def _rms(t, y, g, tau) -> float:
    return float(np.sqrt(np.mean((g_r(t, g, tau) - y) ** 2)))


@dataclass
class PronyFit:
    g: np.ndarray
    tau_s: np.ndarray
    stderr: np.ndarray  # of g, from the Jacobian in (g, τ)
    tau_stderr_s: np.ndarray
    rms: float  # RMS residual in normalised stress
    max_err: float
    rms_all_terms: float  # the minimum with every decade term, the reference for the reduction
    n_candidates: int

    @property
    def g_inf(self) -> float:
        """Long-term fraction 1 - Σ g_i."""
        return float(1.0 - self.g.sum())

    def __call__(self, t) -> np.ndarray:
        return g_r(t, self.g, self.tau_s)

    def tan_delta(self, f_hz) -> np.ndarray:
        return tan_delta(f_hz, self.g, self.tau_s)

    def plot(self, ax, t_data=None, y_data=None, label="Prony fit"):
        """Paper Fig. 3 analogue: data, fitted g_R(t), and each term g_i exp(-t/τ_i)."""
        lo = (t_data[t_data > 0].min() if t_data is not None else self.tau_s.min() if self.tau_s.size else 1e-3) / 3
        hi = (t_data.max() if t_data is not None else self.tau_s.max() if self.tau_s.size else 1e3) * 3
        t = np.geomspace(lo, hi, 400)
        if t_data is not None:
            ax.semilogx(t_data, y_data, "ko", ms=3, mfc="none", label="test data")
        ax.semilogx(t, self(t), "C3-", lw=1.6, label=f"{label} ({self.g.size} terms)")
        for i, (gi, ti) in enumerate(zip(self.g, self.tau_s)):
            ax.semilogx(t, gi * np.exp(-t / ti), ":", lw=1, color=f"C{i % 10}", label=f"g{i + 1} exp(-t/τ{i + 1}), τ={ti:.3g} s")
        ax.axhline(self.g_inf, color="0.5", lw=0.8, ls="--", label=f"g∞ = {self.g_inf:.3f}")
        ax.set_xlabel("time t [s]")
        ax.set_ylabel("normalised stress g_R(t)")
        ax.set_ylim(0, 1.05)
        ax.grid(alpha=0.3, which="both")


def _stderr(t, y, g, tau) -> tuple[np.ndarray, np.ndarray]:
    """Standard errors of g_i and τ_i from the Jacobian of the residual in (g, τ) at the optimum."""
    n, p = t.size, tau.size
    if p == 0:
        return np.zeros(0), np.zeros(0)
    if n <= 2 * p:
        return np.full(p, np.nan), np.full(p, np.nan)
    e = np.exp(-t[:, None] / tau[None, :])
    J = np.hstack([-(1.0 - e), g[None, :] * t[:, None] / tau[None, :] ** 2 * e])
    r = g_r(t, g, tau) - y
    s2 = float(r @ r) / (n - 2 * p)
    sv = np.linalg.svd(J, compute_uv=False)
    if sv[-1] <= 1e-12 * sv[0]:
        return np.full(p, np.inf), np.full(p, np.inf)
    se = np.sqrt(np.clip(np.diag(np.linalg.inv(J.T @ J)) * s2, 0, None))
    return se[:p], se[p:]


def refine(t, y, tau, log_bounds) -> tuple[np.ndarray, np.ndarray, float]:
    """Move the relaxation times to the least-squares optimum. Returns (τ sorted, g, RMS).

    Variable projection: a bounded search over log10 τ in which g is solved exactly (bounded,
    Σg < 1) for every trial τ, with Kaufman's Jacobian of the projected residual
    J = P⊥ ∂r/∂log10τ|_g, P⊥ projecting out the span of the free g columns (terms held at
    g = 0 still get a gradient, so they can move to where they help). A refinement that would
    not lower the residual is discarded."""
    g0 = solve_g(t, y, tau)
    rms0 = _rms(t, y, g0, tau)
    if tau.size == 0:
        return tau, g0, rms0
    lo, hi = log_bounds
    ln10 = np.log(10.0)
    cache: dict[bytes, np.ndarray] = {}

    def g_of(x):
        k = x.tobytes()
        if k not in cache:
            cache.clear()
            cache[k] = solve_g(t, y, 10.0**x)
        return cache[k]

    def res(x):
        return g_r(t, g_of(x), 10.0**x) - y

    def jac(x):
        g, tt = g_of(x), 10.0**x
        e = np.exp(-t[:, None] / tt[None, :])
        # ∂g_R/∂log10 τ_i = g_i (t/τ_i) e_i ln 10 at fixed g
        D = g[None, :] * (t[:, None] / tt[None, :]) * e * ln10
        free = (g > 0) & (g < 1)
        if np.any(free):
            q, _ = np.linalg.qr(1.0 - e[:, free])
            D = D - q @ (q.T @ D)
        return D

    x0 = np.clip(np.log10(tau), lo + 1e-9, hi - 1e-9)
    sol = least_squares(res, x0, jac=jac, bounds=(lo, hi), xtol=1e-12, ftol=1e-14, gtol=1e-14, max_nfev=100 * (tau.size + 1))
    tt = np.sort(10.0**sol.x)
    g = solve_g(t, y, tt)
    rms = _rms(t, y, g, tt)
    if rms > rms0:
        order = np.argsort(tau)
        return tau[order], g0[order], rms0
    return tt, g, rms


def fit(
    t,
    y,
    n_terms: int | str = "auto",
    rel_tol: float = 0.05,
    abs_tol: float = 5e-4,
    tau: np.ndarray | None = None,
) -> PronyFit:
    """Fit a Prony series to normalised relaxation data (see the module docstring).

    n_terms: "auto" (reduce while the RMS stays near its minimum) or a fixed count; a count
    larger than the number of decades spreads that many τ log-evenly over the window instead.
    """
    t = np.asarray(t, float)
    y = np.asarray(y, float)
    cand = decade_taus(t) if tau is None else np.asarray(tau, float)
    target = None if n_terms == "auto" else int(n_terms)
    if target is not None and target > cand.size:
        tp = t[t > 0]
        cand = np.geomspace(tp.min(), tp.max(), target)
    bounds = (float(np.log10(cand.min())) - 1.0, float(np.log10(cand.max())) + 1.0)
    taus, g, rms_min = refine(t, y, cand, bounds)
    limit = rms_min * (1 + rel_tol) + abs_tol
    while taus.size > 0 and (target is None or taus.size > target):
        # Rank the removals by a quick refit with the other τ held, then refine the best two.
        quick = []
        for j in range(taus.size):
            sub = np.delete(taus, j)
            quick.append((_rms(t, y, solve_g(t, y, sub), sub), j))
        quick.sort()
        best = min((refine(t, y, np.delete(taus, j), bounds) for _, j in quick[:2]), key=lambda r: r[2])
        if target is None and best[2] > limit:
            break
        taus, g, _ = best
    if target is None:
        # A zero term is no term.
        nz = g > 0
        taus, g = taus[nz], g[nz]
    r = g_r(t, g, taus) - y
    se_g, se_tau = _stderr(t, y, g, taus)
    return PronyFit(
        g=g,
        tau_s=taus,
        stderr=se_g,
        tau_stderr_s=se_tau,
        rms=float(np.sqrt(np.mean(r**2))),
        max_err=float(np.max(np.abs(r))),
        rms_all_terms=rms_min,
        n_candidates=int(cand.size),
    )
