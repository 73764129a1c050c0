"""Ensembles over road seeds (PHYSICS §5.3): one random road is one realisation, so a sweep
whose grid varies `road.seed` groups the points that differ only in the seed and reports the
mean with its Student-t 95 % interval, mean ± t(0.975, n-1) s / sqrt(n), and a trend with
speed only where the intervals support it.

Plain functions on the sweep's rows (dicts of grid keys and result keys).
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from ..artefacts import write_text

SEED_KEY = "road.seed"
SPEED_KEY = "vehicle.speed_kmh"
# CONTRACT: ensemble.csv columns; crr_tyre_loss is added after them (beyond the contract)
ENSEMBLE_METRICS = ("crr_effective", "crr_signed", "rr_effective_n", "rr_signed_mean_n")
EXTRA_METRICS = ("crr_tyre_loss", "crr_damper", "iri_m_per_km", "contact_loss_fraction", "damper_linear_ratio")
STATS = ("mean", "std", "ci95_low", "ci95_high")


def t_interval(values) -> dict:
    """Mean, sample standard deviation and the Student-t 95 % interval of the mean. With one
    value there is no spread and no interval: std and the bounds are NaN."""
    from scipy import stats

    a = np.asarray([v for v in values if v is not None], float)
    a = a[np.isfinite(a)]
    n = int(a.size)
    if n == 0:
        return {"n": 0, "mean": math.nan, "std": math.nan, "ci95_low": math.nan, "ci95_high": math.nan}
    mean = float(a.mean())
    if n < 2:
        return {"n": 1, "mean": mean, "std": math.nan, "ci95_low": math.nan, "ci95_high": math.nan}
    sd = float(a.std(ddof=1))
    half = float(stats.t.ppf(0.975, n - 1) * sd / math.sqrt(n))
    return {"n": n, "mean": mean, "std": sd, "ci95_low": mean - half, "ci95_high": mean + half}


def group_by_condition(rows: list[dict], keys: list[str]) -> tuple[list[str], dict[tuple, list[dict]]]:
    """{values of the grid keys other than the seed: the finished rows of that condition}."""
    gkeys = [k for k in keys if k != SEED_KEY]
    groups: dict[tuple, list[dict]] = {}
    for r in rows:
        if r.get("status") == "ok":
            groups.setdefault(tuple(r.get(k) for k in gkeys), []).append(r)
    return gkeys, groups


def ensemble_rows(rows: list[dict], keys: list[str]) -> tuple[list[str], list[dict]]:
    gkeys, groups = group_by_condition(rows, keys)
    out = []
    for cond, rs in groups.items():
        e = dict(zip(gkeys, cond))
        e["n_seeds"] = len(rs)
        for m in ENSEMBLE_METRICS + EXTRA_METRICS:
            ti = t_interval([r.get(m) for r in rs])
            for s in STATS:
                e[f"{m}_{s}"] = ti[s]
        out.append(e)
    return gkeys, out


def _fmt(v) -> str:
    if v is None:
        return ""
    if isinstance(v, float):
        return "" if not math.isfinite(v) else f"{v:.6g}"
    return str(v)


def write_ensemble_csv(root: Path, keys: list[str], rows: list[dict]) -> Path:
    """RUN_SWEEP/ensemble.csv (CONTRACT): the grid keys except road.seed, n_seeds, then
    <metric>_mean, _std, _ci95_low, _ci95_high; empty where no interval exists (one seed)."""
    gkeys, ens = ensemble_rows(rows, keys)
    cols = gkeys + ["n_seeds"] + [f"{m}_{s}" for m in ENSEMBLE_METRICS + EXTRA_METRICS for s in STATS]
    lines = [",".join(cols)] + [",".join(_fmt(e.get(c)) for c in cols) for e in ens]
    return write_text(Path(root) / "ensemble.csv", "\n".join(lines) + "\n")


def speed_trend(rows: list[dict], keys: list[str], metric: str) -> dict[tuple, dict]:
    """Does `metric` rise or fall with speed, at 95 % confidence, per condition (grid keys other
    than speed and seed)?

    One spatial road serves every speed, so the points of one seed are paired across speeds:
    each seed gives its own least-squares slope d(metric)/d(speed), and the verdict comes from
    the Student-t 95 % interval of those slopes (n_seeds - 1 degrees of freedom). Needs two
    speeds and two seeds with all of them."""
    ckeys = [k for k in keys if k not in (SPEED_KEY, SEED_KEY)]
    by: dict[tuple, dict] = {}
    for r in rows:
        if r.get("status") != "ok" or r.get(metric) is None or r.get(SPEED_KEY) is None:
            continue
        c = tuple(r.get(k) for k in ckeys)
        by.setdefault(c, {}).setdefault(r.get(SEED_KEY), {})[float(r[SPEED_KEY])] = float(r[metric])
    out = {}
    for c, seeds in by.items():
        speeds = sorted({s for d in seeds.values() for s in d})
        full = [d for d in seeds.values() if len(d) == len(speeds)]
        res = {"speeds_kmh": speeds, "n_seeds": len(full)}
        if len(speeds) < 2:
            res.update(verdict="one speed only: no trend", slope=t_interval([]))
        else:
            v = np.array(speeds)
            slopes = [float(np.polyfit(v, [d[s] for s in speeds], 1)[0]) for d in full]
            ti = t_interval(slopes)
            res["slope"] = ti
            if ti["n"] < 2:
                res["verdict"] = "one seed: no interval, no trend can be stated"
            elif ti["ci95_low"] > 0:
                res["verdict"] = "rises with speed (95 % confidence)"
            elif ti["ci95_high"] < 0:
                res["verdict"] = "falls with speed (95 % confidence)"
            else:
                res["verdict"] = "no trend with speed at 95 % confidence (the interval of the slope contains 0)"
        out[c] = res
    return out


def slope_text(slope: dict) -> str:
    """A speed_trend slope as the reports print it: ' (slope ...e-3 per km/h, 95 % CI [...]e-3,
    n seeds)', or '' with fewer than two seeds (no interval)."""
    if slope.get("n", 0) < 2:
        return ""
    return (f" (slope {slope['mean'] * 1e3:.3g}e-3 per km/h, 95 % CI [{slope['ci95_low'] * 1e3:.3g}, "
            f"{slope['ci95_high'] * 1e3:.3g}]e-3, {slope['n']} seeds)")


def welch_difference(a_values, b_values) -> dict:
    """Mean difference b - a of two independent samples with its Welch 95 % interval:
    half-width t(0.975, ν) sqrt(s_a²/n_a + s_b²/n_b), ν by Welch-Satterthwaite (the two
    conditions may spread differently). NaN bounds when either sample has fewer than 2 values."""
    from scipy import stats

    a = np.asarray([v for v in a_values if v is not None], float)
    b = np.asarray([v for v in b_values if v is not None], float)
    a, b = a[np.isfinite(a)], b[np.isfinite(b)]
    out = {"n_a": int(a.size), "n_b": int(b.size), "diff": math.nan, "ci95_low": math.nan,
           "ci95_high": math.nan, "dof": math.nan}
    if a.size == 0 or b.size == 0:
        return out
    out["diff"] = float(b.mean() - a.mean())
    if a.size < 2 or b.size < 2:
        return out
    va, vb = a.var(ddof=1) / a.size, b.var(ddof=1) / b.size
    se2 = va + vb
    if se2 == 0.0:
        out.update(ci95_low=out["diff"], ci95_high=out["diff"], dof=float(a.size + b.size - 2))
        return out
    dof = se2 ** 2 / (va ** 2 / (a.size - 1) + vb ** 2 / (b.size - 1))
    half = float(stats.t.ppf(0.975, dof) * math.sqrt(se2))
    out.update(ci95_low=out["diff"] - half, ci95_high=out["diff"] + half, dof=float(dof))
    return out


def two_level_differences(rows: list[dict], keys: list[str], metric: str) -> list[dict]:
    """For every grid key other than the seed that takes exactly two values: the difference of
    `metric` between them (second value minus first, in the rows' order: a sweep's grid order)
    per condition of the other keys, over the seeds, with its Welch 95 % interval, which treats
    the two levels' seeds as independent samples (the two runways of one seed share its random
    phases; no paired test is made here), and a verdict that states a difference only where the
    interval excludes 0. Speed is not one of these keys: one road serves every speed of a seed,
    so its seeds are paired and speed_trend tests it on the per-seed slopes."""
    out = []
    for key in keys:
        if key in (SEED_KEY, SPEED_KEY):
            continue
        levels = list(dict.fromkeys(r.get(key) for r in rows if r.get("status") == "ok"))
        if len(levels) != 2:
            continue
        others = [k for k in keys if k not in (key, SEED_KEY)]
        by: dict[tuple, dict] = {}
        for r in rows:
            if r.get("status") == "ok" and r.get(metric) is not None:
                c = tuple(r.get(k) for k in others)
                by.setdefault(c, {}).setdefault(r.get(key), []).append(float(r[metric]))
        for c, lv in by.items():
            d = welch_difference(lv.get(levels[0], []), lv.get(levels[1], []))
            if not np.isfinite(d["ci95_low"]):
                verdict = "fewer than two seeds at a level: no interval, no difference can be stated"
            elif d["ci95_low"] > 0 or d["ci95_high"] < 0:
                verdict = f"{levels[1]} {'higher' if d['diff'] > 0 else 'lower'} than {levels[0]} (95 % confidence)"
            else:
                verdict = "no difference at 95 % confidence (the interval contains 0)"
            out.append({"key": key, "levels": levels, "condition": dict(zip(others, c)),
                        "metric": metric, **d, "verdict": verdict})
    return out
