"""Report section of simulate: the checks with their numbers, spindle forces, energies."""

from __future__ import annotations

import json
from pathlib import Path

import h5py

from ..artefacts import read_artefact, read_json
from ..report.limits import BANDS, STATIONARITY_LIMIT


def check_rows(c: dict, attrs: dict, res: dict | None = None) -> list[list]:
    """The check table: sim.h5's checks, and the load and stationarity of results.json (`res`)."""
    def band(name, val):
        lo, hi = BANDS[name]
        return "in band" if lo <= val <= hi else f"outside {lo:g}-{hi:g}"

    rows = []
    if "static_road_load_n" in c and "wheel_load_n" in c:
        err = c["static_road_load_n"] / c["wheel_load_n"] - 1.0
        rows.append(["0. static road load (N), end of the load step",
                     f"{c['static_road_load_n']:.1f} (wheel load {c['wheel_load_n']:.0f}; chassis "
                     f"{c.get('chassis_mass_kg', float('nan')):.1f} kg, rim + tyre "
                     f"{c.get('unsprung_mass_kg', float('nan')):.2f} kg)",
                     "within 1 %" if abs(err) <= 0.01 else f"off by {100 * err:+.1f} %"])
    if "vertical_stiffness_n_per_m" in c:
        ks = c["vertical_stiffness_n_per_m"] / 1e3
        rows.append(["1. vertical stiffness (N/mm)", f"{ks:.1f}", band("vertical_stiffness_n_per_mm", ks)])
        d = c["static_deflection_m"] * 1e3
        rows.append(["1. static deflection (mm)", f"{d:.2f}", band("static_deflection_mm", d)])
        fp = c["footprint_length_m"] * 1e3
        rows.append(["1. footprint length (mm), touching nodes", f"{fp:.0f}", band("footprint_length_mm", fp)])
        if "footprint_node_spacing_m" in c:
            # node resolution: the patch's edges lie between the last touching and the next node
            s = c["footprint_node_spacing_m"] * 1e3
            fp_hi = fp + 2 * s
            lo, hi = BANDS["footprint_length_mm"]
            rows.append(["1. footprint length bounds (mm)", f"{fp:.0f} - {fp_hi:.0f} (tread nodes every {s:.0f} mm)",
                         "overlaps band" if fp <= hi and fp_hi >= lo else "outside band"])
    if "rolling_radius_m" in c:
        rr, rl, ru = c["rolling_radius_m"], c["loaded_radius_m"], c["unloaded_radius_m"]
        ok = rl < rr < ru
        rows.append(["2. rolling radius (mm)", f"{rr * 1e3:.1f} (loaded {rl * 1e3:.1f}, unloaded {ru * 1e3:.1f})",
                     "between" if ok else "NOT between loaded and unloaded"])
        rows.append(["2. mean Fx, end of flat section (N)", f"{c['flat_mean_fx_n']:.2f}",
                     "positive" if c["flat_mean_fx_n"] > 0 else "NOT positive"])
    if "energy_drift_fraction" in c:
        f = c["energy_drift_fraction"]
        rows.append(["3. |ETOTAL - ETOTAL(0)| / largest energy", f"{100 * f:.3f} %", "<= 1 %" if f <= 0.01 else "> 1 %"])
        a = c["artificial_to_internal"]
        physical = attrs.get("hourglass_form") == "physical"
        rows.append(["3. artificial / internal energy", f"{100 * a:.2f} %",
                     "does not apply: the physical hourglass form's energy is the elements' bending "
                     "strain energy" if physical else ("<= 5 %" if a <= 0.05 else "> 5 %")])
    st = (res or {}).get("stationarity") or {}
    if st:
        for key, name in (("fx_mean_drift", "mean"), ("fx_std_drift", "standard deviation")):
            d = st[key]
            per = st["fx_mean_per_revolution_n" if key == "fx_mean_drift" else "fx_std_per_revolution_n"]
            ok = abs(d) <= STATIONARITY_LIMIT
            # on a random road each revolution rolls over its own stretch of road, so its Fx
            # statistics vary with the realisation too: there the ensemble over seeds decides
            rough = (res or {}).get("profile") not in (None, "flat")
            rows.append([f"4. stationarity: drift of the per-revolution Fx {name}",
                         f"{100 * d:+.1f} % ({', '.join(f'{v:.1f}' for v in per)} N)",
                         "<= 5 %" if ok else ("> 5 % (uneven road: each revolution sees its own stretch "
                                              "of road; judge by the ensemble over seeds)" if rough
                                              else "> 5 % (not stationary)")])
    am = float(attrs.get("added_mass_fraction", 0.0))
    rows.append(["3. added mass from scaling", f"{100 * am:.2f} %", "<= 2 %" if am <= 0.02 else "> 2 % (coarse model)"])
    return rows


def section(cfg, run_dir: Path, fig_dir: Path):
    p = Path(run_dir) / "sim.h5"
    if not p.is_file():
        return None
    import matplotlib.pyplot as plt

    from ..report.html import Section, save_figure, table

    with read_artefact(p) as f:
        h = {k: f["history"][k][()] for k in f["history"] if isinstance(f["history"][k], h5py.Dataset)}
        ge = f["history/energy"]
        e = {k: ge[k][()] for k in ge if isinstance(ge[k], h5py.Dataset)}
        c = dict(f["checks"].attrs)
        attrs = dict(f.attrs)
    meta = json.loads(attrs.get("meta_json", "{}"))
    rp = Path(run_dir) / "results.json"
    res = read_json(rp) if rp.is_file() else None
    body = table(["check", "value", "verdict"], check_rows(c, attrs, res))
    body += table(
        ["run", "value"],
        [["time step (s)", f"{attrs['dt_s']:.3g}"], ["steps", str(attrs.get("n_steps", ""))],
         ["wall time (s)", f"{attrs['wall_s']:.0f}"],
         ["added mass by group (kg)", ", ".join(f"{k}: {v:.3f}" for k, v in meta.get("added_mass_by_group", {}).items()) or "none"]],
    )
    figs = []
    fig, axs = plt.subplots(3, 1, figsize=(8, 7.5), sharex=True)
    axs[0].plot(h["time_s"], h["spindle_fx_n"], lw=0.7)
    axs[0].set_ylabel("spindle Fx (N)")
    fz_label = "spindle Fz (axle reaction)" if meta.get("rig") == "fixed_axle" else "spindle Fz (suspension)"
    axs[1].plot(h["time_s"], h["spindle_fz_n"], lw=0.7, label=fz_label)
    axs[1].plot(h["time_s"], h["contact_force_n"], lw=0.7, label="road contact Fz")
    axs[1].set_ylabel("force (N)")
    axs[1].legend(fontsize=8)
    axs[2].plot(h["time_s"], h["rim_z_m"] * 1e3, lw=0.7, label="axle height over road datum")
    axs[2].set_ylabel("rim z (mm)")
    axs[2].set_xlabel("time (s)")
    figs.append((save_figure(fig, fig_dir / "sim_forces.png"), "Spindle forces and axle height during rolling (P Figs 4-6 for cleats)."))
    fig, ax = plt.subplots(figsize=(8, 4))
    for k in ("kinetic_j", "internal_j", "viscous_j", "damping_j", "friction_j", "artificial_j", "external_work_j", "total_j"):
        if k in e:
            ax.plot(h["time_s"], e[k] - e[k][0], lw=1, label=k.replace("_j", ""))
    ax.set_xlabel("time (s)")
    ax.set_ylabel("energy change since rolling start (J)")
    ax.legend(fontsize=8, ncol=2)
    figs.append((save_figure(fig, fig_dir / "sim_energy.png"), "Energy balance of the rolling phase (ETOTAL = KE + IE + VD + FD + AE - WK, PHYSICS §3)."))
    return Section("Simulation", body, figs)
