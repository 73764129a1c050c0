"""Issue: numbers an engineer can defend, checked on a real (tiny) run against its own
histories: the static road load equals the wheel load, every CRR divides by the mean road
normal force of its own window, the RR integrals are the per-step ones, the loss split adds up
to the rig's work, and the stationarity keys are the per-revolution statistics of Fx."""

import json

import h5py
import numpy as np
import pytest

from tirerr_cli.post import metrics
from tirerr_cli.post.report import loss_components

pytestmark = pytest.mark.slow


def test_static_road_load_is_the_wheel_load(tiny_chain):
    cfg, run = tiny_chain
    with h5py.File(run / "sim.h5", "r") as f:
        c = dict(f["checks"].attrs)
    W = cfg.vehicle.wheel_load_n
    assert c["wheel_load_n"] == W
    assert abs(c["static_road_load_n"] / W - 1) < 0.01
    # auto chassis mass: chassis + rim + tyre weigh the wheel load
    g = cfg.vehicle.gravity_m_s2
    assert (c["chassis_mass_kg"] + c["unsprung_mass_kg"]) * g == pytest.approx(W, rel=1e-12)
    assert c["tyre_mass_kg"] > 1.0 and c["chassis_extra_force_n"] == 0.0


def test_crr_divides_by_the_mean_road_force_of_its_window(tiny_chain, tiny_results):
    _cfg, run = tiny_chain
    res, h, x, (lo, hi) = tiny_results
    sel = (x >= lo) & (x <= hi)
    # independent: the plain sample mean (uniform travel steps) within a sample's weight
    assert res["fz_n"] == pytest.approx(h["contact_force_n"][sel].mean(), rel=2e-3)
    assert res["crr_effective"] == pytest.approx(res["rr_effective_n"] / res["fz_n"], rel=1e-12)
    assert res["crr_signed"] == pytest.approx(res["rr_signed_mean_n"] / res["fz_n"], rel=1e-12)
    assert res["crr_tyre_loss"] == pytest.approx(res["loss_per_m_j"]["tyre_total"] / res["fz_n"], rel=1e-12)
    assert res["rr_integrals"] == "per_step"
    # RR_e from the per-step integral: its own differences over each revolution
    e = h["rr_abs_work_j"]
    per = [(np.interp(b, x, e) - np.interp(a, x, e)) / (b - a) for a, b in res["revolution_bounds_m"]]
    np.testing.assert_allclose(res["rr_per_revolution_n"], per, rtol=1e-12)
    page = (run / "report" / "index.html").read_text()
    assert f"{res['fz_n']:.1f}" in page and f"{res['fz_static_n']:.1f}" in page


def test_loss_split_adds_up_to_the_rig_work(tiny_chain):
    _cfg, run = tiny_chain
    res = json.loads((run / "results.json").read_text())
    loss = res["loss_per_m_j"]
    parts = loss_components(loss)
    tyre = (sum(loss["prony"].values()) + sum(loss["rayleigh"].values())
            + sum(loss["bulk_viscosity"].values()) + loss["rayleigh_mass"] + loss["friction"]
            + loss["contact_damping"])
    assert loss["tyre_total"] == pytest.approx(tyre, rel=1e-12)
    # by component: the Prony losses of the components add up to the model's viscous total
    ep = res["energy_per_m_j"]
    assert sum(loss["prony"].values()) == pytest.approx(ep["viscous_j"], rel=1e-9)
    assert set(loss["prony"]) >= {"tread", "sidewall"}
    assert all(v >= 0 for v in loss["prony"].values())
    # rig work = tyre losses + damper + stored change - work of gravity and pressure, within the
    # run's own energy-audit mismatch
    total = sum(parts.values())
    assert total == pytest.approx(ep["balance_rhs"], rel=1e-9)
    assert abs(total - res["rr_signed_mean_n"]) <= abs(res["energy_audit_relative_error"] * res["rr_signed_mean_n"]) + 1e-9
    assert "hourglass" in loss["stored_change_by_kind"]
    assert (run / "report" / "post_loss_split.png").is_file()


def test_stationarity_keys_are_per_revolution_statistics(tiny_chain, tiny_results):
    _cfg, run = tiny_chain
    res, h, x, _ = tiny_results
    st = res["stationarity"]
    b = res["revolution_bounds_m"]
    ref = metrics.stationarity(x, h["spindle_fx_n"], b)
    for k, v in ref.items():
        assert st[k] == pytest.approx(v, rel=1e-12), k
    a0, a1 = b[0]
    sel = (x >= a0) & (x < a1)
    assert st["fx_std_per_revolution_n"][0] == pytest.approx(h["spindle_fx_n"][sel].std())
    assert "stationarity" in (run / "report" / "index.html").read_text()
