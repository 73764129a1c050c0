"""Every value the config schema accepts either runs to the end or is refused up front (exit 2).

The walk: each numeric key of `road` at the ends of its range and at the values that make
sections vanish (zero lengths, fractions, one-sample roads), for each road profile, and the
speed range. A value is "refused up front" when load_config raises ConfigError; otherwise
gen-road must write its road, and postprocess must work on a history of the length the
simulate stage rolls (a synthetic steady roll, so the walk needs no simulation). The end-to-end
case (zero lengths, one revolution, the shortest load step) is behind the slow marker.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from tirerr_cli.config import ConfigError, load_config

ROOT = Path(__file__).resolve().parents[2]
QUICK = ROOT / "configs" / "quickstart.yaml"

# (key, values): each range end and the values where a section vanishes or a count rounds to 0
ROAD_WALK = [
    ("road.spacing_mm", [1e-3, 1.0, 12.5, 100.0, 1000.0]),
    ("road.flat_length_m", [0.0, 1e-6, 0.5]),
    ("road.transition_length_m", [0.0, 1e-6, 0.5]),
    ("road.flat_time_s", [1e-9, 100.0]),
    ("road.transition_revolutions", [1e-9, 100.0]),
    ("road.fade_in_fraction", [1e-9, 1.0]),
    ("road.calc_revolutions", [1e-3, 0.25, 0.3, 0.5, 0.999, 1, 1.5, 2, 100]),
    ("road.run_out_m", [0.0, 100.0]),
    ("road.seed", [0, 2**31]),
    ("road.cleat.width_mm", [1e-3, 2.0, 1000.0]),
    ("road.cleat.height_mm", [1e-3, 200.0]),
    ("vehicle.speed_kmh", [0.1, 1.0, 300.0]),
]
PROFILES = ["psd", "cleat", "flat"]
WALK = [(p, k, v) for p in PROFILES for k, vals in ROAD_WALK for v in vals]


def _synthetic_history(cfg, attrs: dict) -> dict:
    """A steady roll over the distance the simulate stage rolls, sampled every
    history_interval_s, with the per-step integrals of a constant-plus-ripple Fx."""
    v = cfg.vehicle.speed_kmh / 3.6
    total = float(attrs["total_length_m"])
    dist = max(total - float(attrs.get("run_out_m", 0.0)),
               float(attrs["calc_start_m"]) + float(attrs.get("calc_length_m", 0.0)))
    n = max(2, int(math.ceil(dist / (v * cfg.simulation.history_interval_s))) + 1)
    x = np.linspace(0.0, dist, n)
    r_roll = 0.98 * float(attrs.get("outer_diameter_m", 0.74)) / 2
    fx = 40.0 + 15.0 * np.sin(2 * np.pi * x / 0.3)
    dx = np.diff(x, prepend=x[0])
    energy = {k: np.cumsum(np.full(n, 1e-3)) for k in (
        "kinetic_j", "internal_j", "viscous_j", "damping_j", "friction_j", "artificial_j",
        "suspension_j", "contact_damping_j", "gravity_work_j", "pressure_work_j")}
    return {
        "x_m": x, "time_s": x / v, "spindle_fx_n": fx, "rim_angle_rad": x / r_roll,
        "rim_omega_rad_s": np.full(n, v / r_roll), "contact_force_n": np.full(n, 3000.0),
        "spindle_fz_n": np.full(n, 2740.0), "rr_abs_work_j": np.cumsum(np.abs(fx) * dx),
        "rr_signed_work_j": np.cumsum(fx * dx), "energy": energy, "energy_by_component": {},
        "checks": {"static_road_load_n": 3000.0, "chassis_weight_n": 2740.0}, "attrs": {},
    }


@pytest.mark.parametrize("profile,key,value", WALK, ids=[f"{p}-{k}={v}" for p, k, v in WALK])
def test_an_accepted_value_runs_through_road_and_postprocess(profile, key, value, tmp_path):
    import h5py

    from tirerr_cli.post.stage import compute, read_road_attrs
    from tirerr_cli.road.stage import build_road, write_road

    sets = [f"road.profile={profile}", f"{key}={value}"]
    if key == "road.spacing_mm" and value > 100:  # keep the band below Nyquist, else that refusal hides the walk
        sets.append("road.band_cycles_per_m=[0.05, 0.4]")
    try:
        cfg = load_config(QUICK, sets)
        road = build_road(cfg)
    except ConfigError:
        return  # refused up front, with its one line: fine
    with h5py.File(tmp_path / "road.h5", "w") as f:
        write_road(f, cfg, road)
    attrs = read_road_attrs(tmp_path / "road.h5")
    assert road.profile.x_m.size >= 2 and np.all(np.isfinite(road.profile.z_m))
    try:
        res, _spec = compute(cfg, _synthetic_history(cfg, attrs), attrs)
    except ConfigError:
        return
    assert len(res["rr_per_revolution_n"]) == max(1, int(cfg.road.calc_revolutions))
    assert np.isfinite(res["crr_effective"])


def test_the_known_bad_values_are_refused_with_their_key():
    for sets, key in ((["road.calc_revolutions=2.5"], "calc_revolutions"),
                      (["vehicle.speed_kmh=0.5"], "speed_kmh"),
                      (["road.profile=cleat", "road.spacing_mm=20"], "cleat.width_mm"),
                      (["simulation.history_interval_s=0.01"], "history_interval_s"),
                      (["simulation.target_dt_s=1.0"], "target_dt_s"),
                      (["simulation.settle_time_s=0"], "settle_time_s"),
                      (["vehicle.rig=fixed_axle", "road.flat_length_m=0"], "fixed_axle")):
        with pytest.raises(ConfigError, match=key):
            load_config(QUICK, sets)


@pytest.mark.slow
def test_zero_lengths_one_revolution_and_the_shortest_settling_run_to_the_end(tmp_path):
    """No flat length, no run-out, one revolution and the shortest load step, end to end on the
    tiny tyre. (No flat length and no transition either, accepted before, blew up in the load
    step: the road rose into the standing tyre; gen-road now refuses it, tested below.)"""
    from tirerr_cli.report.html import build_report
    from tirerr_cli.stages import execute, pipeline

    cfg = load_config(ROOT / "configs" / "tiny.yaml", [
        "road.flat_length_m=0", "road.run_out_m=0", "road.calc_revolutions=1",
        "simulation.settle_time_s=0.05"])
    for st in pipeline(cfg):
        execute(st, cfg, tmp_path)
    page = build_report(cfg, tmp_path).read_text()
    import json

    res = json.loads((tmp_path / "results.json").read_text())
    assert len(res["rr_per_revolution_n"]) == 1 and np.isfinite(res["crr_effective"])
    assert "Rolling resistance" in page


def test_a_road_that_rises_into_the_standing_tyre_is_refused():
    from tirerr_cli.road.stage import build_road

    for profile in ("psd", "cleat"):
        cfg = load_config(QUICK, [f"road.profile={profile}", "road.flat_length_m=0",
                                  "road.transition_length_m=0"])
        with pytest.raises(ConfigError, match="into the tyre standing at the start"):
            build_road(cfg)
    build_road(load_config(QUICK, ["road.flat_length_m=0"]))  # a fade-in is enough


def test_below_one_revolution_is_one_window_of_the_calculation_length(tmp_path):
    """calc_revolutions 0.5 (accepted: a short check run) passed validation, simulated, and ended
    postprocess in an IndexError (no revolution bound); now it is one window of the calculation
    length, said so in results.json."""
    import h5py

    from tirerr_cli.post.stage import compute, read_road_attrs
    from tirerr_cli.road.stage import build_road, write_road

    cfg = load_config(QUICK, ["road.calc_revolutions=0.5"])
    with h5py.File(tmp_path / "road.h5", "w") as f:
        write_road(f, cfg, build_road(cfg))
    attrs = read_road_attrs(tmp_path / "road.h5")
    res, _ = compute(cfg, _synthetic_history(cfg, attrs), attrs)
    (lo, hi), = res["revolution_bounds_m"]
    assert lo == pytest.approx(attrs["calc_start_m"])
    assert hi - lo == pytest.approx(attrs["calc_length_m"], rel=1e-3)
    assert res["calc_window"].startswith("partial revolution")
    # the synthetic Fx is 40 + 15 sin: its mean |Fx| over a window of whole ripple periods is 40
    assert res["rr_signed_mean_n"] == pytest.approx(40.0, rel=0.05)
