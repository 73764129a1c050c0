"""Report section of gen-road: the surfaces' PSDs with this road's estimate (P Fig. 8), the
profile with its sections (P Figs 10-11), section lengths and the IRI."""

from __future__ import annotations

from pathlib import Path

import h5py
import numpy as np

from .psd import SURFACE_PSD
from .schema import ISO_CLASSES, WONG_SURFACES

PSD_CAPTION = (
    "Elevation PSD of the six Wong surfaces (P Table 3) and the ISO 8608 classes, with the Welch "
    "estimate of the generated stationary road over its target (P Fig. 8)."
)
PROFILE_CAPTION = "Road profile along x with the flat, transition, calculation and run-out sections (P Figs 10-11)."
SECTION_COLOURS = (
    ("flat", "#dddddd"),
    ("transition", "#ffe7b3"),
    ("calculation", "#cfe8cf"),
    ("run-out", "#e6e6f5"),
)


def _read(path: Path) -> dict:
    with h5py.File(path, "r") as f:
        d = {k: f.attrs[k] for k in f.attrs}
        d["x"] = f["profile/x_m"][()]
        d["z"] = f["profile/z_m"][()]
        d["n"] = f["psd/n_cycles_per_m"][()]
        d["target"] = f["psd/target_m3"][()]
        d["estimate"] = f["psd/estimate_m3"][()]
        d["psd_attrs"] = {k: f["psd"].attrs[k] for k in f["psd"].attrs}
    return d


def _psd_figure(d: dict, fig_dir: Path) -> str:
    import matplotlib.pyplot as plt

    from ..report.html import save_figure

    lo, hi = (float(v) for v in d["band_cycles_per_m"])
    om = np.geomspace(lo, hi, 100)
    fig, ax = plt.subplots(figsize=(9.5, 5.2))
    for name in WONG_SURFACES:
        p = SURFACE_PSD[name]
        ax.loglog(om, p.spatial_m3(om), lw=1.6, label=f"{p.label} (N = {p.n_exponent:g})")
    for i, name in enumerate(ISO_CLASSES):
        p = SURFACE_PSD[name]
        ax.loglog(
            om,
            p.spatial_m3(om),
            color="0.6",
            lw=0.7,
            ls=":",
            label="ISO 8608 A-H" if i == 0 else None,
        )
        ax.annotate(
            name[-1],
            (hi, p.spatial_m3(hi)),
            fontsize=7,
            color="0.45",
            xytext=(2, 0),
            textcoords="offset points",
        )
    n, est, tgt = d["n"], d["estimate"], d["target"]
    band = (n >= lo) & (n <= hi)
    if str(d["profile"]) == "psd":
        ax.loglog(
            n[band],
            est[band],
            ".",
            ms=3,
            color="k",
            alpha=0.6,
            label=f"this road: Welch estimate ({d['surface']})",
        )
        ax.loglog(n[band], tgt[band], "k--", lw=1.2, label="this road: target S(Ω)")
    elif np.any(est[band] > 0):
        ax.loglog(
            n[band],
            est[band],
            ".",
            ms=3,
            color="k",
            alpha=0.6,
            label=f"this road: Welch estimate ({d['profile']})",
        )
    ax.set_xlabel("spatial frequency Ω (cycles/m)")
    ax.set_ylabel("elevation PSD S(Ω) (m³ = m²/(cycles/m))")
    ax.set_xlim(lo, hi * 1.15)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=7.5, loc="upper left", bbox_to_anchor=(1.02, 1.0), borderaxespad=0.0)
    ax.set_title("Road elevation PSD, one-sided (P 11, Fig. 8)")
    return save_figure(fig, fig_dir / "road_psd.png")


def _profile_figure(d: dict, fig_dir: Path) -> str:
    import matplotlib.pyplot as plt

    from ..report.html import save_figure

    flat, c0, cl = (float(d[k]) for k in ("flat_length_m", "calc_start_m", "calc_length_m"))
    end = float(d["total_length_m"])
    spans = ((0.0, flat), (flat, c0), (c0, c0 + cl), (c0 + cl, end))
    cleat = str(d["profile"]) == "cleat"
    fig, axes = plt.subplots(
        2 if cleat else 1, 1, figsize=(9, 5.5 if cleat else 3.4), squeeze=False
    )
    ax = axes[0, 0]
    for (a, b), (lab, col) in zip(spans, SECTION_COLOURS):
        if b > a:
            ax.axvspan(a, b, color=col, label=f"{lab} {b - a:.2f} m")
    if float(d.get("fade_in_length_m", 0.0)) > 0 and str(d["profile"]) in ("psd", "file"):
        ax.axvline(
            flat + float(d["fade_in_length_m"]),
            color="0.5",
            lw=0.8,
            ls="--",
            label="end of fade-in",
        )
    ax.plot(d["x"], d["z"] * 1e3, "k", lw=0.7)
    ax.set_xlim(0, end)
    ax.set_xlabel("distance along the road x (m)")
    ax.set_ylabel("elevation z (mm)")
    ax.set_title(f"Road profile: {d['surface']} (P Figs 10-11)")
    ax.legend(fontsize=7.5, loc="upper left", ncol=5)
    if cleat:
        ax2 = axes[1, 0]
        x0, w = float(d["cleat_start_m"]), float(d["cleat_width_m"])
        sel = (d["x"] > x0 - w) & (d["x"] < x0 + 2 * w)
        ax2.plot((d["x"][sel] - x0) * 1e3, d["z"][sel] * 1e3, "k.-", ms=2, lw=0.8)
        ax2.set_aspect("equal")
        ax2.set_xlabel("x - cleat start (mm)")
        ax2.set_ylabel("z (mm)")
        ax2.set_title("the cleat, true scale (rounded top corners)")
        ax2.grid(True, alpha=0.3)
    fig.tight_layout()
    return save_figure(fig, fig_dir / "road_profile.png")


def section(cfg, run_dir: Path, fig_dir: Path):
    from ..report.html import Section, table

    path = Path(run_dir) / "road.h5"
    if not path.is_file():
        return None
    d = _read(path)
    flat, trans, c0, cl = (
        float(d[k])
        for k in ("flat_length_m", "transition_length_m", "calc_start_m", "calc_length_m")
    )
    end = float(d["total_length_m"])
    rows = [
        ["profile / surface", f"{d['profile']} / {d['surface']}"],
        ["seed", int(d["seed"])],
        ["flat length (m)", flat],
        ["transition length (m)", trans],
        ["  of which fade-in (m)", float(d.get("fade_in_length_m", 0.0))],
        ["calculation start (m)", c0],
        [
            f"calculation length (m), {float(d['calc_revolutions']):g} rev. of {float(d['circumference_m']):.4f} m",
            cl,
        ],
        ["run-out (m)", end - c0 - cl],
        ["total length (m)", end],
        ["spacing (mm)", float(d["spacing_m"]) * 1e3],
        ["IRI over the calculation length (m/km, ASTM E1926)", float(d["iri_m_per_km"])],
    ]
    pa = d["psd_attrs"]
    if str(d["profile"]) == "psd":
        vt, vr = float(pa["variance_target_m2"]), float(pa["variance_record_m2"])
        rows += [
            ["band (cycles/m)", "[{:g}, {:g}]".format(*(float(v) for v in d["band_cycles_per_m"]))],
            ["rms elevation, ∫S over the band (mm)", np.sqrt(vt) * 1e3],
            [
                f"rms elevation of the {float(pa['record_length_m']):.0f} m record (mm)",
                np.sqrt(vr) * 1e3,
            ],
        ]
    body = (
        table(["quantity", "value"], rows)
        + f"<p>Flat length: {d['flat_length_rule']}; transition: {d['transition_length_rule']}. "
        "IRI: golden quarter car (k1 = 653, k2 = 63.3, μ = 0.15, c = 6.0) at 80 km/h over the "
        "250 mm moving average, mean |ż<sub>s</sub> - ż<sub>u</sub>| / v, run from x = 0 and averaged over "
        "the calculation length.</p>"
    )
    figs = [
        (_psd_figure(d, fig_dir), PSD_CAPTION),
        (_profile_figure(d, fig_dir), PROFILE_CAPTION),
    ]
    return Section("Road", body, figs)
