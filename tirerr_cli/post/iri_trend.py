"""Rolling resistance against road roughness (issue 34; PHYSICS §5.5): RUN_SWEEP/iri_trend.csv.

Per speed and metric, over the sweep's finished points (each road seed of each class is one
point; its x is the IRI its own calculation window has, as gen-road computes it):

* the ordinary least-squares line metric = intercept + slope · IRI with the Student-t 95 %
  interval of the slope on n - 2 degrees of freedom (CONTRACT: iri_trend.csv);
* beside it the quadratic a + b IRI + c IRI² (Louhghalam, Tootkaboni & Ulm 2015: a linear
  quarter car's damper dissipates ∝ IRI²), with the interval of c on n - 3 degrees of freedom
  and the verdict on whether the quadratic term is needed at 95 % (its interval excludes 0);
* the flat-road value of the same tyre and speed (the mean of the speed's smooth-runway
  points, else the line's intercept: the figures' zero line), and the slope as a percentage
  per m/km of the flat-road CRR, the tyre's own loss on the smooth runway (what a drum
  measures; one denominator for every metric, so the damper's share, about zero on a flat
  road, is said against the tyre's CRR too).

A point whose tyre leaves the road for more than CONTACT_LOSS_LIMIT of its window is not in
the fit: the quarter car and the tyre then bounce, and the number is another regime's (the
sweep report lists those points by name).
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from ..artefacts import write_text
from .ensemble import SEED_KEY, SPEED_KEY, t_interval

METRICS = ("crr_tyre_loss", "crr_damper", "crr_signed", "crr_effective")
IRI_KEY = "iri_m_per_km"
CONTACT_LOSS_LIMIT = 0.01
FLAT_SURFACE = "smooth_runway"
SURFACE_KEY = "road.surface"
COLUMNS = ("speed_kmh", "metric", "n_points", "iri_min", "iri_max", "slope_per_iri", "slope_ci95_low",
           "slope_ci95_high", "intercept", "quad_a", "quad_b", "quad_c", "quad_c_ci95_low", "quad_c_ci95_high",
           "quadratic_needed", "flat_value", "flat_crr_tyre_loss", "slope_percent_of_flat", "slope_percent_ci95_low",
           "slope_percent_ci95_high", "n_excluded_contact_loss")


def lifts_off(row: dict) -> bool:
    """The tyre left the road for more than CONTACT_LOSS_LIMIT of the window."""
    f = row.get("contact_loss_fraction")
    return f is not None and math.isfinite(float(f)) and float(f) > CONTACT_LOSS_LIMIT


def ols(x, y) -> dict:
    """Least-squares line with the Student-t 95 % interval of its slope (n - 2 dof)."""
    from scipy import stats

    x, y = np.asarray(x, float), np.asarray(y, float)
    n = x.size
    out = {"n": n, "slope": math.nan, "intercept": math.nan, "ci95_low": math.nan, "ci95_high": math.nan}
    if n < 2 or np.ptp(x) == 0:
        return out
    xm = x.mean()
    sxx = float(np.sum((x - xm) ** 2))
    slope = float(np.sum((x - xm) * (y - y.mean())) / sxx)
    out.update(slope=slope, intercept=float(y.mean() - slope * xm))
    if n > 2:
        resid = y - (out["intercept"] + slope * x)
        se = math.sqrt(float(np.sum(resid ** 2)) / (n - 2) / sxx)
        half = float(stats.t.ppf(0.975, n - 2)) * se
        out.update(ci95_low=slope - half, ci95_high=slope + half)
    return out


def quadratic(x, y) -> dict:
    """a + b x + c x² by least squares; the Student-t 95 % interval of c (n - 3 dof)."""
    from scipy import stats

    x, y = np.asarray(x, float), np.asarray(y, float)
    n = x.size
    out = {"a": math.nan, "b": math.nan, "c": math.nan, "c_ci95_low": math.nan, "c_ci95_high": math.nan,
           "needed": ""}
    if n < 3 or np.unique(x).size < 3:
        return out
    X = np.column_stack([np.ones(n), x, x * x])
    coef, *_ = np.linalg.lstsq(X, y, rcond=None)
    out.update(a=float(coef[0]), b=float(coef[1]), c=float(coef[2]))
    if n > 3:
        resid = y - X @ coef
        s2 = float(np.sum(resid ** 2)) / (n - 3)
        cov = s2 * np.linalg.inv(X.T @ X)
        half = float(stats.t.ppf(0.975, n - 3)) * math.sqrt(float(cov[2, 2]))
        lo, hi = coef[2] - half, coef[2] + half
        out.update(c_ci95_low=float(lo), c_ci95_high=float(hi),
                   needed="yes" if (lo > 0 or hi < 0) else "no")
    return out


def trend_rows(rows: list[dict], keys: list[str]) -> list[dict]:
    """One row per speed and metric (COLUMNS)."""
    ok = [r for r in rows if r.get("status") == "ok" and r.get(IRI_KEY) is not None
          and math.isfinite(float(r[IRI_KEY]))]
    speeds = sorted({float(r[SPEED_KEY]) for r in ok}) if SPEED_KEY in keys else [math.nan]
    out = []
    for sp in speeds:
        at = [r for r in ok if SPEED_KEY not in keys or float(r[SPEED_KEY]) == sp]
        kept = [r for r in at if not lifts_off(r)]
        flat_crr = flat_mean(kept, "crr_tyre_loss")
        for m in METRICS:
            pts = [(float(r[IRI_KEY]), float(r[m])) for r in kept
                   if r.get(m) is not None and math.isfinite(float(r[m]))]
            if not pts:
                continue
            x, y = np.array(pts).T
            line, quad = ols(x, y), quadratic(x, y)
            flat_value = flat_mean(kept, m)
            if not math.isfinite(flat_value):
                flat_value = line["intercept"]
            den = flat_crr if math.isfinite(flat_crr) else (line["intercept"] if m == "crr_tyre_loss" else math.nan)

            def pct(s: float, den: float = den) -> float:
                return 100.0 * s / den if den and math.isfinite(den) else math.nan

            out.append({
                "speed_kmh": sp, "metric": m, "n_points": int(x.size), "iri_min": float(x.min()),
                "iri_max": float(x.max()), "slope_per_iri": line["slope"], "slope_ci95_low": line["ci95_low"],
                "slope_ci95_high": line["ci95_high"], "intercept": line["intercept"], "quad_a": quad["a"],
                "quad_b": quad["b"], "quad_c": quad["c"], "quad_c_ci95_low": quad["c_ci95_low"],
                "quad_c_ci95_high": quad["c_ci95_high"], "quadratic_needed": quad["needed"],
                "flat_value": flat_value, "flat_crr_tyre_loss": den, "slope_percent_of_flat": pct(line["slope"]),
                "slope_percent_ci95_low": pct(line["ci95_low"]), "slope_percent_ci95_high": pct(line["ci95_high"]),
                "n_excluded_contact_loss": len(at) - len(kept),
            })
    return out


def seed_slope_rows(rows: list[dict], keys: list[str]) -> dict[tuple, dict]:
    """The slope seed by seed, per speed and metric: each seed's own least-squares line over its
    non-lifting points, in % of the flat-road CRR (trend_rows' denominator), and the Student-t 95 %
    interval of those slopes over the seeds (n_seeds - 1 dof). trend_rows pools every point as if
    independent, but one seed's classes are one random road at several amplitudes (the same
    phases), so its points share a shape; the seeds are the independent samples, and this is the
    interval a trend has to survive. Seeds with fewer than three IRIs are left out. Keyed by
    trend_rows' (speed_kmh, metric)."""
    pooled = {(t["speed_kmh"], t["metric"]): t for t in trend_rows(rows, keys)}
    ok = [r for r in rows if r.get("status") == "ok" and not lifts_off(r) and r.get(IRI_KEY) is not None
          and math.isfinite(float(r[IRI_KEY]))]
    out = {}
    for (sp, m), t in pooled.items():
        den = t["flat_crr_tyre_loss"]
        slopes = []
        for seed in sorted({r.get(SEED_KEY) for r in ok}, key=str):
            pts = [(float(r[IRI_KEY]), float(r[m])) for r in ok if r.get(SEED_KEY) == seed
                   and (SPEED_KEY not in keys or float(r[SPEED_KEY]) == sp)
                   and r.get(m) is not None and math.isfinite(float(r[m]))]
            if len({x for x, _ in pts}) >= 3:
                slopes.append(100.0 * ols(*np.array(pts).T)["slope"] / den)
        ti = t_interval(slopes)
        out[(sp, m)] = {"speed_kmh": sp, "metric": m, "n_seeds": ti["n"], "slopes_percent": slopes,
                        "mean_percent": ti["mean"], "ci95_low_percent": ti["ci95_low"],
                        "ci95_high_percent": ti["ci95_high"]}
    return out


def seed_slope_text(d: dict) -> str:
    """'seed by seed +x % [lo, hi] (verdict at 95 %; n seeds)' for one row of seed_slope_rows."""
    if d["n_seeds"] < 2:
        return "seed by seed: fewer than two seeds with three IRIs"
    lo, hi = d["ci95_low_percent"], d["ci95_high_percent"]
    verdict = "rises" if lo > 0 else "falls" if hi < 0 else "no trend"
    return (f"seed by seed {d['mean_percent']:+.3g} % [{lo:+.3g}, {hi:+.3g}] "
            f"({verdict} at 95 %; {d['n_seeds']} seeds)")


def flat_mean(rows: list[dict], metric: str) -> float:
    """The metric's mean over the smooth-runway points (the flat-road end), NaN without one."""
    v = [float(r[metric]) for r in rows if r.get(SURFACE_KEY) == FLAT_SURFACE and r.get(metric) is not None
         and math.isfinite(float(r[metric]))]
    return float(np.mean(v)) if v else math.nan


def _fmt(v) -> str:
    if isinstance(v, float):
        return "" if not math.isfinite(v) else f"{v:.8g}"
    return str(v)


def write_iri_trend_csv(root: Path, keys: list[str], rows: list[dict]) -> Path | None:
    """RUN_SWEEP/iri_trend.csv, when the sweep's points carry an IRI that varies (a roughness
    sweep); None otherwise (nothing written)."""
    tr = trend_rows(rows, keys)
    if not any(t["iri_max"] > t["iri_min"] for t in tr):
        return None
    lines = [",".join(COLUMNS)] + [",".join(_fmt(t[c]) for c in COLUMNS) for t in tr]
    return write_text(Path(root) / "iri_trend.csv", "\n".join(lines) + "\n")


def trend_verdict(t: dict) -> str:
    """'rises', 'falls' or 'no trend': where the slope's 95 % interval lies, for one row of trend_rows."""
    return "rises" if t["slope_ci95_low"] > 0 else "falls" if t["slope_ci95_high"] < 0 else "no trend"


def trend_text(t: dict) -> str:
    """'+x % of the flat-road CRR per m/km IRI [lo, hi]' for one row of trend_rows."""
    if not math.isfinite(t["slope_percent_of_flat"]):
        return "no slope (fewer than two IRIs)"
    if not math.isfinite(t["slope_percent_ci95_low"]):
        return f"{t['slope_percent_of_flat']:+.3g} % of the flat-road CRR per m/km IRI (no interval: two points)"
    lo, hi = sorted((t["slope_percent_ci95_low"], t["slope_percent_ci95_high"]))
    verdict = f"{trend_verdict(t)} with IRI at 95 %"
    return (f"{t['slope_percent_of_flat']:+.3g} % of the flat-road CRR per m/km IRI "
            f"[{lo:+.3g}, {hi:+.3g}] ({verdict}; {t['n_points']} points)")
