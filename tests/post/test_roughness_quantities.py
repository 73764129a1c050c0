"""The roughness quantities of results.json (issue 34; CONTRACT "New names"): the road's IRI
over the calculation window, the damper's CRR, the share of the window without road contact
and the FE damper against the linear quarter car, each checked against the run's own
artefacts or an independent calculation."""

import h5py
import numpy as np
import pytest

from tirerr_cli.post import quarter_car
from tirerr_cli.post.stage import contact_loss_fraction


def test_contact_loss_fraction_counts_the_window_samples_without_road_force():
    x = np.linspace(0.0, 10.0, 101)
    f = np.full(101, 2900.0)
    f[[10, 55, 56, 57, 90]] = 0.0     # lift-offs: one before the window, three in it, one after
    assert contact_loss_fraction(x, f, 5.0, 8.0) == pytest.approx(3 / 31)
    assert contact_loss_fraction(x, np.full(101, 1e-3), 5.0, 8.0) == 0.0
    assert np.isnan(contact_loss_fraction(x, f, 20.0, 30.0))




@pytest.mark.slow
def test_tiny_run_carries_the_roughness_quantities(tiny_chain, tiny_results):
    cfg, run = tiny_chain
    res, h, x, (lo, hi) = tiny_results
    with h5py.File(run / "road.h5", "r") as f:
        iri = float(f.attrs["iri_m_per_km"])
        xr, zr = f["profile/x_m"][()], f["profile/z_m"][()]
    with h5py.File(run / "sim.h5", "r") as f:
        c = dict(f["checks"].attrs)
    assert res["iri_m_per_km"] == iri > 0
    assert res["crr_damper"] == pytest.approx(res["loss_per_m_j"]["suspension_damper"] / res["fz_n"], rel=1e-12)
    assert res["crr_damper"] > 0
    assert 0.0 <= res["contact_loss_fraction"] <= 1.0
    # the linear quarter car recomputed here from the run's masses, suspension and secant stiffness
    v = cfg.vehicle
    want = quarter_car.damper_dissipation_per_m(
        xr, zr, v.speed_kmh / 3.6, c["chassis_mass_kg"], c["unsprung_mass_kg"], v.suspension.stiffness_n_per_m,
        v.suspension.damping_ns_per_m, c["vertical_stiffness_n_per_m"], lo, hi)
    assert res["damper_linear_per_m_j"] == pytest.approx(want, rel=1e-12)
    assert res["damper_linear_tyre_stiffness_source"].startswith("secant")
    assert res["damper_linear_ratio"] == pytest.approx(res["loss_per_m_j"]["suspension_damper"] / want, rel=1e-12)
    # the same tyre, the same road: the FE damper and the linear model's agree in order of magnitude
    assert 0.2 < res["damper_linear_ratio"] < 5


@pytest.mark.slow
def test_contact_loss_on_a_road_that_throws_the_tyre(tiny_chain, tmp_path):
    """ISO 8608 class G at 90 km/h throws the tiny tyre off the road (about a quarter of the
    window); the share is checked against the history's other channel, the road's normal force
    (zero exactly when no node touches)."""
    from tirerr_cli.config import load_config
    from tirerr_cli.post.stage import read_history
    from tirerr_cli.stages import BY_NAME, execute

    _, src = tiny_chain
    cfg = load_config(_tiny(), [
        "road.surface=iso8608_G", "vehicle.speed_kmh=90", "road.calc_revolutions=0.5"])
    for n in ("materials.h5", "mesh.h5"):
        (tmp_path / n).write_bytes((src / n).read_bytes())
    for st in ("gen-road", "simulate", "postprocess"):
        execute(BY_NAME[st], cfg, tmp_path, force=True)
    import json

    res = json.loads((tmp_path / "results.json").read_text())
    h = read_history(tmp_path / "sim.h5")
    lo, hi = res["revolution_bounds_m"][0][0], res["revolution_bounds_m"][-1][1]
    sel = (h["x_m"] >= lo) & (h["x_m"] <= hi)
    free = h["contact_force_n"][sel] <= 0.0
    assert res["contact_loss_fraction"] > 0.01
    assert res["contact_loss_fraction"] == pytest.approx(float(np.mean(free)), abs=1e-12)
    # the other channel agrees: no node of the tyre touches the road while it carries nothing
    assert np.all(h["contact_nodes"][sel][free] == 0)


def _tiny():
    from pathlib import Path

    return Path(__file__).resolve().parents[2] / "configs" / "tiny.yaml"


def test_sweep_report_draws_the_roughness_section(tmp_path):
    """The sweep report of a roughness sweep (rows as iri_trend's test makes them): the figure,
    the words per metric, the lifted point listed and the damper table."""
    from tirerr_cli.post.sweep_report import build_sweep_report

    keys = ["road.seed", "vehicle.speed_kmh", "road.surface"]
    rng = np.random.default_rng(2)
    rows = []
    for sp in (60, 90):
        for s, iri0 in (("smooth_runway", 0.2), ("iso8608_A", 1.5), ("iso8608_C", 6.0), ("iso8608_E", 24.0)):
            for seed in (1, 2, 3):
                iri = iri0 * (1 + 0.1 * rng.standard_normal())
                rows.append({"road.seed": seed, "vehicle.speed_kmh": sp, "road.surface": s, "status": "ok",
                             "iri_m_per_km": iri, "contact_loss_fraction": 0.0, "damper_linear_ratio": 0.9,
                             "crr_tyre_loss": 0.004 + 2e-5 * iri, "crr_damper": 1e-5 * iri ** 2,
                             "crr_signed": 0.004 + 3e-4 * iri + 1e-5 * rng.standard_normal(),
                             "crr_effective": 0.004 + 8e-3 * iri, "rr_effective_n": 10.0})
    rows[-1]["contact_loss_fraction"] = 0.2
    page = build_sweep_report(tmp_path, keys, rows).read_text()
    assert (tmp_path / "report" / "sweep_crr_iri.png").is_file()
    assert "Rolling resistance against roughness" in page
    assert "% of the flat-road CRR per m/km IRI" in page
    assert "NCHRP Report 720" in page and "Louhghalam" in page
    assert "left the road for more than 1%" in page
    assert "FE against a linear quarter car" in page


@pytest.mark.slow
def test_batch_means_over_the_revolutions(tiny_chain, tiny_results):
    """Each revolution's CRRs, recomputed from the history, and their mean with its Student-t
    interval (scipy's t directly); the revolutions' mean Fz-weighted back gives the window's."""
    from scipy import stats

    res, h, x, _ = tiny_results
    bounds = res["revolution_bounds_m"]
    pr, bm = res["per_revolution"], res["batch_means"]
    assert len(pr["crr_signed"]) == len(bounds)
    for i, (lo, hi) in enumerate(bounds):
        sel = (x >= lo) & (x <= hi)
        fz = h["contact_force_n"][sel].mean()
        assert pr["crr_signed"][i] == pytest.approx(res["rr_signed_per_revolution_n"][i] / fz, rel=5e-3)
        e = np.interp([lo, hi], x, h["energy"]["suspension_j"])
        assert pr["crr_damper"][i] == pytest.approx((e[1] - e[0]) / (hi - lo) / fz, rel=5e-3)
    v = np.array(pr["crr_tyre_loss"])
    assert bm["crr_tyre_loss"]["mean"] == pytest.approx(v.mean(), rel=1e-12)
    if v.size > 1:
        half = stats.t.ppf(0.975, v.size - 1) * v.std(ddof=1) / np.sqrt(v.size)
        assert bm["crr_tyre_loss"]["ci95_high"] - bm["crr_tyre_loss"]["mean"] == pytest.approx(half, rel=1e-9)
