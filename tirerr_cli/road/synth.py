"""Random road synthesis by inverse DFT (P 13-19; PHYSICS §4).

A record of N samples at step Δ (Δx in m, or Δt = Δx / v in s) has the DFT lines
f_k = k Δf, Δf = 1 / (N Δ). Each line in the band gets the deterministic amplitude

    |X(k)| = N √(S(f_k) Δf / 2)                                  (P 17-18)

(S one-sided, so S Δf / 2 is the two-sided power of line k, P 15) and an independent phase
φ_k uniform on [0, 2π) (P 16); X(N-k) = conj X(k) (Hermitian symmetry, P 19) makes the
inverse DFT real. Line k then carries the cosine √(2 S(f_k) Δf) cos(2π f_k t + φ_k), of
variance S(f_k) Δf, so the record's variance is Σ S Δf ≈ ∫ S over the band.
Lines outside the band (DC and the Nyquist line included) are zero.

`numpy.fft.irfft` is that inverse DFT: it takes lines 0..N/2 and builds the conjugate half
itself. Phases are drawn for every line 0..N/2, in order, from one `numpy.random.Generator`
seeded with `road.seed`, so the same seed gives the same road bit for bit, and narrowing the
band keeps the phases of the lines that remain.

The synthesis is done in space: with f = v Ω, S(f) Δf = S(Ω) ΔΩ exactly (P 12), so the time
form at any speed gives the same samples (tests check it) and one spatial road serves every
speed.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from scipy.fft import next_fast_len

# Record length unit: the synthesised record is a multiple of LINES_PER_LO / lo long, so the
# lowest octave of the band holds ~LINES_PER_LO spectral lines (a road much shorter than the
# longest wavelength 1/lo would have almost no lines there) and Welch can resolve it.
LINES_PER_LO = 50.0
MAX_SAMPLES = 50_000_000


def line_amplitudes(
    psd: Callable[[np.ndarray], np.ndarray], n_samples: int, step: float, band: tuple[float, float]
) -> tuple[np.ndarray, np.ndarray]:
    """Frequencies f_k (k = 0..N/2) and |X(k)| = N √(S(f_k) Δf / 2) (P 17-18), zero outside
    `band` and at DC and Nyquist. `psd` is one-sided, in the units of 1/step."""
    lo, hi = band
    k = np.arange(n_samples // 2 + 1)
    df = 1.0 / (n_samples * step)
    f = k * df
    # A line on a band edge (to rounding) is in the band, in time and in space alike.
    tol = 1e-9
    use = (f >= lo * (1 - tol)) & (f <= hi * (1 + tol)) & (k > 0) & (2 * k < n_samples)
    amp = np.zeros(k.size)
    amp[use] = n_samples * np.sqrt(psd(f[use]) * df / 2.0)
    return f, amp


def draw_phases(seed: int, n_lines: int) -> np.ndarray:
    """Independent phases, uniform on [0, 2π), one per line 0..N/2 (P 16)."""
    return np.random.default_rng(seed).uniform(0.0, 2.0 * np.pi, size=n_lines)


def inverse_dft(
    amp: np.ndarray,
    phases: np.ndarray,
    n_samples: int,
    freqs: np.ndarray | None = None,
    delay: float = 0.0,
) -> np.ndarray:
    """Real record from lines 0..N/2 with Hermitian symmetry (P 19). A `delay` (units of
    1/freqs) evaluates the same band-limited periodic signal at t - delay, exactly."""
    phi = phases if delay == 0.0 else phases - 2.0 * np.pi * freqs * delay
    return np.fft.irfft(amp * np.exp(1j * phi), n=n_samples)


def synthesize(
    psd, n_samples: int, step: float, band: tuple[float, float], seed: int
) -> np.ndarray:
    """One record of N samples at `step` (P 13-19), in time or in space."""
    f, amp = line_amplitudes(psd, n_samples, step, band)
    return inverse_dft(amp, draw_phases(seed, f.size), n_samples)


def record_samples(length_needed_m: float, spacing_m: float, band: tuple[float, float]) -> int:
    """Samples of the stationary record: a whole number of LINES_PER_LO/lo units covering
    `length_needed_m`, rounded up to a fast FFT length. It depends only on the band, the
    spacing and (for roads longer than one unit) the length, not on the speed, so the same
    seed gives the same road at every speed."""
    unit_m = LINES_PER_LO / band[0]
    length_m = unit_m * max(1, math.ceil(length_needed_m / unit_m - 1e-9))
    # Rounded up to a 2-3-5-smooth count: an FFT of a large prime length is slow.
    return next_fast_len(math.ceil(length_m / spacing_m - 1e-9), real=True)


@dataclass(frozen=True)
class StationaryRoad:
    """A periodic, band-limited random road r(ξ) of N samples at `spacing_m` (P 13-19)."""

    spacing_m: float
    n_samples: int
    n_cycles_per_m: np.ndarray  # Ω_k, k = 0..N/2
    amplitude_dft: np.ndarray  # |X(k)|
    phase_rad: np.ndarray  # φ_k

    @classmethod
    def generate(
        cls, psd, length_m: float, spacing_m: float, band: tuple[float, float], seed: int
    ) -> StationaryRoad:
        """A road at least `length_m` long (see :func:`record_samples`); `psd` is S(Ω), m³."""
        n = record_samples(length_m, spacing_m, band)
        if n > MAX_SAMPLES:
            raise ValueError(f"{n} samples needed (more than {MAX_SAMPLES})")
        f, amp = line_amplitudes(psd, n, spacing_m, band)
        return cls(spacing_m, n, f, amp, draw_phases(seed, f.size))

    @property
    def length_m(self) -> float:
        return self.n_samples * self.spacing_m

    def samples(self, delay_m: float = 0.0) -> np.ndarray:
        """r(j Δx - delay_m) for j = 0..N-1."""
        return inverse_dft(
            self.amplitude_dft, self.phase_rad, self.n_samples, self.n_cycles_per_m, delay_m
        )

    def cosine_amplitudes_m(self) -> np.ndarray:
        """Amplitude of the cosine each line contributes: 2 |X(k)| / N = √(2 S ΔΩ)."""
        return 2.0 * self.amplitude_dft / self.n_samples

    def variance_m2(self) -> float:
        """Σ S(Ω_k) ΔΩ over the band: the exact variance of the periodic record."""
        return float(np.sum(self.cosine_amplitudes_m() ** 2) / 2.0)

    def evaluate(self, xi_m) -> np.ndarray:
        """r(ξ) as the explicit sum of cosines (slow; an independent path for checks)."""
        xi = np.atleast_1d(np.asarray(xi_m, dtype=float))
        a = self.cosine_amplitudes_m()
        use = a > 0
        arg = 2.0 * np.pi * np.outer(xi, self.n_cycles_per_m[use]) + self.phase_rad[use]
        return np.cos(arg) @ a[use]
