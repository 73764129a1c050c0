"""DMA frequency sweeps at several temperatures -> master curve and shift law (PHYSICS §1.5).

Input (CONTRACT: Compounds): `temperature_c,frequency_hz,storage_modulus_mpa,loss_modulus_mpa`,
E' and E'' for dma_mode tension, G' and G'' for shear. Lines starting with `#` are comments.
Rows whose temperatures lie within SWEEP_GAP_K of one another (a chain in sorted order) are one
sweep, at their mean temperature: a DMA's thermocouple reads a few tenths of a kelvin apart
from one frequency to the next (pyvisco's example data do), and sweeps lie 5-10 K apart.

Time-temperature superposition, the steps:
1. every sweep's log10 E'(log10 f) smoothed by a polynomial (degree up to 3): it bridges the
   noise and lets two sweeps be compared between their points;
2. adjacent sweeps shifted onto one another: the horizontal shift s (decades) that minimises the
   mean squared difference of log E' between each sweep's points and the other's polynomial, over the part of the frequency axis both cover (at least MIN_OVERLAP points of
   each). Two sweeps whose storage moduli share no range cannot be laid on one another: no
   master curve (one message, exit 2). The shift factors chain outward from the reference
   sweep: log10 a_T(T_k+1) = log10 a_T(T_k) + s, and reduced frequency f_r = f a_T;
3. a shift law fitted to the measured log10 a_T: WLF
       log10 a_T = -C1 (T - T_ref) / (C2 + T - T_ref)                    (PHYSICS §1.5)
   or, where WLF does not fit the measured factors within shift_tolerance_decades RMS (or with
   fewer than three temperatures), a polynomial log10 a_T = Σ_k p_k (T - T_ref)^k, k = 1..3;
4. the master curve at the running temperature T_run: f_r = f a_T(T) / a_T(T_run), from the
   measured factors and the law's a_T(T_run) (so a running temperature that is a measured one
   uses the measured factors alone).
"""

from __future__ import annotations

import logging
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from scipy.optimize import least_squares, minimize_scalar

from ..config import ConfigError
from .data import _read_table

log = logging.getLogger("tirerr")

HEADER = ("temperature_c", "frequency_hz", "storage_modulus_mpa", "loss_modulus_mpa")
SWEEP_GAP_K = 1.0  # rows within 1 K (chained) are one sweep
MIN_SWEEP_POINTS = 3  # distinct frequencies in a sweep
MIN_OVERLAP = 2  # points of each sweep inside the other's frequency range at the chosen shift
POLY_MAX_DEGREE = 3
SHIFT_GRID_DECADES = 0.005
T_MATCH_K = 0.5  # a running temperature this close to a sweep's is that sweep's


@dataclass(frozen=True)
class DmaData:
    mode: str  # tension (E', E'') | shear (G', G'')
    temperature_c: np.ndarray  # per row, as read
    frequency_hz: np.ndarray
    storage_mpa: np.ndarray
    loss_mpa: np.ndarray
    sweep: np.ndarray  # sweep index of each row (sweeps in increasing temperature)
    sweep_temperature_c: np.ndarray  # mean temperature of each sweep
    path: Path | None
    header: str

    @property
    def modulus(self) -> str:
        return "E" if self.mode == "tension" else "G"


def group_sweeps(temperature_c: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Sweep index per row and each sweep's mean temperature (see the module docstring)."""
    order = np.argsort(temperature_c, kind="stable")
    ts = temperature_c[order]
    idx_sorted = np.concatenate([[0], np.cumsum(np.diff(ts) > SWEEP_GAP_K)]) if ts.size else np.zeros(0, int)
    sweep = np.empty(ts.size, dtype=int)
    sweep[order] = idx_sorted
    means = np.array([temperature_c[sweep == k].mean() for k in range(int(idx_sorted[-1]) + 1 if ts.size else 0)])
    return sweep, means


def read_dma(path: str | Path, mode: str = "tension") -> DmaData:
    """Read and check a DMA table; every problem is one ConfigError naming the file (and line)."""
    _, data, lines, header = _read_table(path, [HEADER])
    path = Path(path)
    mod = "E" if mode == "tension" else "G"
    names = {2: f"storage_modulus_mpa ({mod}')", 3: f"loss_modulus_mpa ({mod}'')"}
    for i, row in enumerate(data):
        t, f, e1, e2 = row
        if t <= -273.15:
            raise ConfigError(f"{path}:{lines[i]}: temperature_c {t:g} is below absolute zero")
        if f <= 0:
            raise ConfigError(f"{path}:{lines[i]}: frequency_hz {f:g}; allowed: frequency_hz > 0")
        for col in (2, 3):
            v = row[col]
            if v <= 0:
                what = "negative" if v < 0 else "zero"
                raise ConfigError(f"{path}:{lines[i]}: {names[col]} {v:g} is {what}; allowed: moduli > 0 (MPa)")
    if data.shape[0] == 0:
        raise ConfigError(f"{path}: no data rows; expected {','.join(HEADER)}")
    sweep, tmean = group_sweeps(data[:, 0])
    for k, tk in enumerate(tmean):
        nf = np.unique(data[sweep == k, 1]).size
        if nf < MIN_SWEEP_POINTS:
            raise ConfigError(
                f"{path}: the sweep at {tk:.4g} °C has {nf} distinct frequencies; at least {MIN_SWEEP_POINTS} needed"
            )
    return DmaData(mode, data[:, 0].copy(), data[:, 1].copy(), data[:, 2].copy(), data[:, 3].copy(),
                   sweep, tmean, path, header)


# --- 1-2: pairwise shifts ------------------------------------------------------------------------

@dataclass(frozen=True)
class _Sweep:
    x: np.ndarray  # log10 f
    y1: np.ndarray  # log10 storage
    y2: np.ndarray  # log10 loss
    p1: np.ndarray  # polynomial coefficients (np.polyval order)
    p2: np.ndarray


def _sweep(d: DmaData, k: int) -> _Sweep:
    m = d.sweep == k
    x, y1, y2 = np.log10(d.frequency_hz[m]), np.log10(d.storage_mpa[m]), np.log10(d.loss_mpa[m])
    deg = min(POLY_MAX_DEGREE, np.unique(x).size - 1)
    return _Sweep(x, y1, y2, np.polyfit(x, y1, deg), np.polyfit(x, y2, deg))


def _pair_cost(a: _Sweep, b: _Sweep, s: float) -> float:
    """Mean squared log E' mismatch of b shifted by s decades onto a (both ways). The storage
    modulus alone, as pyvisco and most DMA software shift: E'' of filled rubber and of glassy
    polymers carries secondary processes that shift differently (on pyvisco's example data
    below -5 °C, E'' would pull the shifts the other way)."""
    xb = b.x + s
    in_b = (xb >= a.x.min()) & (xb <= a.x.max())
    xa = a.x - s
    in_a = (xa >= b.x.min()) & (xa <= b.x.max())
    if in_b.sum() < MIN_OVERLAP or in_a.sum() < MIN_OVERLAP:
        return np.inf
    r = np.concatenate([b.y1[in_b] - np.polyval(a.p1, xb[in_b]), a.y1[in_a] - np.polyval(b.p1, xa[in_a])])
    return float(np.mean(r**2))


def pair_shift(a: _Sweep, b: _Sweep) -> tuple[float, float]:
    """(s, RMS mismatch): b's log10 f + s lays b on a. A fine grid over every shift with an
    overlap, then a bounded refinement around the best grid point (deterministic)."""
    lo, hi = a.x.min() - b.x.max(), a.x.max() - b.x.min()
    grid = np.arange(lo, hi + SHIFT_GRID_DECADES / 2, SHIFT_GRID_DECADES)
    cost = np.array([_pair_cost(a, b, s) for s in grid])
    if not np.isfinite(cost).any():
        return np.nan, np.inf
    j = int(np.argmin(cost))
    res = minimize_scalar(lambda s: _pair_cost(a, b, s), bounds=(grid[j] - SHIFT_GRID_DECADES, grid[j] + SHIFT_GRID_DECADES),
                          method="bounded", options={"xatol": 1e-7})
    s, c = (float(res.x), float(res.fun)) if res.fun <= cost[j] else (float(grid[j]), float(cost[j]))
    return s, float(np.sqrt(c))


def measured_shifts(d: DmaData, ref: int) -> tuple[np.ndarray, np.ndarray]:
    """log10 a_T of every sweep relative to sweep `ref`, and each adjacent pair's RMS mismatch."""
    n = d.sweep_temperature_c.size
    sw = [_sweep(d, k) for k in range(n)]
    la = np.zeros(n)
    mis = np.full(n, np.nan)  # mis[k]: between sweep k and its neighbour toward ref
    for k in list(range(ref + 1, n)) + list(range(ref - 1, -1, -1)):
        j = k - 1 if k > ref else k + 1
        a, b = sw[j], sw[k]
        ta, tb = d.sweep_temperature_c[j], d.sweep_temperature_c[k]
        if a.y1.max() < b.y1.min() or b.y1.max() < a.y1.min():
            lo, hi = sorted([(ta, a), (tb, b)], key=lambda p: p[0])
            raise ConfigError(
                f"{d.path}: cannot build a master curve: the sweeps at {lo[0]:.4g} °C and {hi[0]:.4g} °C do not "
                f"overlap after shifting (storage moduli {10**lo[1].y1.min():.4g}-{10**lo[1].y1.max():.4g} and "
                f"{10**hi[1].y1.min():.4g}-{10**hi[1].y1.max():.4g} MPa share no range); measure at closer "
                "temperatures or over a wider frequency range"
            )
        s, rms = pair_shift(a, b)
        if not np.isfinite(s):
            raise ConfigError(
                f"{d.path}: cannot build a master curve: no shift lays the sweep at {tb:.4g} °C on the one at "
                f"{ta:.4g} °C with {MIN_OVERLAP} or more points of each overlapping"
            )
        la[k] = la[j] + s
        mis[k] = rms
    return la, mis


# --- 3: shift laws --------------------------------------------------------------------------------

def wlf(t_c, tref_c: float, c1: float, c2: float) -> np.ndarray:
    dt = np.asarray(t_c, float) - tref_c
    return -c1 * dt / (c2 + dt)


@dataclass
class ShiftLaw:
    tref_c: float
    law: str  # wlf | polynomial | none (one temperature)
    wlf_c1: float = np.nan
    wlf_c2: float = np.nan
    poly: np.ndarray = None  # p_1..p_d of (T - T_ref)^k
    rms_decades: float = 0.0  # the chosen law against the measured factors
    rms_wlf: float = np.nan
    rms_polynomial: float = np.nan

    def __call__(self, t_c) -> np.ndarray:
        t = np.asarray(t_c, float)
        if self.law == "wlf":
            return wlf(t, self.tref_c, self.wlf_c1, self.wlf_c2)
        if self.law == "polynomial":
            dt = t - self.tref_c
            return sum(p * dt ** (k + 1) for k, p in enumerate(self.poly))
        return np.zeros_like(t)

    def describe(self) -> str:
        if self.law == "wlf":
            return f"WLF, T_ref {self.tref_c:.4g} °C, C1 {self.wlf_c1:.4g}, C2 {self.wlf_c2:.4g} K"
        if self.law == "polynomial":
            terms = " ".join(f"{p:+.4g}·ΔT^{k + 1}" for k, p in enumerate(self.poly))
            return f"polynomial in ΔT = T - {self.tref_c:.4g} °C: {terms}"
        return f"one temperature ({self.tref_c:.4g} °C), no shift"


def fit_wlf(t_c: np.ndarray, la: np.ndarray, tref_c: float, free_offset: bool, t_span: tuple[float, float]):
    """(C1, C2, offset, RMS) of WLF + offset to the measured factors, or None when it cannot be
    fitted. C2 is kept above T_ref - min T so the law has no pole over the temperatures used."""
    n_par = 2 + int(free_offset)
    if t_c.size < n_par + 1:
        return None
    c2_lo = tref_c - t_span[0] + 1e-3
    dt = t_c - tref_c
    slope = np.polyfit(dt, la, 1)[0] if t_c.size > 1 else -0.1
    best = None
    for c2_0 in (10.0, 30.0, 100.0, 300.0, 1000.0):
        c2_0 = max(c2_0, c2_lo + 1.0)
        x0 = [max(-slope * c2_0, 1e-3), c2_0] + ([0.0] if free_offset else [])

        def res(x):
            return wlf(t_c, tref_c, x[0], x[1]) + (x[2] if free_offset else 0.0) - la

        lo = [0.0, c2_lo] + ([-np.inf] if free_offset else [])
        hi = [1e4, 1e5] + ([np.inf] if free_offset else [])
        sol = least_squares(res, x0, bounds=(lo, hi), xtol=1e-14, ftol=1e-14, gtol=1e-14, max_nfev=2000)
        rms = float(np.sqrt(np.mean(sol.fun**2)))
        if best is None or rms < best[3] - 1e-15:
            best = (float(sol.x[0]), float(sol.x[1]), float(sol.x[2]) if free_offset else 0.0, rms)
    return best


def fit_polynomial(t_c: np.ndarray, la: np.ndarray, tref_c: float, free_offset: bool):
    """(p_1..p_d, offset, RMS) by linear least squares, degree min(3, points - 1 - offset)."""
    deg = min(POLY_MAX_DEGREE, t_c.size - 1 - int(free_offset))
    if deg < 1:
        return None
    dt = t_c - tref_c
    cols = [dt ** (k + 1) for k in range(deg)] + ([np.ones_like(dt)] if free_offset else [])
    A = np.stack(cols, axis=1)
    coef = np.linalg.lstsq(A, la, rcond=None)[0]
    off = float(coef[-1]) if free_offset else 0.0
    p = coef[:deg]
    rms = float(np.sqrt(np.mean((A @ coef - la) ** 2)))
    return p, off, rms


# --- 4: the master curve -------------------------------------------------------------------------

@dataclass
class MasterCurve:
    data: DmaData
    law: ShiftLaw
    sweep_log10_aT: np.ndarray  # measured, relative to T_ref, per sweep
    pair_mismatch: np.ndarray  # RMS log-modulus mismatch of each sweep with its neighbour toward the reference
    temperature_c: float  # the running temperature the curve is reduced to
    log10_aT_run: float  # law at T_run (0 when T_run is the reference)
    extrapolated: bool  # T_run outside the measured temperatures

    @property
    def row_log10_shift(self) -> np.ndarray:
        """log10 (f_r / f) of every row, reduced to the running temperature."""
        return self.sweep_log10_aT[self.data.sweep] - self.log10_aT_run

    @property
    def reduced_frequency_hz(self) -> np.ndarray:
        return self.data.frequency_hz * 10.0 ** self.row_log10_shift


def build(d: DmaData, t_run_c: float, tref_c: float | None = None, law: str = "auto",
          tolerance_decades: float = 0.1, where: str = "") -> MasterCurve:
    """Master curve of `d` reduced to the running temperature t_run_c (module docstring)."""
    ts = d.sweep_temperature_c
    where = where or str(d.path)
    if ts.size == 1:
        if abs(t_run_c - ts[0]) > T_MATCH_K:
            raise ConfigError(
                f"{d.path}: one temperature only ({ts[0]:.4g} °C), so no shift law: the running temperature "
                f"{t_run_c:.4g} °C must be that one (materials.temperature_c), or measure more temperatures"
            )
        sl = ShiftLaw(float(ts[0]), "none", poly=np.zeros(0))
        return MasterCurve(d, sl, np.zeros(1), np.full(1, np.nan), t_run_c, 0.0, False)
    target = t_run_c if tref_c is None else tref_c
    ref = int(np.argmin(np.abs(ts - target)))
    la, mis = measured_shifts(d, ref)
    if tref_c is None or abs(tref_c - ts[ref]) <= T_MATCH_K:
        tr, free = float(ts[ref]), False
    else:
        tr, free = float(tref_c), True
    span = (float(min(ts.min(), t_run_c)), float(max(ts.max(), t_run_c)))
    w = fit_wlf(ts, la, tr, free, span)
    pl = fit_polynomial(ts, la, tr, free)
    rms_w = w[3] if w else np.nan
    rms_p = pl[2] if pl else np.nan
    if law == "wlf" and w is None:
        raise ConfigError(f"{where}: shift_law wlf needs at least {3 + int(free)} temperatures, {d.path} has {ts.size}")
    use_wlf = law == "wlf" or (law == "auto" and w is not None and rms_w <= tolerance_decades)
    if use_wlf:
        sl = ShiftLaw(tr, "wlf", w[0], w[1], np.zeros(0), rms_w, rms_w, rms_p)
        off = w[2]
        if w[3] > tolerance_decades:
            log.warning("%s: WLF fits the measured shift factors to %.3g decades RMS (tolerance %.3g)", where, w[3], tolerance_decades)
    else:
        sl = ShiftLaw(tr, "polynomial", poly=np.asarray(pl[0], float), rms_decades=rms_p, rms_wlf=rms_w, rms_polynomial=rms_p)
        off = pl[1]
        if law == "auto":
            log.info("%s: WLF %s; shift law: polynomial in T", where,
                     "not fittable" if w is None else f"fits to {rms_w:.3g} decades RMS (> {tolerance_decades:g})")
    la = la - off  # relative to T_ref (zero offset when T_ref is a measured temperature)
    if sl.law == "wlf" and sl.wlf_c2 + t_run_c - tr <= 0:
        raise ConfigError(f"{where}: the WLF law has a pole at or above the running temperature {t_run_c:.4g} °C")
    run_is_ref = abs(t_run_c - tr) <= 1e-12
    la_run = 0.0 if run_is_ref else float(sl(t_run_c))
    extrap = bool(t_run_c < ts.min() - T_MATCH_K or t_run_c > ts.max() + T_MATCH_K)
    if extrap:
        log.warning("%s: the running temperature %.4g °C lies outside the measured %.4g-%.4g °C; its shift is the "
                    "law's extrapolation", where, t_run_c, ts.min(), ts.max())
    return MasterCurve(d, sl, la, mis, float(t_run_c), la_run, extrap)


def measured_tan_delta_at(d: DmaData, f_hz: float) -> tuple[np.ndarray, np.ndarray]:
    """(temperature_c, tan δ) of each sweep at f_hz, interpolated in log f, for sweeps whose
    frequencies span f_hz (the others are left out)."""
    tt, td = [], []
    for k, tk in enumerate(d.sweep_temperature_c):
        m = d.sweep == k
        x = np.log10(d.frequency_hz[m])
        if not (x.min() <= np.log10(f_hz) <= x.max()):
            continue
        o = np.argsort(x, kind="stable")
        tan = (d.loss_mpa[m] / d.storage_mpa[m])[o]
        tt.append(tk)
        td.append(float(np.interp(np.log10(f_hz), x[o], tan)))
    return np.array(tt), np.array(td)
