"""Rayleigh damping C = α M + β K (P 5-6, PHYSICS §1.3).

A mode of circular frequency ω gets the damping ratio ζ(ω) = α/(2ω) + βω/2. Given a target
ζ at two frequencies ω1 < ω2 the two equations ζ = α/(2ω_k) + βω_k/2 solve to
    α = 2ζ ω1 ω2 / (ω1 + ω2),   β = 2ζ / (ω1 + ω2),
and ζ(ω) dips below the target between ω1 and ω2 (minimum ζ·2√(ω1ω2)/(ω1+ω2) at √(ω1ω2))
and rises outside them.
"""

from __future__ import annotations

import math

import numpy as np

from .schema import RayleighCfg


def from_damping_ratio(zeta: float, f1_hz: float, f2_hz: float) -> tuple[float, float]:
    w1, w2 = 2 * math.pi * f1_hz, 2 * math.pi * f2_hz
    return 2 * zeta * w1 * w2 / (w1 + w2), 2 * zeta / (w1 + w2)


def damping_ratio(alpha: float, beta: float, f_hz) -> np.ndarray:
    w = 2 * np.pi * np.asarray(f_hz, dtype=float)
    return alpha / (2 * w) + beta * w / 2


def coefficients(cfg: RayleighCfg) -> tuple[float, float, str]:
    """(alpha_per_s, beta_s, how they were obtained)."""
    if cfg.damping_ratio is not None:
        f1, f2 = cfg.frequencies_hz
        a, b = from_damping_ratio(cfg.damping_ratio, f1, f2)
        return a, b, f"damping ratio {cfg.damping_ratio:g} at {f1:g} and {f2:g} Hz"
    return float(cfg.alpha_per_s or 0.0), float(cfg.beta_s or 0.0), "given"


def step_factor(beta: float, omega_max: float) -> float:
    """P 10: Δt_damped / Δt_undamped = √(1+ξ²) - ξ, ξ = β ω_max / 2."""
    xi = beta * omega_max / 2
    return math.sqrt(1 + xi * xi) - xi
