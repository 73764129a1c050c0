"""Power spectral density of road elevation (P 11-12; PHYSICS §4).

Every PSD in this package is **one-sided**: S(Ω) is defined for Ω > 0 and the variance of
the elevation is ∫_0^∞ S(Ω) dΩ. The two-sided G of the paper's DFT (P 15) is G = S / 2.

Spatial form (P 11), Ω in cycles/m, S in m²/(cycles/m) = m³:

    S(Ω) = Csp Ω^(-N)

with Wong's road constants (the paper's Table 3), and the ISO 8608 classes A-H.
ISO 8608 gives the displacement PSD Gd(n) = Gd(n0) (n/n0)^(-w), n0 = 0.1 cycles/m, w = 2, as a
*one-sided* PSD in m³ (its variance is ∫_0^∞ Gd dn); the code uses the class's geometric
mean Gd(n0). Being one-sided already, it needs no factor: S(Ω) = Gd(Ω), i.e. N = w = 2 and
Csp = Gd(n0) · n0².

Time form at speed v (P 12), f = v Ω in Hz, S in m²/Hz:

    S(f) = Csp v^(N-1) f^(-N)

which follows from S(f) df = S(Ω) dΩ: the same variance sits in the same band.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

ISO_N0_CYCLES_PER_M = 0.1
# Geometric-mean Gd(n0) of the ISO 8608 classes, m³ (PHYSICS §4).
ISO_GD_N0_M3 = {
    c: g * 1e-6 for c, g in zip("ABCDEFGH", (16, 64, 256, 1024, 4096, 16384, 65536, 262144))
}


@dataclass(frozen=True)
class PowerLawPSD:
    """One-sided S(Ω) = Csp Ω^(-N) of road elevation (P 11); Ω in cycles/m, S in m³."""

    name: str
    n_exponent: float  # N
    csp: float  # Csp: S(Ω) in m³ with Ω in cycles/m
    label: str = ""

    def spatial_m3(self, n_cycles_per_m):
        """S(Ω) (P 11), m³. Defined for Ω > 0."""
        n = np.asarray(n_cycles_per_m, dtype=float)
        with np.errstate(divide="ignore"):
            return self.csp * n ** (-self.n_exponent)

    def temporal_m2_per_hz(self, f_hz, speed_m_s: float):
        """S(f) = Csp v^(N-1) f^(-N) (P 12), m²/Hz, for a vehicle at `speed_m_s`."""
        f = np.asarray(f_hz, dtype=float)
        with np.errstate(divide="ignore"):
            return self.csp * speed_m_s ** (self.n_exponent - 1.0) * f ** (-self.n_exponent)

    def band_variance_m2(self, lo: float, hi: float) -> float:
        """∫_lo^hi S(Ω) dΩ, m²: the variance of a road band-limited to [lo, hi] cycles/m."""
        n = self.n_exponent
        if abs(n - 1.0) < 1e-12:
            return float(self.csp * np.log(hi / lo))
        return float(self.csp * (hi ** (1.0 - n) - lo ** (1.0 - n)) / (1.0 - n))


# Wong, Theory of Ground Vehicles: the paper's Table 3.
_WONG = {
    "smooth_runway": (3.8, 4.3e-11, "smooth runway"),
    "rough_runway": (2.1, 8.1e-6, "rough runway"),
    "smooth_highway": (2.1, 4.8e-7, "smooth highway"),
    "highway_with_gravel": (2.1, 4.4e-6, "highway with gravel"),
    "pasture": (1.6, 3.0e-4, "pasture"),
    "plowed_field": (1.6, 6.5e-4, "plowed field"),
}

SURFACE_PSD: dict[str, PowerLawPSD] = {
    name: PowerLawPSD(name, n, c, label) for name, (n, c, label) in _WONG.items()
}
for _c, _gd in ISO_GD_N0_M3.items():
    SURFACE_PSD[f"iso8608_{_c}"] = PowerLawPSD(
        f"iso8608_{_c}", 2.0, _gd * ISO_N0_CYCLES_PER_M**2, f"ISO 8608 class {_c}"
    )


def surface_psd(surface: str) -> PowerLawPSD:
    try:
        return SURFACE_PSD[surface]
    except KeyError:
        raise KeyError(f"unknown surface {surface!r}; allowed: {', '.join(SURFACE_PSD)}") from None
