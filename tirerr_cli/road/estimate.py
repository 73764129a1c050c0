"""Welch estimate of a profile's elevation PSD (PHYSICS §4 check).

One-sided, density scaling, against spatial frequency: with fs = 1/Δx samples per metre,
`scipy.signal.welch` returns m²/(cycles/m) = m³ against cycles/m, the units of S(Ω) (P 11).
Hann windows overlapping by half, each segment's mean removed.
"""

from __future__ import annotations

import numpy as np
from scipy.signal import welch


def default_segment(n_samples: int) -> int:
    """Largest power of two <= N/4 (7 or more half-overlapping segments); one segment of the
    whole record below 64 samples."""
    if n_samples < 64:
        return max(1, n_samples)
    return 1 << int(np.floor(np.log2(n_samples / 4.0)))


def welch_psd_m3(
    z_m: np.ndarray, spacing_m: float, nperseg: int | None = None
) -> tuple[np.ndarray, np.ndarray]:
    """(Ω in cycles/m, one-sided Welch PSD in m³) of a uniformly sampled profile."""
    z = np.asarray(z_m, dtype=float)
    seg = default_segment(z.size) if nperseg is None else min(int(nperseg), z.size)
    n, s = welch(
        z,
        fs=1.0 / spacing_m,
        window="hann",
        nperseg=seg,
        noverlap=seg // 2,
        detrend="constant",
        return_onesided=True,
        scaling="density",
    )
    return n, s


def octave_edges(band: tuple[float, float]) -> list[tuple[float, float]]:
    """Octaves lo·2^j .. lo·2^(j+1) covering the band, the last one cut at hi."""
    lo, hi = band
    edges = []
    a = lo
    while a < hi * (1 - 1e-12):
        b = min(2.0 * a, hi)
        edges.append((a, b))
        a = b
    return edges
