"""Drucker stability of a fitted hyperelastic model (PHYSICS §1.1: "a fitter also reports
Drucker stability over a stretch range, as commercial codes do").

Criterion used here: the nominal stress must rise with stretch, dP/dλ > 0, along each of the
three homogeneous incompressible paths (uniaxial, equibiaxial, pure shear), in tension
(λ > 1) and compression (λ < 1). This is the practical criterion of a material "evaluate"
report: where dP/dλ ≤ 0 a test specimen would neck or snap through, and an FE model that
reaches those stretches loses uniqueness. (ABAQUS's own Drucker check asks dσ:dε > 0 for the
true stress and logarithmic strain increments in the same three modes, i.e. λP + λ² dP/dλ > 0
in uniaxial tension: in tension (P > 0) dP/dλ > 0 implies it, so the criterion used here is
the stricter one there; in compression (P < 0) it is the weaker one.)

The derivative is a central difference of the closed-form P on a log-spaced stretch grid;
the unstable intervals are reported with the grid's resolution (~0.5 %).
"""

from __future__ import annotations

import numpy as np

from .hyperelastic import MODES, Model

DEFAULT_RANGE = (0.1, 10.0)


def slope(model: Model, mode: str, lam: np.ndarray, p) -> np.ndarray:
    """dP/dλ by central differences (relative step: exact to ~1e-8 for these smooth P)."""
    h = 1e-6 * lam
    return (model.nominal_stress(mode, lam + h, p) - model.nominal_stress(mode, lam - h, p)) / (2 * h)


def unstable_ranges(
    model: Model, p, stretch_range: tuple[float, float] = DEFAULT_RANGE, n: int = 1201
) -> dict[str, list[tuple[float, float]]]:
    """Stretch intervals [lo, hi] in each mode where dP/dλ ≤ 0 (empty list: stable)."""
    lo, hi = stretch_range
    lam = np.geomspace(lo, hi, n)
    out: dict[str, list[tuple[float, float]]] = {}
    for mode in MODES:
        with np.errstate(all="ignore"):
            d = slope(model, mode, lam, p)
        bad = ~(d > 0)  # NaN / inf count as unstable
        ranges: list[tuple[float, float]] = []
        i = 0
        while i < n:
            if bad[i]:
                j = i
                while j + 1 < n and bad[j + 1]:
                    j += 1
                ranges.append((float(lam[i]), float(lam[j])))
                i = j + 1
            else:
                i += 1
        out[mode] = ranges
    return out


def is_stable(ranges: dict[str, list[tuple[float, float]]]) -> bool:
    return not any(ranges.values())


def describe(ranges: dict[str, list[tuple[float, float]]]) -> str:
    """'uniaxial λ 0.10-0.35; equibiaxial λ 4.2-10' or 'stable'."""
    parts = []
    for mode, rs in ranges.items():
        if rs:
            parts.append(f"{mode} λ " + ", ".join(f"{a:.3g}-{b:.3g}" for a, b in rs))
    return "; ".join(parts) if parts else "stable"


def to_array(rs: list[tuple[float, float]]) -> np.ndarray:
    return np.asarray(rs, dtype=float).reshape(-1, 2)
