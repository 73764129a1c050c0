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
    """{condition(without speed, seed): (speeds, mean, lo, hi)} over seeds: the Student-t 95 %
    interval of the mean where a speed has two seeds or more, else the value itself."""
    from .ensemble import t_interval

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
        ti = [t_interval(v) for v in vals]
        mean = np.array([t["mean"] for t in ti])
        lo = np.array([t["ci95_low"] if t["n"] > 1 else t["mean"] for t in ti])
        hi = np.array([t["ci95_high"] if t["n"] > 1 else t["mean"] for t in ti])
        res[c] = (sp, mean, lo, hi)
    return cond_keys, res


def _loss_stack(rows, keys, rep: Path) -> list[tuple[str, str]]:
    """Where the energy goes, per sweep point: the tyre's losses by source, the suspension damper
    and the change of stored energy, per metre over Fz (stacked bars; PHYSICS §5.4)."""
    import matplotlib.pyplot as plt

    from ..report.html import save_figure
    from .report import loss_figure_parts, stacked_bars

    ok = [r for r in rows if r.get("status") == "ok" and isinstance(r.get("loss_per_m_j"), dict)
          and r.get("fz_n")]
    if not ok:
        return []
    labels = [", ".join(str(r.get(k)) for k in keys) for r in ok]
    fig, ax = plt.subplots(figsize=(max(6, 0.35 * len(ok) + 4), 4.5))
    stacked_bars(ax, [loss_figure_parts(r["loss_per_m_j"]) for r in ok], [r["fz_n"] for r in ok])
    ax.plot(range(len(ok)), [r.get("crr_signed") for r in ok], "k_", ms=10, mew=2, label="CRR signed (rig work)")
    ax.set_xticks(range(len(ok)), labels, rotation=60, ha="right", fontsize=7)
    ax.set_ylabel("energy per metre / Fz")
    ax.legend(fontsize=7, loc="center left", bbox_to_anchor=(1.01, 0.5))
    ax.grid(alpha=0.3, axis="y")
    return [(save_figure(fig, rep / "sweep_loss_split.png"),
             "Where the rig's work goes, per point: the tyre's own losses by source (their sum over "
             "Fz is crr_tyre_loss), the suspension damper (a vehicle loss) and the change of stored "
             "energy (PHYSICS §5.4)")]


def _ensemble_section(rows, keys) -> str:
    """The ensemble table and, per surface, whether CRR rises or falls with speed at 95 %."""
    from ..report.html import table
    from .ensemble import (
        ENSEMBLE_METRICS,
        ensemble_rows,
        slope_text,
        speed_trend,
        two_level_differences,
    )

    gkeys, ens = ensemble_rows(rows, keys)
    if not ens:
        return ""

    def ci(e, m):
        lo, hi = e[f"{m}_ci95_low"], e[f"{m}_ci95_high"]
        if not np.isfinite(lo):
            return f"{e[f'{m}_mean']:.4g} (one seed: no interval)"
        return f"{e[f'{m}_mean']:.4g} [{lo:.4g}, {hi:.4g}]"

    cols = gkeys + ["n_seeds"] + [f"{m} mean [95 % CI]" for m in ENSEMBLE_METRICS]
    body = ("<h2>Ensemble over road seeds</h2><p>Mean over the seeds of each condition with the "
            "Student-t 95 % interval of the mean, mean ± t(0.975, n-1) s/√n (PHYSICS §5.3; "
            "ensemble.csv). One road seed is one realisation; a condition with one seed has no "
            "interval.</p>")
    body += table(cols, [[e[k] for k in gkeys] + [e["n_seeds"]] + [ci(e, m) for m in ENSEMBLE_METRICS]
                         for e in ens])
    diffs = [d for m in ("crr_effective", "crr_signed", "crr_tyre_loss")
             for d in two_level_differences(rows, keys, m)]
    if diffs:
        body += ("<h3>Between two levels of a grid key</h3><p>The difference of the seed means "
                 "(second level minus first) with its Welch 95 % interval, which treats the two "
                 "levels' seeds as independent samples (the two runways of one seed share its "
                 "random phases; no paired test is made); a difference is stated only where "
                 "the interval excludes 0.</p>")
        body += table(["key", "condition", "metric", "seeds (first / second level)", "difference [95 % CI]", "verdict"],
                      [[f"{d['key']}: {d['levels'][1]} − {d['levels'][0]}",
                        ", ".join(f"{k}={v}" for k, v in d["condition"].items()) or "all points",
                        d["metric"], f"{d['n_a']} / {d['n_b']}",
                        f"{d['diff']:.4g} [{d['ci95_low']:.4g}, {d['ci95_high']:.4g}]", d["verdict"]]
                       for d in diffs])
    if "vehicle.speed_kmh" in keys:
        items = []
        for m, name in (("crr_effective", "CRR by the paper's |Fx| metric"),
                        ("crr_signed", "CRR from the signed mean Fx"),
                        ("crr_tyre_loss", "CRR from the tyre's own losses")):
            for c, res in speed_trend(rows, keys, m).items():
                cond = ", ".join(str(v) for v in c) or "all points"
                slope = slope_text(res["slope"])
                items.append(f"<li>{html.escape(cond)}: {html.escape(name)} {html.escape(res['verdict'])}"
                             f"{html.escape(slope)}</li>")
        body += ("<h3>Trend with speed</h3><p>Each seed's road is the same at every speed, so the "
                 "seeds are paired: the slope of CRR against speed is fitted per seed and its 95 % "
                 "interval taken over the seeds.</p><ul>" + "".join(items) + "</ul>")
    return body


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
    drawn = 0
    for r in ok:
        p = Path(r["run_dir"]) / "sim.h5"
        if not p.is_file():
            continue
        drawn += 1
        with h5py.File(p, "r") as f:
            x, fx, fz = (f["history"][k][()] for k in ("x_m", "spindle_fx_n", "spindle_fz_n"))
        lab = ", ".join(f"{k.split('.')[-1]}={r[k]}" for k in keys)
        axs[0].plot(x, fz, lw=0.8, label=lab)
        axs[1].plot(x, fx, lw=0.8, label=lab)
    if not drawn:  # no point's sim.h5 left (moved or deleted): no empty figure
        plt.close(fig)
        return []
    axs[0].set_ylabel("spindle Fz (N)")
    axs[1].set_ylabel("spindle Fx (N)")
    axs[1].set_xlabel("travel x (m)")
    axs[0].legend(fontsize=8)
    return [(save_figure(fig, rep / "sweep_histories.png"),
             "Vertical and longitudinal spindle forces of every point (P Figs 4-6 for cleats)")]


CLEAT_COLS = ("fz_peak_rise_n", "fz_peak_to_peak_n", "fx_max_n", "fx_min_n", "fx_peak_to_peak_n",
              "fx_ringing_frequency_hz", "fx_ringing_damping_ratio")


def _cleat_section(rows, keys) -> str:
    """The cleat peaks of every point (results.json's `cleat`, post/cleat.py) in one table: the
    paper's Figs 4-6 as numbers, against cleat height for `make cleats`."""
    from ..artefacts import read_json
    from ..report.html import table

    out = []
    for r in rows:
        if r.get("status") != "ok":
            continue
        if "cleat" in r:   # a point from the sweep's archive keeps its cleat block in the row
            c = r["cleat"]
        else:
            p = Path(r["run_dir"]) / "results.json" if r.get("run_dir") else None
            if p is None or not p.is_file():
                continue
            try:
                c = read_json(p).get("cleat")
            except Exception:  # a report never fails on one point's file
                c = None
        if c:
            out.append([r.get(k, "") for k in keys] + [c.get(k) for k in CLEAT_COLS])
    if not out:
        return ""
    return ("<h2>Cleat response (P Figs 4-6)</h2><p>Peak rise of the spindle's vertical force over "
            "its value before the cleat, peak-to-peak values while the tyre is on the cleat, and "
            "the frequency and damping ratio of the Fx ringing after it (the wheel's rotational "
            "mode).</p>" + table(list(keys) + list(CLEAT_COLS), out, fmt="{:.4g}"))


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
        ("crr_tyre_loss", "CRR from the tyre's own losses", "sweep_crr_tyre_loss.png",
         "CRR from the tyre's own losses (crr_tyre_loss: what a drum measures) vs speed; shaded: "
         "measured flat-road CRR of passenger tyres, 0.0065-0.012 (PHYSICS §6)"),
    ):
        cond_keys, ser = _series(rows, keys, metric)
        if not ser:
            continue
        fig, ax = plt.subplots(figsize=(7, 4))
        for c, (sp, mean, lo, hi) in ser.items():
            lab = ", ".join(str(v) for v in c) or metric
            ax.errorbar(sp, mean, yerr=[mean - lo, hi - mean], marker="o", capsize=3, label=lab)
        if metric == "crr_tyre_loss":
            ax.axhspan(0.0065, 0.012, color="g", alpha=0.12, label="measured flat road (PHYSICS §6)")
        if metric in ("crr_effective", "crr_signed"):
            v = np.linspace(20, 100, 50)
            ax.plot(v, [metrics.wong_fr(s) for s in v], "k--", label="Wong flat road (P 23)")
            if metric == "crr_effective":
                ax.set_yscale("log")
        ax.set_xlabel("speed (km/h)")
        ax.set_ylabel(ylabel)
        ax.legend(fontsize=8)
        ax.grid(alpha=0.3)
        figs.append((save_figure(fig, rep / fname), cap + "; bars: Student-t 95 % interval of the "
                     "mean over road seeds (none where a point has one seed)."))
    # the answer first: the CRR-against-speed figures (P Fig. 18), then the ensemble table
    lead = [f for f in figs if f[0].startswith("sweep_crr")]
    figs = [f for f in figs if f not in lead]
    figs += _loss_stack(rows, keys, rep)
    figs += _history_overlay(rows, keys, rep)
    cols = keys + ["rr_effective_n", "crr_effective", "rr_signed_mean_n", "crr_signed", "crr_tyre_loss",
                   "crr_damper", "iri_m_per_km", "contact_loss_fraction", "damper_linear_ratio",
                   "fz_n", "flat_length_m", "wall_s", "invocation_wall_s", "status"]

    def fig_html(items):
        return "".join(f"<figure><img src='{png}' alt='{html.escape(cap)}'><figcaption>"
                       f"{html.escape(cap)}</figcaption></figure>" for png, cap in items)

    from .sweep_roughness import section as roughness_section

    body = ("<section id='summary'>" + fig_html(lead) + _ensemble_section(rows, keys)
            + roughness_section(rows, keys, rep) + "</section>")
    body += ("<h2>Points</h2><p>wall_s: the simulation's own wall time (sim.h5); invocation_wall_s: "
             "the last <code>tirerr run</code> of the point, which skips the stages whose inputs are "
             "unchanged.</p>")
    body += table(cols, [[r.get(c, "") if r.get(c) is not None else "" for c in cols] for r in rows])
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
    body += _cleat_section(rows, keys)
    body += "<h2>Bosch handbook rolling-resistance coefficients (P Table 4), car tyres</h2>"
    body += table(["surface", "coefficient"], BOSCH_CAR)
    parts = [f"<!DOCTYPE html><html><head><meta charset='utf-8'><title>tirerr sweep {html.escape(root.name)}</title><style>{CSS}</style></head><body>",
             f"<h1>tirerr sweep: {html.escape(root.name)}</h1>", body]
    if figs:
        parts.append("<h2>More figures</h2>" + fig_html(figs))
    parts.append("</body></html>")
    return write_text(rep / "index.html", "\n".join(parts))
