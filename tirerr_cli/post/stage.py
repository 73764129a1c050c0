"""postprocess: RUN/sim.h5 + RUN/road.h5 -> RUN/results.h5 and RUN/results.json (PHYSICS §5).

The paper's metric (P 3, 4, 21, 22) and, beside it, the signed mean Fx and an energy audit
per metre over the calculation revolutions.
"""

from __future__ import annotations

import h5py
import numpy as np

from ..artefacts import write_json
from ..config import ConfigError
from . import metrics

# Dissipation channels of /history/energy that the audit adds up, with their labels.
DISSIPATIONS = {
    "viscous_j": "Prony (viscous)",
    "damping_j": "Rayleigh + bulk viscosity",
    "friction_j": "friction",
    "suspension_j": "suspension damper",
    "contact_damping_j": "contact damping",
    "artificial_j": "hourglass (artificial)",
}
STORED = ("kinetic_j", "internal_j", "contact_j", "spring_j")
OTHER_WORK = ("gravity_work_j", "pressure_work_j")


def read_history(path) -> dict[str, np.ndarray]:
    with h5py.File(path, "r") as f:
        h = {k: f["history"][k][()] for k in f["history"] if isinstance(f["history"][k], h5py.Dataset)}
        h["energy"] = {k: f["history/energy"][k][()] for k in f["history/energy"]}
        h["attrs"] = dict(f.attrs)
        if "checks" in f:
            h["checks"] = dict(f["checks"].attrs)
    return h


def read_road_attrs(path) -> dict:
    with h5py.File(path, "r") as f:
        return dict(f.attrs)


def compute(cfg, hist: dict, road: dict) -> dict:
    v = cfg.vehicle
    fz_n = v.chassis_mass_kg * v.gravity_m_s2
    x = hist["x_m"] - hist["x_m"][0]
    fx = hist["spindle_fx_n"]
    n_rev = int(round(cfg.road.calc_revolutions))
    calc_start = float(road["calc_start_m"])
    try:
        eff = metrics.effective_rr(x, fx, hist["rim_angle_rad"], calc_start, n_rev)
    except ValueError as exc:
        raise ConfigError(f"postprocess: {exc}; lengthen the road or the simulation") from None
    lo, hi = eff["revolution_bounds_m"][0][0], eff["revolution_bounds_m"][-1][1]
    L = hi - lo

    def per_m(arr):
        a0, a1 = np.interp([lo, hi], x, arr)
        return float((a1 - a0) / L)

    en = hist["energy"]
    energy_per_m = {k: per_m(en[k]) for k in DISSIPATIONS if k in en}
    stored = sum(en[k] for k in STORED if k in en)
    energy_per_m["stored_change"] = per_m(stored) if np.ndim(stored) else 0.0
    other = sum(en[k] for k in OTHER_WORK if k in en)
    energy_per_m["other_external_work"] = per_m(other) if np.ndim(other) else 0.0
    dissip = sum(energy_per_m[k] for k in DISSIPATIONS if k in energy_per_m)
    # Work of the rig = dissipation + change in stored energy - work of the other external loads
    energy_per_m["balance_rhs"] = dissip + energy_per_m["stored_change"] - energy_per_m["other_external_work"]
    energy_per_m["dissipation_total"] = dissip
    signed = eff["rr_signed_mean_n"]
    audit_err = (energy_per_m["balance_rhs"] - signed) / max(abs(signed), 1e-12)

    # Flat length: chassis deviation from static equilibrium (suspension force = m g).
    k = v.suspension.stiffness_n_per_m
    preload_m = fz_n / k
    dev = (hist["spindle_fz_n"] - fz_n) / k
    flat_cfg = float(road["flat_length_m"])
    flat_meas = metrics.settle_length(x, dev, preload_m, 0.05, x_end=flat_cfg)
    crossings = metrics.equilibrium_crossings(x[x <= flat_cfg], dev[x <= flat_cfg])
    # Transition: running RR from the start of the transition becomes steady (±5 %).
    x_tr = float(road["flat_length_m"])
    xr, rr = metrics.rr_running(x, metrics.energy_abs_fx(x, fx), x_tr)
    trans_meas = metrics.steady_length(xr[xr <= hi], rr[xr <= hi], x_tr, 0.05)
    # how much Fx and the rim's spin rate fluctuate over the calculation revolutions (a common
    # spectral peak names the wheel's rotational mode); the Fx spectrum goes to results.h5
    spectra = {}
    for name, key in (("fx", "spindle_fx_n"), ("rim_omega", "rim_omega_rad_s")):
        try:
            spectra[name] = metrics.fluctuation(hist["time_s"], x, hist[key], lo, hi)
        except ValueError:  # too few history samples in the window for a spectrum
            spectra[name] = {}
    fl, flw = spectra["fx"], spectra["rim_omega"]
    nan = float("nan")

    res = {
        "rr_effective_n": eff["rr_effective_n"],
        "crr_effective": eff["rr_effective_n"] / fz_n,
        "rr_per_revolution_n": eff["rr_per_revolution_n"],
        "rr_signed_mean_n": signed,
        "crr_signed": signed / fz_n,
        "rr_signed_per_revolution_n": eff["rr_signed_per_revolution_n"],
        "flat_length_m": flat_meas,
        "flat_length_configured_m": flat_cfg,
        "equilibrium_crossings_m": crossings.tolist(),
        "transition_length_m": trans_meas,
        "transition_length_configured_m": float(road["transition_length_m"]),
        "calc_start_m": calc_start,
        "calc_length_m": L,
        "revolution_bounds_m": [list(b) for b in eff["revolution_bounds_m"]],
        "energy_per_m_j": energy_per_m,
        "energy_audit_relative_error": float(audit_err),
        # the spindle-force fluctuation over the calculation revolutions: the paper's |Fx|
        # metric is close to the mean |Fx| of a Gaussian force of this mean and deviation
        "fx_mean_n": fl.get("mean", nan),
        "fx_std_n": fl.get("std", nan),
        "fx_gaussian_abs_mean_n": fl.get("gaussian_abs_mean", nan),
        "fx_peak_frequency_hz": fl.get("peak_frequency_hz", nan),
        "fx_psd_resolution_hz": fl.get("psd_resolution_hz", nan),
        "rim_omega_std_rad_s": flw.get("std", nan),
        "rim_omega_peak_frequency_hz": flw.get("peak_frequency_hz", nan),
        "fz_n": fz_n,
        "speed_kmh": v.speed_kmh,
        "wong_fr": metrics.wong_fr(v.speed_kmh),
        "surface": str(road.get("surface", cfg.road.surface)),
        "profile": cfg.road.profile,
    }
    return res, spectra["fx"]


def run(ctx) -> None:
    hist = read_history(ctx.path("sim.h5"))
    road = read_road_attrs(ctx.path("road.h5"))
    res, fx_spec = compute(ctx.cfg, hist, road)
    with ctx.open_artefact() as f:
        for k, val in res.items():
            if isinstance(val, dict):
                g = f.create_group(k)
                for kk, vv in val.items():
                    g.attrs[kk] = vv
            elif isinstance(val, list):
                f.attrs[k] = np.asarray(val, float)
            else:
                f.attrs[k] = val
        xr = hist["x_m"] - hist["x_m"][0]
        f["rr/x_m"] = xr
        f["rr/energy_abs_fx_j"] = metrics.energy_abs_fx(xr, hist["spindle_fx_n"])
        f["rr/work_signed_fx_j"] = metrics.work_signed_fx(xr, hist["spindle_fx_n"])
        if fx_spec:
            f["fx_psd/f_hz"] = fx_spec["psd_f_hz"]
            f["fx_psd/psd_n2_per_hz"] = fx_spec["psd"]
    write_json(ctx.path("results.json"), res)
