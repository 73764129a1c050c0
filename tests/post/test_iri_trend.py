"""iri_trend.csv (post/iri_trend.py) against independent calculations: scipy's linregress for
the line and its slope's standard error, numpy's polyfit covariance for the quadratic term."""

import csv

import numpy as np
import pytest
from scipy import stats

from tirerr_cli.post import iri_trend

KEYS = ["road.seed", "vehicle.speed_kmh", "road.surface"]


def _rows(rng, speed, quad=0.0):
    rows = []
    for s, iri0 in (("smooth_runway", 0.2), ("iso8608_A", 1.5), ("iso8608_B", 3.0), ("iso8608_C", 6.0),
                    ("iso8608_D", 12.0)):
        for seed in range(1, 6):
            iri = iri0 * (1 + 0.1 * rng.standard_normal())
            rows.append({"road.seed": seed, "vehicle.speed_kmh": speed, "road.surface": s, "status": "ok",
                         "iri_m_per_km": iri, "contact_loss_fraction": 0.0,
                         "crr_tyre_loss": 0.004 + 2e-5 * iri + 1e-6 * rng.standard_normal(),
                         "crr_damper": quad * iri ** 2 + 1e-6 * rng.standard_normal(),
                         "crr_signed": 0.004 + 3e-4 * iri + 1e-4 * rng.standard_normal(),
                         "crr_effective": 0.004 + 8e-3 * iri + 1e-3 * rng.standard_normal()})
    return rows


def test_line_and_interval_match_scipy():
    rng = np.random.default_rng(5)
    rows = _rows(rng, 60, quad=2e-5)
    tr = {t["metric"]: t for t in iri_trend.trend_rows(rows, KEYS)}
    x = np.array([r["iri_m_per_km"] for r in rows])
    for m in iri_trend.METRICS:
        y = np.array([r[m] for r in rows])
        lr = stats.linregress(x, y)
        half = stats.t.ppf(0.975, len(x) - 2) * lr.stderr
        t = tr[m]
        assert t["n_points"] == 25
        assert t["slope_per_iri"] == pytest.approx(lr.slope, rel=1e-9)
        assert t["intercept"] == pytest.approx(lr.intercept, rel=1e-9, abs=1e-15)
        assert t["slope_ci95_low"] == pytest.approx(lr.slope - half, rel=1e-9, abs=1e-15)
        assert t["slope_ci95_high"] == pytest.approx(lr.slope + half, rel=1e-9, abs=1e-15)
        coef, cov = np.polyfit(x, y, 2, cov="unscaled")
        resid = y - np.polyval(coef, x)
        s2 = np.sum(resid ** 2) / (len(x) - 3)
        hq = stats.t.ppf(0.975, len(x) - 3) * np.sqrt(s2 * cov[0, 0])
        assert t["quad_c"] == pytest.approx(coef[0], rel=1e-6, abs=1e-14)
        assert t["quad_c_ci95_high"] - t["quad_c"] == pytest.approx(hq, rel=1e-6)
        flat = np.mean([r[m] for r in rows if r["road.surface"] == "smooth_runway"])
        assert t["flat_value"] == pytest.approx(flat, rel=1e-12, abs=1e-15)
        # every metric's slope is said against the tyre's own flat-road CRR
        flat_crr = np.mean([r["crr_tyre_loss"] for r in rows if r["road.surface"] == "smooth_runway"])
        assert t["slope_percent_of_flat"] == pytest.approx(100 * lr.slope / flat_crr, rel=1e-9)
    # the damper made quadratic in IRI needs its quadratic term; the tyre's linear one does not
    assert tr["crr_damper"]["quadratic_needed"] == "yes"
    assert tr["crr_tyre_loss"]["quadratic_needed"] == "no"
    assert "rises with IRI at 95 %" in iri_trend.trend_text(tr["crr_tyre_loss"])


def test_lifted_points_are_left_out_and_counted(tmp_path):
    rng = np.random.default_rng(1)
    rows = _rows(rng, 90) + _rows(rng, 60)
    rows[3]["contact_loss_fraction"] = 0.05
    rows[4]["status"] = "failed: x"
    path = iri_trend.write_iri_trend_csv(tmp_path, KEYS, rows)
    got = list(csv.DictReader(open(path)))
    assert [c for c in got[0]] == list(iri_trend.COLUMNS)
    at90 = [g for g in got if float(g["speed_kmh"]) == 90 and g["metric"] == "crr_signed"][0]
    assert at90["n_points"] == "23" and at90["n_excluded_contact_loss"] == "1"
    assert {float(g["speed_kmh"]) for g in got} == {60.0, 90.0}


def test_no_file_without_an_iri_that_varies(tmp_path):
    rows = [{"vehicle.speed_kmh": 30, "status": "ok", "iri_m_per_km": 0.2, "crr_signed": 0.004}]
    assert iri_trend.write_iri_trend_csv(tmp_path, ["vehicle.speed_kmh"], rows) is None
    assert not (tmp_path / "iri_trend.csv").exists()


def test_seed_slopes_are_each_seeds_own_line_and_their_interval():
    """seed_slope_rows: each seed's slope is its own least-squares line (scipy's linregress on that
    seed's points alone), in % of the flat-road CRR that trend_rows uses; the interval is the
    Student-t one over the seeds (n - 1 dof, computed here with scipy); a lifted point and a seed
    with fewer than three IRIs (seed 6: the smooth runway only) are left out."""
    rng = np.random.default_rng(11)
    rows = _rows(rng, 60)
    rows.append({**rows[0], "road.seed": 6})
    rows.append({**rows[-2], "road.surface": "iso8608_E", "iri_m_per_km": 40.0, "contact_loss_fraction": 0.2,
                 "crr_tyre_loss": 1.0})
    flat = {t["metric"]: t for t in iri_trend.trend_rows(rows, KEYS)}["crr_tyre_loss"]["flat_crr_tyre_loss"]
    seeds = {m: d for (_, m), d in iri_trend.seed_slope_rows(rows, KEYS).items()}
    for m in iri_trend.METRICS:
        want = []
        for seed in range(1, 6):
            pts = [(r["iri_m_per_km"], r[m]) for r in rows if r["road.seed"] == seed and r["contact_loss_fraction"] < 0.01]
            want.append(100 * stats.linregress(*np.array(pts).T).slope / flat)
        d = seeds[m]
        assert d["n_seeds"] == 5
        assert d["slopes_percent"] == pytest.approx(want, rel=1e-9)
        half = stats.t.ppf(0.975, 4) * np.std(want, ddof=1) / np.sqrt(5)
        assert d["ci95_low_percent"] == pytest.approx(np.mean(want) - half, rel=1e-9)
        assert d["ci95_high_percent"] == pytest.approx(np.mean(want) + half, rel=1e-9)
        verdict = "rises" if d["ci95_low_percent"] > 0 else "falls" if d["ci95_high_percent"] < 0 else "no trend"
        assert f"({verdict} at 95 %; 5 seeds)" in iri_trend.seed_slope_text(d)
    # the line the rows are built on: every seed sees crr_signed rise (3e-4 per m/km, noise 1e-4)
    assert "rises at 95 %" in iri_trend.seed_slope_text(seeds["crr_signed"])
    one = iri_trend.seed_slope_rows([r for r in rows if r["road.seed"] == 1], KEYS)
    assert all(d["n_seeds"] == 1 and "fewer than two seeds" in iri_trend.seed_slope_text(d) for d in one.values())
