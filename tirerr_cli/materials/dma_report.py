"""Report section for DMA rubbers (PHYSICS §1.5), read from RUN/materials.h5 alone: the master
curve with each temperature's points and the Prony fit, the shift factors against T, tan δ at
10 Hz against T, and the fit's errors."""

from __future__ import annotations

import html
from pathlib import Path

import numpy as np

from ..report.html import Section, save_figure, table
from . import prony


def _s(v) -> str:
    return v.decode() if isinstance(v, bytes) else str(v)


def _figure(name: str, g, fig_dir: Path):
    import matplotlib.pyplot as plt

    a = g.attrs
    d = g["data/dma"]
    mod = _s(a["dma_modulus"])
    sweep = d["sweep"][()]
    fr = d["reduced_frequency_hz"][()]
    e1, e2 = d["storage_modulus_pa"][()] * 1e-6, d["loss_modulus_pa"][()] * 1e-6
    fitted = d["fitted"][()].astype(bool)
    ts = g["shift/temperature_c"][()]
    la = g["shift/log10_aT"][()]
    t_run = float(a["temperature_c"])
    pg, pt = g["prony_g"][()], g["prony_tau_s"][()]
    e0 = float(a["dma_e0_pa"]) * 1e-6
    cmap = plt.get_cmap("coolwarm")
    span = max(ts.max() - ts.min(), 1e-9)
    fig, ax = plt.subplots(2, 2, figsize=(12, 8.4))
    # (a) master curve and fit
    for k, tk in enumerate(ts):
        m = sweep == k
        c = cmap((tk - ts.min()) / span)
        ax[0, 0].loglog(fr[m], e1[m], "o", ms=3.5, color=c, mfc=c if fitted[m].all() else "none",
                        label=f"{tk:.3g} °C" if (k % max(1, ts.size // 8) == 0 or k == ts.size - 1) else None)
        ax[0, 0].loglog(fr[m], e2[m], "s", ms=3, color=c, mfc="none")
    ff = np.geomspace(fr[fitted].min(), fr[fitted].max(), 300)
    gp, gpp = prony.moduli(ff, pg, pt)
    ax[0, 0].loglog(ff, e0 * gp, "k-", lw=1.4, label=f"Prony fit {mod}' ({pg.size} terms)")
    ax[0, 0].loglog(ff, e0 * gpp, "k--", lw=1.4, label=f"Prony fit {mod}''")
    ax[0, 0].set_xlabel(f"reduced frequency at {t_run:g} °C [Hz]")
    ax[0, 0].set_ylabel(f"{mod}' (o), {mod}'' (□) [MPa]")
    ax[0, 0].set_title(f"{name}: master curve at {t_run:g} °C (filled: fitted)")
    ax[0, 0].grid(alpha=0.3, which="both")
    ax[0, 0].legend(fontsize=6, ncol=2)
    # (b) shift factors
    tt = np.linspace(min(ts.min(), t_run), max(ts.max(), t_run), 200)
    ax[0, 1].plot(ts, la, "ko", ms=4, label="measured (TTS)")
    law = _s(a["shift_law"])
    if law == "wlf":
        dt = tt - float(a["tref_c"])
        ax[0, 1].plot(tt, -a["wlf_c1"] * dt / (a["wlf_c2"] + dt), "C3-", label=f"WLF C1 {a['wlf_c1']:.3g}, C2 {a['wlf_c2']:.3g} K")
    elif law == "polynomial":
        dt = tt - float(a["tref_c"])
        p = g["shift/polynomial"][()]
        ax[0, 1].plot(tt, sum(c * dt ** (k + 1) for k, c in enumerate(p)), "C3-", label=f"polynomial, degree {p.size}")
    ax[0, 1].axvline(t_run, color="0.5", ls=":", label=f"running {t_run:g} °C")
    ax[0, 1].set_xlabel("temperature [°C]")
    ax[0, 1].set_ylabel(f"log10 a_T (T_ref {float(a['tref_c']):.4g} °C)")
    ax[0, 1].grid(alpha=0.3)
    ax[0, 1].legend(fontsize=7)
    # (c) tan δ at 10 Hz against T
    tv = g["tan_delta_vs_temperature"]
    ax[1, 0].plot(tv["temperature_c"][()], tv["tan_delta_10hz"][()], "C3-", label="Prony series, shifted by the law")
    ax[1, 0].plot(tv["measured_temperature_c"][()], tv["measured_tan_delta_10hz"][()], "ko", ms=4, label="measured (interpolated at 10 Hz)")
    ax[1, 0].axvline(t_run, color="0.5", ls=":")
    ax[1, 0].axvspan(50, 70, color="0.93", label="~60 °C: rolling-resistance indicator")
    ax[1, 0].set_xlabel("temperature [°C]")
    ax[1, 0].set_ylabel("tan δ at 10 Hz")
    ax[1, 0].grid(alpha=0.3)
    ax[1, 0].legend(fontsize=7)
    # (d) tan δ of the data against the fit
    ax[1, 1].semilogx(fr, e2 / e1, "o", ms=3, color="0.4", mfc="none", label="data")
    ax[1, 1].semilogx(ff, gpp / gp, "C3-", label="Prony fit")
    ax[1, 1].axvspan(10, 100, color="0.93", label="10-100 Hz")
    ax[1, 1].set_xlabel(f"reduced frequency at {t_run:g} °C [Hz]")
    ax[1, 1].set_ylabel("tan δ")
    ax[1, 1].grid(alpha=0.3, which="both")
    ax[1, 1].legend(fontsize=7)
    fig.tight_layout()
    return save_figure(fig, fig_dir / f"materials_dma_{name}.png")


def section(rubbers, fig_dir: Path) -> Section | None:
    rows, figs = [], []
    for name in rubbers:
        g = rubbers[name]
        if "shift" not in g:
            continue
        a = g.attrs
        mod = _s(a["dma_modulus"])
        ts = g["shift/temperature_c"][()]
        rows.append([
            name, f"{_s(a['dma_mode'])} ({mod}', {mod}'')", f"{ts.size}: {ts.min():.3g}-{ts.max():.3g} °C",
            f"{float(a['tref_c']):.4g}", html.escape(_s(a["shift_law_text"])), f"{a['shift_rms_decades']:.3g}",
            f"{float(a['temperature_c']):g}" + (" (extrapolated)" if a["temperature_extrapolated"] else ""),
            f"{a['dma_e0_pa'] * 1e-6:.4g}", int(g["prony_g"].size),
            f"{100 * a['dma_storage_rms_rel_error']:.2g} / {100 * a['dma_storage_max_rel_error']:.2g}",
            f"{100 * a['dma_loss_rms_rel_error']:.2g} / {100 * a['dma_loss_max_rel_error']:.2g}",
            int(a["dma_fit_points"]),
        ])
        figs.append((_figure(name, g, fig_dir),
                     f"{name}: DMA master curve at the running temperature with each temperature's points and the "
                     "Prony fit; shift factors against T with the law; tan δ at 10 Hz against T; tan δ, data and fit"))
    if not rows:
        return None
    body = ("<p>Time-temperature superposition of the DMA sweeps (PHYSICS §1.5): each temperature's curve "
            "shifted along log f onto its neighbour's (storage modulus), a WLF law fitted to the shift factors "
            "(a polynomial in T where WLF does not fit), the Prony series fitted to E' and E'' together over "
            "the reduced-frequency window at the running temperature (relative errors). The hyperelastic "
            "constants stay those of the uniaxial test.</p>")
    body += table(["rubber", "mode", "temperatures", "T_ref [°C]", "shift law", "law RMS [decades]",
                   "running T [°C]", "E0 / G0 [MPa]", "terms", "storage error RMS / max [%]",
                   "loss error RMS / max [%]", "points fitted"], rows)
    return Section("Materials: DMA master curves (time-temperature superposition)", body, figs)
