"""The sweep report's roughness section (issue 34; PHYSICS §5.5): CRR against the roads' IRI,
one panel per metric, each class's seed mean with its 95 % interval, the flat-road value of the
same tyre and speed as the zero line, the line and the quadratic of iri_trend.csv drawn; in
words the slope as a share of the flat-road value per m/km with its interval, and the anchors
with their sources; the points whose tyre left the road, by name; the FE damper against the
linear quarter car on the same roads."""

from __future__ import annotations

import html
import math
from pathlib import Path

import numpy as np

from .ensemble import SEED_KEY, SPEED_KEY, t_interval
from .iri_trend import (
    CONTACT_LOSS_LIMIT,
    IRI_KEY,
    METRICS,
    SURFACE_KEY,
    lifts_off,
    seed_slope_rows,
    seed_slope_text,
    trend_rows,
    trend_text,
)

LABELS = {"crr_tyre_loss": "tyre's own loss (crr_tyre_loss)", "crr_damper": "suspension damper (crr_damper)",
          "crr_signed": "rig's work (crr_signed)", "crr_effective": "the paper's |Fx| metric (crr_effective)"}
# what the literature says, with its source; the comparison is of shape where the quantity differs
ANCHORS = (
    ("NCHRP Report 720 (Chatti & Zaabar 2012)", "about +2 % fuel per m/km IRI for a passenger car, "
     "nearly independent of speed. Fuel, not CRR: if rolling resistance takes a share φ of the fuel's "
     "tractive energy, a rise of +2 % fuel per m/km due to rolling resistance alone would be +2/φ % of "
     "the car's CRR per m/km (φ depends on the car and speed; only the shape, a line in IRI, is "
     "compared here)."),
    ("Louhghalam, Tootkaboni & Ulm (2015)", "a linear quarter car's damper dissipates ∝ IRI² at a "
     "fixed speed, with the speed exponent w - 2 (0 for the ISO 8608 slope w = 2): compare crr_damper's "
     "quadratic verdict."),
    ("HDM-4 (World Bank)", "the rolling-resistance term of its vehicle operating costs grows "
     "linearly with IRI (and texture depth)."),
)


def _same(a: float, b: float) -> bool:
    """Speeds equal, NaN (a sweep without a speed key) equal to NaN."""
    return (math.isnan(a) and math.isnan(b)) or a == b


def has_roughness(rows: list[dict]) -> bool:
    iris = [float(r[IRI_KEY]) for r in rows if r.get("status") == "ok" and r.get(IRI_KEY) is not None
            and math.isfinite(float(r[IRI_KEY]))]
    return len(iris) > 2 and max(iris) > 2 * min(iris) + 0.5


def class_means(rows: list[dict], keys: list[str], speed, metric: str) -> list[dict]:
    """Per surface at this speed: the seeds' mean IRI, the metric's mean and 95 % interval
    (points that lost contact left out)."""
    out = []
    surfaces = sorted({r.get(SURFACE_KEY) for r in rows})
    for s in surfaces:
        rs = [r for r in rows if r.get("status") == "ok" and r.get(SURFACE_KEY) == s and not lifts_off(r)
              and (SPEED_KEY not in keys or float(r[SPEED_KEY]) == speed) and r.get(metric) is not None]
        if not rs:
            continue
        ti = t_interval([r[metric] for r in rs])
        out.append({"surface": s, "iri": float(np.mean([r[IRI_KEY] for r in rs])), **ti})
    return sorted(out, key=lambda d: d["iri"])


def log_iri_axis(rows: list[dict], measured: tuple[tuple[str, dict], ...]) -> bool:
    """Whether a measured road lies past twice the largest IRI of the sweep's points."""
    top = max((float(r[IRI_KEY]) for r in rows if r.get("status") == "ok" and r.get(IRI_KEY) is not None),
              default=math.inf)
    return any(float(res[IRI_KEY]) > 2 * top for _, res in measured)


def figure(rows: list[dict], keys: list[str], rep: Path, measured: tuple[tuple[str, dict], ...] = ()):
    """The CRR-against-IRI panels; ``measured``: (label, results.json) of runs on measured roads
    (an OpenCRG file), each a star at its window's IRI beside the classes, never fitted. Where one
    lies past twice the classes' largest IRI the IRI axis is logarithmic, so the classes keep
    their room."""
    import matplotlib.pyplot as plt

    from ..report.html import save_figure

    trends = trend_rows(rows, keys)
    speeds = sorted({t["speed_kmh"] for t in trends})
    log_x = log_iri_axis(rows, measured)
    fig, axs = plt.subplots(2, 2, figsize=(10, 7.5))
    for ax, m in zip(axs.ravel(), METRICS):
        for j, sp in enumerate(speeds):
            col = f"C{j}"
            cm = class_means(rows, keys, sp, m)
            if not cm:
                continue
            x = np.array([c["iri"] for c in cm])
            y = np.array([c["mean"] for c in cm])
            lo = np.array([c["ci95_low"] if math.isfinite(c["ci95_low"]) else c["mean"] for c in cm])
            hi = np.array([c["ci95_high"] if math.isfinite(c["ci95_high"]) else c["mean"] for c in cm])
            lab = f"{sp:g} km/h" if math.isfinite(sp) else m
            ax.errorbar(x, y, yerr=[y - lo, hi - y], fmt="o", color=col, capsize=3, label=f"{lab}: class mean")
            pts = [r for r in rows if r.get("status") == "ok" and r.get(m) is not None
                   and (SPEED_KEY not in keys or float(r[SPEED_KEY]) == sp)]
            ax.plot([r[IRI_KEY] for r in pts if not lifts_off(r)], [r[m] for r in pts if not lifts_off(r)],
                    ".", color=col, alpha=0.35, ms=4)
            off = [r for r in pts if lifts_off(r)]
            if off:
                ax.plot([r[IRI_KEY] for r in off], [r[m] for r in off], "x", color="r", ms=7,
                        label=f"{lab}: lost contact > {CONTACT_LOSS_LIMIT:.0%} (not fitted)")
            t = next((t for t in trends if _same(t["speed_kmh"], sp) and t["metric"] == m), None)
            if t is None:
                continue
            xs = np.linspace(0.0, t["iri_max"] * 1.05, 100)
            ax.plot(xs, t["intercept"] + t["slope_per_iri"] * xs, "-", color=col, lw=1)
            if math.isfinite(t["quad_c"]):
                ax.plot(xs, t["quad_a"] + t["quad_b"] * xs + t["quad_c"] * xs ** 2, ":", color=col, lw=1.2)
            ax.axhline(t["flat_value"], color=col, ls="--", lw=0.8, alpha=0.6)
        for label, res in measured:
            j = next((j for j, sp in enumerate(speeds) if _same(float(res.get("speed_kmh", math.nan)), sp)), None)
            lost = float(res.get("contact_loss_fraction") or 0.0)
            tag = f"; lost contact {lost:.0%} (not fitted)" if lost > CONTACT_LOSS_LIMIT else ""
            ax.plot([res[IRI_KEY]], [res[m]], "*", ms=11, color=f"C{j}" if j is not None else "k",
                    mec="r" if tag else "k", label=f"{label}{tag}")
        if log_x:
            ax.set_xscale("log")
        ax.set_title(LABELS[m], fontsize=10)
        ax.set_xlabel("IRI of the calculation window (m/km)")
        ax.set_ylabel("CRR")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
    fig.tight_layout()
    return save_figure(fig, rep / "sweep_crr_iri.png")


def section(rows: list[dict], keys: list[str], rep: Path) -> str:
    """The report's HTML for a roughness sweep, '' for any other."""
    if not has_roughness(rows):
        return ""
    from ..report.html import table

    png = figure(rows, keys, rep)
    cap = ("CRR against the IRI of each point's calculation window: dots the points (one road seed "
           "each), circles each class's seed mean with its Student-t 95 % interval; solid line the "
           "least-squares line, dotted the quadratic (iri_trend.csv); dashed the flat-road value of the "
           "same tyre and speed (the smooth runway's points).")
    out = ["<h2 id='roughness'>Rolling resistance against roughness (IRI)</h2>",
           f"<figure><img src='{png}' alt='{html.escape(cap)}'><figcaption>{html.escape(cap)}</figcaption></figure>"]
    trs = trend_rows(rows, keys)
    by_seed = seed_slope_rows(rows, keys)
    items = []
    for t in trs:
        q = ({"yes": "the quadratic term is needed at 95 %", "no": "the quadratic term is not needed at 95 %"}
             .get(t["quadratic_needed"], "no quadratic verdict (too few points)"))
        sp = f"{t['speed_kmh']:g} km/h: " if math.isfinite(t["speed_kmh"]) else ""
        items.append(f"<li>{sp}{html.escape(LABELS[t['metric']])}: {html.escape(trend_text(t))}; "
                     f"{html.escape(seed_slope_text(by_seed[(t['speed_kmh'], t['metric'])]))}; {q}"
                     f"{'; ' + str(t['n_excluded_contact_loss']) + ' point(s) left out (lost contact)' if t['n_excluded_contact_loss'] else ''}.</li>")
    out.append("<ul>" + "".join(items) + "</ul>")
    out.append("<p>Anchors (their quantities, with their sources):</p><ul>"
               + "".join(f"<li><b>{html.escape(a)}</b>: {html.escape(b)}</li>" for a, b in ANCHORS) + "</ul>")
    off = [r for r in rows if r.get("status") == "ok" and lifts_off(r)]
    if off:
        out.append(f"<p><b>Points whose tyre left the road for more than {CONTACT_LOSS_LIMIT:.0%} of the "
                   "window</b> (listed, not averaged, not fitted):</p>")
        cols = keys + ["iri_m_per_km", "contact_loss_fraction"] + list(METRICS)
        out.append(table(cols, [[r.get(c, "") for c in cols] for r in off], fmt="{:.4g}"))
    # the vehicle side checked: the FE damper against the linear quarter car on the same roads
    lin = [r for r in rows if r.get("status") == "ok" and r.get("damper_linear_ratio") is not None
           and math.isfinite(float(r["damper_linear_ratio"]))]
    if lin:
        gk = [k for k in keys if k != SEED_KEY]
        groups: dict[tuple, list[float]] = {}
        for r in lin:
            groups.setdefault(tuple(r.get(k) for k in gk), []).append(float(r["damper_linear_ratio"]))
        body = []
        for c, vals in sorted(groups.items(), key=lambda kv: str(kv[0])):
            ti = t_interval(vals)
            ci = (f"[{ti['ci95_low']:.3f}, {ti['ci95_high']:.3f}]" if math.isfinite(ti["ci95_low"]) else "")
            body.append(list(c) + [ti["n"], f"{ti['mean']:.3f}", ci])
        out.append("<h3>The suspension damper: FE against a linear quarter car</h3><p>damper_linear_ratio = the "
                   "FE run's damper dissipation per metre over the linear quarter car's on the same road "
                   "profile (the run's masses and suspension; the tyre a point spring of the stiffness each "
                   "run names in damper_linear_tyre_stiffness_source). Below 1: the FE tyre passes less of "
                   "the road to the axle (enveloping over its contact length, its own damping).</p>")
        out.append(table(gk + ["n", "mean ratio", "95 % CI"], body))
    return "\n".join(out)
