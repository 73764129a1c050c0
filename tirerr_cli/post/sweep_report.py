"""Sweep report: flat length vs speed (P Fig. 13), effective RR vs speed (P Fig. 17), CRR vs
speed with Wong's flat-road line (P Fig. 18, P 23) and the Bosch table (P Table 4)."""

from __future__ import annotations

import html
from pathlib import Path

import numpy as np

from ..artefacts import write_text
from . import metrics

BOSCH_CAR = [
    ("large sett", "0.015"),
    ("small sett", "0.015"),
    ("concrete, asphalt", "0.013"),
    ("rolled gravel", "0.02"),
    ("tarmacadam", "0.025"),
    ("unpaved road", "0.05"),
    ("field", "0.1-0.35"),
    ("truck tyres on concrete/asphalt", "0.006-0.01"),
]


def _series(rows, keys, metric):
    """{condition(without speed, seed): (speeds, mean, min, max)} over seeds."""
    speed_key = "vehicle.speed_kmh"
    cond_keys = [k for k in keys if k not in (speed_key, "road.seed")]
    out: dict[tuple, dict[float, list[float]]] = {}
    for r in rows:
        if r.get("status") != "ok" or r.get(metric) is None or speed_key not in r:
            continue
        c = tuple(r[k] for k in cond_keys)
        out.setdefault(c, {}).setdefault(float(r[speed_key]), []).append(float(r[metric]))
    res = {}
    for c, d in out.items():
        sp = np.array(sorted(d))
        vals = [np.array(d[s]) for s in sp]
        res[c] = (sp, np.array([v.mean() for v in vals]), np.array([v.min() for v in vals]), np.array([v.max() for v in vals]))
    return cond_keys, res


def _history_overlay(rows, keys, rep: Path) -> list[tuple[str, str]]:
    """Spindle force histories of every point on one figure, against travel (P Figs 4-6 for
    the cleat heights); only for grids of a handful of points."""
    import h5py
    import matplotlib.pyplot as plt

    from ..report.html import save_figure

    ok = [r for r in rows if r.get("status") == "ok" and r.get("run_dir")]
    if not ok or len(ok) > 8:
        return []
    fig, axs = plt.subplots(2, 1, figsize=(8, 6), sharex=True)
    for r in ok:
        p = Path(r["run_dir"]) / "sim.h5"
        if not p.is_file():
            continue
        with h5py.File(p, "r") as f:
            x, fx, fz = (f["history"][k][()] for k in ("x_m", "spindle_fx_n", "spindle_fz_n"))
        lab = ", ".join(f"{k.split('.')[-1]}={r[k]}" for k in keys)
        axs[0].plot(x, fz, lw=0.8, label=lab)
        axs[1].plot(x, fx, lw=0.8, label=lab)
    axs[0].set_ylabel("spindle Fz (N)")
    axs[1].set_ylabel("spindle Fx (N)")
    axs[1].set_xlabel("travel x (m)")
    axs[0].legend(fontsize=8)
    return [(save_figure(fig, rep / "sweep_histories.png"),
             "Vertical and longitudinal spindle forces of every point (P Figs 4-6 for cleats)")]


def build_sweep_report(root: Path, keys: list[str], rows: list[dict]) -> Path:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from ..report.html import CSS, save_figure, table

    rep = Path(root) / "report"
    rep.mkdir(parents=True, exist_ok=True)
    figs = []
    for metric, ylabel, fname, cap in (
        ("flat_length_m", "flat length (m)", "sweep_flat_length.png", "Flat length vs speed (P Fig. 13)"),
        ("rr_effective_n", "effective RR (N)", "sweep_rr.png", "Effective rolling resistance vs speed (P Fig. 17)"),
        ("crr_effective", "CRR", "sweep_crr.png", "CRR vs speed, with Wong's flat-road f_r (P Fig. 18, P 23)"),
        ("crr_signed", "CRR from the signed mean Fx", "sweep_crr_signed.png",
         "CRR from the signed mean Fx (the rig's work per metre over Fz, which the energy audit "
         "supports) vs speed, with Wong's flat-road f_r"),
    ):
        cond_keys, ser = _series(rows, keys, metric)
        if not ser:
            continue
        fig, ax = plt.subplots(figsize=(7, 4))
        for c, (sp, mean, lo, hi) in ser.items():
            lab = ", ".join(str(v) for v in c) or metric
            ax.errorbar(sp, mean, yerr=[mean - lo, hi - mean], marker="o", capsize=3, label=lab)
        if metric in ("crr_effective", "crr_signed"):
            v = np.linspace(20, 100, 50)
            ax.plot(v, [metrics.wong_fr(s) for s in v], "k--", label="Wong flat road (P 23)")
            if metric == "crr_effective":
                ax.set_yscale("log")
        ax.set_xlabel("speed (km/h)")
        ax.set_ylabel(ylabel)
        ax.legend(fontsize=8)
        ax.grid(alpha=0.3)
        figs.append((save_figure(fig, rep / fname), cap + "; bars: spread over seeds."))
    figs += _history_overlay(rows, keys, rep)
    cols = keys + ["rr_effective_n", "crr_effective", "rr_signed_mean_n", "crr_signed", "flat_length_m", "wall_s", "status"]
    body = table(cols, [[r.get(c, "") if r.get(c) is not None else "" for c in cols] for r in rows])
    # what the paper's |Fx| metric measures, point by point (postprocess: fluctuation of Fx)
    fcols = keys + ["rr_effective_n", "fx_gaussian_abs_mean_n", "fx_std_n", "fx_peak_frequency_hz"]
    frows = [[r.get(c) if r.get(c) is not None else "" for c in fcols] for r in rows
             if r.get("status") == "ok" and r.get("fx_std_n") is not None]
    if frows:
        body += ("<h2>What the |Fx| metric measures</h2><p>RR_e (the paper's Σ|Fx||Δx|/L) next to the "
                 "mean |Fx| of a Gaussian force with the spindle force's mean and standard deviation "
                 "over the calculation revolutions, and the frequency of the largest peak of its "
                 "spectrum. Where the two agree, RR_e measures the size of the force fluctuation, not "
                 "the energy the tyre dissipates (that is the signed mean, see each run's energy "
                 "audit).</p>")
        body += table(fcols, frows)
    body += "<h2>Bosch handbook rolling-resistance coefficients (P Table 4), car tyres</h2>"
    body += table(["surface", "coefficient"], BOSCH_CAR)
    parts = [f"<!DOCTYPE html><html><head><meta charset='utf-8'><title>tirerr sweep {html.escape(root.name)}</title><style>{CSS}</style></head><body>",
             f"<h1>tirerr sweep: {html.escape(root.name)}</h1>", body]
    for png, cap in figs:
        parts.append(f"<figure><img src='{png}' alt='{html.escape(cap)}'><figcaption>{html.escape(cap)}</figcaption></figure>")
    parts.append("</body></html>")
    return write_text(rep / "index.html", "\n".join(parts))
