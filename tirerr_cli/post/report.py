"""Report sections of postprocess: settling (P Fig. 12), RR along the road (P Figs 14-15),
rim rotation (P Fig. 16), spindle forces and the energy audit."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ..artefacts import read_artefact, read_json
from . import metrics
from .stage import DISSIPATIONS, read_history


def _fx_psd_figure(plt, save_figure, res: dict, results_h5: Path, fig_dir: Path):
    """The Fx spectrum that postprocess stored in results.h5, or None (older results)."""
    with read_artefact(results_h5) as f:
        if "fx_psd" not in f:
            return None
        fr, psd = f["fx_psd/f_hz"][()], f["fx_psd/psd_n2_per_hz"][()]
    fig, ax = plt.subplots(figsize=(8, 3.4))
    ax.semilogy(fr[1:], psd[1:], lw=1)
    ax.axvline(res["fx_peak_frequency_hz"], color="r", ls="--", lw=0.8,
               label=f"largest peak {res['fx_peak_frequency_hz']:.1f} Hz")
    ax.set_xlim(0, min(200.0, fr[-1]))
    ax.set_xlabel("frequency (Hz)")
    ax.set_ylabel("PSD of Fx − mean (N²/Hz)")
    ax.legend(fontsize=8)
    return (save_figure(fig, fig_dir / "post_fx_psd.png"),
            "Spectrum of the longitudinal spindle force over the calculation revolutions (Welch, "
            f"resolution {res['fx_psd_resolution_hz']:.1f} Hz).")


def _fluctuation_text(res: dict) -> str:
    """What the |Fx| metric measures, from postprocess's fluctuation keys ('' if absent)."""
    keys = ("fx_mean_n", "fx_std_n", "fx_gaussian_abs_mean_n", "fx_peak_frequency_hz",
            "fx_psd_resolution_hz", "rim_omega_std_rad_s", "rim_omega_peak_frequency_hz")
    if not all(np.isfinite(res.get(k, np.nan)) for k in keys):
        return ""
    mu, sd = res["fx_mean_n"], res["fx_std_n"]
    fpk, wpk = res["fx_peak_frequency_hz"], res["rim_omega_peak_frequency_hz"]
    same = abs(wpk - fpk) <= res["fx_psd_resolution_hz"]
    return (
        f"<p>Over the calculation revolutions Fx has mean {mu:.1f} N and standard deviation "
        f"{sd:.1f} N, with its largest spectral peak at {fpk:.1f} Hz. A Gaussian force of that "
        f"mean and deviation has a mean |Fx| of {res['fx_gaussian_abs_mean_n']:.1f} N (folded "
        f"normal), against the paper's metric {res['rr_effective_n']:.1f} N"
        + (": the |Fx| metric measures how much the spindle force fluctuates, not how much "
           "energy the tyre dissipates. " if sd > abs(mu) else
           ": Fx fluctuates less than its mean, so the two metrics are close. ")
        + (f"The rim's spin rate oscillates at the same frequency ({wpk:.1f} Hz, standard "
           f"deviation {res['rim_omega_std_rad_s']:.3f} rad/s), so the peak is a rotational mode "
           "of the wheel, excited by the road." if same else
           f"The rim's spin rate peaks at {wpk:.1f} Hz.")
        + "</p>"
    )


def loss_components(loss: dict) -> dict[str, float]:
    """The loss split of results.json (loss_per_m_j) as named parts in J/m: the tyre's losses by
    source and component, the suspension damper, the change of stored energy and the work of
    gravity and pressure (negative: energy they put in), which add up to the rig's work."""
    out: dict[str, float] = {}
    for src, label in (("prony", "Prony"), ("rayleigh", "Rayleigh"), ("bulk_viscosity", "bulk viscosity")):
        for comp, val in (loss.get(src) or {}).items():
            out[f"{label} {comp}"] = float(val)
    for key, label in (("rayleigh_mass", "Rayleigh (mass)"), ("friction", "friction"),
                       ("contact_damping", "contact damping"), ("suspension_damper", "suspension damper"),
                       ("stored_change", "stored energy change"),
                       ("other_external_work", "work of gravity and pressure (-)")):
        if key in loss:
            out[label] = -float(loss[key]) if key == "other_external_work" else float(loss[key])
    return out


def loss_figure_parts(loss: dict, min_share: float = 0.005) -> dict[str, float]:
    """The loss split grouped for a stacked figure: Prony per component, Rayleigh and bulk
    viscosity together, the other terms; parts under `min_share` of the largest are dropped."""
    parts = {f"Prony {c}": float(v) for c, v in (loss.get("prony") or {}).items()}
    parts["Rayleigh + bulk viscosity"] = (sum((loss.get("rayleigh") or {}).values())
                                          + sum((loss.get("bulk_viscosity") or {}).values())
                                          + float(loss.get("rayleigh_mass", 0.0)))
    for key, label in (("friction", "friction"), ("contact_damping", "contact damping"),
                       ("suspension_damper", "suspension damper"), ("stored_change", "stored energy change")):
        parts[label] = float(loss.get(key, 0.0))
    parts["work of gravity and pressure (-)"] = -float(loss.get("other_external_work", 0.0))
    big = max((abs(v) for v in parts.values()), default=0.0)
    return {k: v for k, v in parts.items() if abs(v) >= min_share * big}


def stacked_bars(ax, parts_list: list[dict], scale: list[float]):
    """Stacked bars of signed parts (positive up, negative down), one colour per part name."""
    import matplotlib.pyplot as plt

    names = list(dict.fromkeys(n for p in parts_list for n in p))
    cmap = plt.get_cmap("tab20")
    pos = np.zeros(len(parts_list))
    neg = np.zeros(len(parts_list))
    for i, n in enumerate(names):
        vals = np.array([p.get(n, 0.0) / s for p, s in zip(parts_list, scale)])
        ax.bar(range(len(parts_list)), vals, bottom=np.where(vals >= 0, pos, neg), label=n,
               color=cmap(i % 20), width=0.7)
        pos += np.where(vals >= 0, vals, 0.0)
        neg += np.where(vals < 0, vals, 0.0)


def _loss_section(res: dict, plt, save_figure, fig_dir: Path):
    """Table and stacked bar of where the energy goes (PHYSICS §5.4); ('', None) if absent."""
    from ..report.html import table

    loss = res.get("loss_per_m_j")
    if not isinstance(loss, dict):
        return "", None
    parts = loss_components(loss)
    fz = res["fz_n"]
    L = res["calc_length_m"]
    n_rev = max(len(res.get("rr_per_revolution_n", [])), 1)
    rows = [[k, v, v * L / n_rev, v / fz] for k, v in parts.items()]
    rows.append(["tyre's own losses (sum of the rows above the suspension damper)", loss["tyre_total"],
                 loss["tyre_total"] * L / n_rev, res["crr_tyre_loss"]])
    rows.append(["rig work (signed mean Fx)", res["rr_signed_mean_n"], res["rr_signed_mean_n"] * L / n_rev,
                 res["crr_signed"]])
    body = ("<h3>Where the energy goes</h3><p>Per metre and per revolution over the calculation "
            "revolutions, and per metre over Fz (PHYSICS §5.4). Hourglass energy is stored elastic "
            "energy of the stabilisation and is counted with the stored terms. The tyre's own losses "
            f"over Fz give <b>crr_tyre_loss = {res['crr_tyre_loss']:.5f}</b> (what a drum measures on a "
            "flat road); the suspension damper's share is a vehicle loss.</p>")
    body += table(["term", "J/m", "J per revolution", "per metre / Fz"], rows, fmt="{:.4g}")
    fig, ax = plt.subplots(figsize=(7, 4.2))
    stacked_bars(ax, [loss_figure_parts(loss)], [fz])
    ax.hlines(res["crr_signed"], -0.45, 0.45, colors="k", lw=2, label="CRR signed (rig work)")
    ax.set_xticks([])
    ax.set_xlim(-0.8, 0.8)
    ax.set_ylabel("energy per metre / Fz")
    ax.legend(fontsize=7, loc="center left", bbox_to_anchor=(1.02, 0.5))
    fig_ = (save_figure(fig, fig_dir / "post_loss_split.png"),
            "Where the rig's work goes: the tyre's losses by source and component, the suspension "
            "damper and the change of stored energy, per metre over Fz.")
    return body, fig_


def tyre_modes(run_dir: Path) -> list[dict]:
    """The tyre's modes from RUN/characterize.json, when the run characterized its tyre."""
    p = Path(run_dir) / "characterize.json"
    try:
        return list(read_json(p).get("modes", [])) if p.is_file() else []
    except Exception:  # a report never fails on an optional input
        return []


def cleat_table(c: dict, run_dir: Path) -> str:
    """The cleat response (post/cleat.py, P Figs 4-6) and the Fx ringing beside the tyre's modes."""
    from ..report.html import table

    def f(v, fmt="{:.0f}"):
        return "n/a" if v is None or not np.isfinite(v) else fmt.format(v)

    rows = [
        ["cleat width x height (mm)", f"{1e3 * c['width_m']:.0f} x {1e3 * c['height_m']:.0f}"],
        ["the tyre on the cleat, axle travel (m)", f"{c['meets_at_m']:.3f} to {c['leaves_at_m']:.3f}"],
        ["spindle Fz: base before the cleat (N); peak rise over it (N)",
         f"{f(c.get('fz_base_n'))}; {f(c.get('fz_peak_rise_n'))}"],
        ["spindle Fz peak-to-peak (N)", f(c.get("fz_peak_to_peak_n"))],
        ["spindle Fx max / min (N); peak-to-peak (N)",
         f"{f(c.get('fx_max_n'), '{:+.0f}')} / {f(c.get('fx_min_n'), '{:+.0f}')}; {f(c.get('fx_peak_to_peak_n'))}"],
        ["Fx ringing after the cleat: frequency (Hz), damping ratio",
         f"{f(c.get('fx_ringing_frequency_hz'), '{:.1f}')}, {f(c.get('fx_ringing_damping_ratio'), '{:.3f}')} "
         f"(record {c.get('ringing_record_s', 0.0):.3f} s)"],
    ]
    for m in tyre_modes(run_dir):
        rows.append([f"tyre mode {m.get('name')} ({m.get('boundary')}, characterize)",
                     f"{f(m.get('frequency_hz'), '{:.1f}')} Hz, damping {f(m.get('damping_ratio'), '{:.3f}')}"])
    return "<h3>Cleat response (P Figs 4-6)</h3>" + table(["quantity", "value"], rows)


def section(cfg, run_dir: Path, fig_dir: Path):
    res_path = Path(run_dir) / "results.json"
    sim_path = Path(run_dir) / "sim.h5"
    if not (res_path.is_file() and sim_path.is_file()):
        return None
    import matplotlib.pyplot as plt

    from ..report.html import Section, save_figure, table

    res = read_json(res_path)
    h = read_history(sim_path)
    x = h["x_m"]   # travel from the rolling start, the road's frame (as postprocess)
    fz_n = res["fz_n"]
    w_c = res.get("chassis_weight_n", fz_n)
    k = cfg.vehicle.suspension.stiffness_n_per_m
    figs = []

    # Fig. 12: chassis settling on the flat length
    fig, ax = plt.subplots(figsize=(8, 3.6))
    dev_mm = (h["spindle_fz_n"] - w_c) / k * 1e3
    ax.plot(x, dev_mm, lw=1, label="chassis deviation from static equilibrium")
    band = 0.05 * w_c / k * 1e3
    ax.axhspan(-band, band, color="g", alpha=0.15, label="±5 % of mg/k")
    if np.isfinite(res["flat_length_m"]):
        ax.axvline(res["flat_length_m"], color="k", ls="--", label=f"settled (point D) {res['flat_length_m']:.2f} m")
    ax.axvline(res["flat_length_configured_m"], color="0.5", ls=":", label="end of flat section")
    ax.set_xlabel("travel x (m)")
    ax.set_ylabel("deviation (mm)")
    ax.set_xlim(0, res["calc_start_m"])
    ax.legend(fontsize=8)
    figs.append((save_figure(fig, fig_dir / "post_settling.png"), "Chassis settling on the flat length (P Fig. 12)."))

    # Figs 14-15: RR along the road
    if "rr_abs_work_j" in h:  # the integrals over every solver step (PHYSICS §5.2)
        e, w = h["rr_abs_work_j"], h["rr_signed_work_j"]
    else:
        e, w = metrics.energy_abs_fx(x, h["spindle_fx_n"]), metrics.work_signed_fx(x, h["spindle_fx_n"])
    xr, rr = metrics.rr_running(x, e, res["flat_length_configured_m"])
    xs, rs = metrics.rr_running(x, w, res["flat_length_configured_m"])
    fig, axs = plt.subplots(2, 1, figsize=(8, 6), sharex=True)
    axs[0].plot(x, h["spindle_fx_n"], lw=0.6, label="spindle Fx")
    axs[0].plot(x, h["spindle_fz_n"] - w_c, lw=0.6, label="spindle Fz − chassis weight")
    axs[0].set_ylabel("force (N)")
    axs[0].legend(fontsize=8)
    axs[1].plot(xr, rr, label="RR(x) = Σ|Fx||Δx| / L (P 3-4)")
    axs[1].plot(xs, rs, label="signed mean Fx (work to keep v)")
    for lo, hi in res["revolution_bounds_m"]:
        axs[1].axvspan(lo, hi, alpha=0.08, color="k")
    axs[1].axhline(res["rr_effective_n"], color="r", ls="--", label=f"RR_e = {res['rr_effective_n']:.1f} N")
    axs[1].set_xlabel("travel x (m)")
    axs[1].set_ylabel("rolling resistance (N)")
    axs[1].legend(fontsize=8)
    figs.append((save_figure(fig, fig_dir / "post_rr.png"), "Spindle forces and rolling resistance along the road; shaded: the three calculation revolutions (P Figs 14-15)."))

    # beyond the paper: what the |Fx| metric measures (the spindle-force fluctuation)
    if "fx_std_n" in res:
        psd_fig = _fx_psd_figure(plt, save_figure, res, Path(run_dir) / "results.h5", fig_dir)
        if psd_fig is not None:
            figs.append(psd_fig)

    # Fig. 16: rim rotation
    fig, ax = plt.subplots(figsize=(8, 3.4))
    ax.plot(x, h["rim_angle_rad"] / (2 * np.pi), lw=1)
    for _lo, hi in res["revolution_bounds_m"]:
        ax.axvline(hi, color="r", lw=0.8, ls="--")
    ax.axvline(res["calc_start_m"], color="k", lw=0.8)
    ax.set_xlabel("travel x (m)")
    ax.set_ylabel("rim rotation (revolutions)")
    figs.append((save_figure(fig, fig_dir / "post_rim_rotation.png"), "Rim rotation; the calculation revolutions start at the black line (P Fig. 16)."))

    rows = [
        ["Fz: mean road normal force over the calculation revolutions, the CRR denominator (N)",
         f"{fz_n:.1f}"],
        ["static road load at the end of the load step (N); configured wheel load (N)",
         f"{res.get('fz_static_n', float('nan')):.1f}; {res.get('wheel_load_n', float('nan')):.0f}"],
        ["RR per revolution (N)", ", ".join(f"{r:.2f}" for r in res["rr_per_revolution_n"])],
        ["effective RR, RR_e (N) (P 22)", f"{res['rr_effective_n']:.2f}"],
        ["CRR = RR_e / Fz", f"{res['crr_effective']:.5f}"],
        ["signed mean Fx (N)", f"{res['rr_signed_mean_n']:.2f}"],
        ["CRR from signed mean", f"{res['crr_signed']:.5f}"],
        ["CRR from the tyre's own losses (crr_tyre_loss)", f"{res.get('crr_tyre_loss', float('nan')):.5f}"],
        ["Wong flat-road f_r (P 23)", f"{res['wong_fr']:.5f}"],
        ["flat length measured / configured (m)", f"{res['flat_length_m']:.2f} / {res['flat_length_configured_m']:.2f}"],
        ["transition length measured / configured (m)", f"{res['transition_length_m']:.2f} / {res['transition_length_configured_m']:.2f}"],
        ["calculation length (m)", f"{res['calc_length_m']:.3f}"],
    ]
    nan = float("nan")
    if "iri_m_per_km" in res:   # roughness (issue 34)
        rows += [
            ["IRI of the calculation window (m/km, ASTM E1926)", f"{res['iri_m_per_km']:.3g}"],
            ["CRR of the suspension damper (crr_damper; a vehicle loss, not the tyre's)",
             f"{res.get('crr_damper', nan):.5f}"],
            ["share of the window without road contact (contact_loss_fraction)",
             f"{res.get('contact_loss_fraction', nan):.4f}"],
            ["FE damper / linear quarter car on the same road (damper_linear_ratio; tyre spring: "
             f"{res.get('damper_linear_tyre_stiffness_source', 'n/a')})", f"{res.get('damper_linear_ratio', nan):.3f}"],
        ]
    body = table(["quantity", "value"], rows)
    if res.get("contact_loss_fraction", 0.0) > 0.01:
        body += (f"<p class='warn'><b>The tyre left the road for {100 * res['contact_loss_fraction']:.1f} % of the "
                 "calculation window</b> (more than 1 %): the wheel bounces, and its CRR is that of another "
                 "regime; a roughness sweep lists this point apart and leaves it out of its IRI fits.</p>")
    ep = res["energy_per_m_j"]
    arows = [[DISSIPATIONS[k], ep[k]] for k in DISSIPATIONS if k in ep]
    arows += [
        ["change in stored energy", ep["stored_change"]],
        ["minus work of gravity and pressure", -ep["other_external_work"]],
        ["sum (should equal the signed mean Fx)", ep["balance_rhs"]],
        ["signed mean Fx (work of the rig)", res["rr_signed_mean_n"]],
        ["paper's metric Σ|Fx||Δx|/L", res["rr_effective_n"]],
    ]
    body += "<h3>Energy audit per metre over the calculation revolutions (J/m = N)</h3>"
    body += table(["term", "J/m"], arows, fmt="{:.3f}")
    err = res["energy_audit_relative_error"]
    closer = "signed mean Fx" if abs(ep["balance_rhs"] - res["rr_signed_mean_n"]) <= abs(ep["balance_rhs"] - res["rr_effective_n"]) else "paper's |Fx| metric"
    body += (
        f"<p>Energy audit mismatch against the signed metric: {100 * err:.2f} %. The energy that the "
        f"tyre actually dissipates per metre ({ep['balance_rhs']:.2f} J/m) is closer to the <b>{closer}</b>. "
        "The paper's Σ|Fx||Δx| also counts, as loss, work that the road gives back to the wheel "
        "when Fx changes sign, so on a rough road it exceeds the dissipated energy.</p>"
    )
    body += _fluctuation_text(res)
    if res.get("cleat"):
        body += cleat_table(res["cleat"], Path(run_dir))
    lbody, lfig = _loss_section(res, plt, save_figure, fig_dir)
    body += lbody
    if lfig is not None:
        figs.append(lfig)
    return Section("Rolling resistance", body, figs)
