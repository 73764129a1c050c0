"""Report section of fit-materials: the paper's Tables 1-2 and Figs 2-3 analogues, read from
RUN/materials.h5 alone (so the page shows what the solver will use)."""

from __future__ import annotations

import html
from pathlib import Path

import h5py
import numpy as np

from ..report.html import Section, save_figure, table
from . import dma_report
from .data import Curve, Relaxation
from .fit import FitResult, plot_fits
from .hyperelastic import MODES, get_model
from .prony import PronyFit
from .rayleigh import damping_ratio


def temperature_text(a) -> str:
    """A rubber's temperature as the report states it (attrs of /rubbers/<name>)."""
    t = float(a.get("temperature_c", np.nan))
    src = _s(a.get("temperature_source", ""))
    return f"{t:g} °C" if np.isfinite(t) else f"not stated{f' ({src})' if src and not src.startswith('not') else ''}"


def losses_at(f: h5py.File) -> str:
    """One line: the temperature the run's rubber losses are at (issue 36: every report says it)."""
    rubbers = f.get("rubbers", {})
    t_run = float(f.attrs.get("temperature_c", np.nan))
    per = {n: temperature_text(rubbers[n].attrs) for n in rubbers}
    if np.isfinite(t_run):
        return f"Losses at the running temperature {t_run:g} °C (materials.temperature_c; uniform, no thermal model)."
    vals = sorted(set(per.values()))
    if len(vals) == 1 and vals[0].startswith("not stated"):
        return ("Losses at the temperature of each rubber's relaxation data, which the data do not state "
                "(materials.temperature_c not given).")
    return "Losses at each rubber's data temperature (materials.temperature_c not given): " + ", ".join(
        f"{n} {v}" for n, v in per.items()) + "."


def _s(v) -> str:
    return v.decode() if isinstance(v, bytes) else str(v)


def _drucker_from(g: h5py.Group) -> dict[str, list[tuple[float, float]]]:
    return {m: [tuple(r) for r in g["drucker"][m][()]] for m in MODES} if "drucker" in g else {}


def _fit_from(g: h5py.Group, name: str) -> FitResult:
    model = get_model(name)
    scale = np.where(model.stress_params, 1e-6, 1.0)  # stored in SI, models work in MPa
    errs = {}
    for m in MODES:
        if f"rms_error_pa_{m}" in g.attrs:
            errs[m] = (g.attrs[f"rms_error_pa_{m}"] * 1e-6, g.attrs[f"max_error_pa_{m}"] * 1e-6, 0)
    return FitResult(
        model=model,
        params=g["params"][()] * scale,
        stderr=g["stderr"][()] * scale,
        fitted_modes=tuple(_s(g.attrs["fitted_modes"]).split(",")),
        n_points=int(g.attrs["n_points"]),
        rms_mpa=g.attrs["rms_error_pa"] * 1e-6,
        max_err_mpa=g.attrs["max_error_pa"] * 1e-6,
        mode_errors=errs,
        drucker=_drucker_from(g),
        stretch_range=tuple(g.attrs["drucker_stretch_range"]),
    )


def _pm(v: float, e: float, scale: float = 1.0, fmt: str = "{:.4g}") -> str:
    if not np.isfinite(e):
        return f"{fmt.format(v * scale)} ± ∞"
    return f"{fmt.format(v * scale)} ± {e * scale:.2g}"


def section(cfg, run_dir: Path, fig_dir: Path) -> list[Section] | None:
    path = Path(run_dir) / "materials.h5"
    if not path.is_file():
        return None
    import matplotlib.pyplot as plt

    secs: list[Section] = []
    with h5py.File(path, "r") as f:
        rubbers = f.get("rubbers", {})
        # ---- Table 1: the run's hyperelastic constants (solver-ready) ----------------------
        rows1, rows2, rows_td, rows_cmp = [], [], [], []
        figs_h, figs_v = [], []
        prony_fits: dict[str, tuple[PronyFit, Relaxation]] = {}
        for name in rubbers:
            g = rubbers[name]
            a = g.attrs
            se = g["stderr_pa"][()]
            rows1.append([
                name, _s(a["model"]),
                _pm(a["C10_pa"], se[0], 1e-6), _pm(a["C20_pa"], se[1], 1e-6), _pm(a["C30_pa"], se[2], 1e-6),
                f"{a['D1_per_pa'] * 1e6:.4g}", f"{a['bulk_to_shear_ratio']:g}", f"{a['density_kg_m3']:g}",
                f"{a['rms_error_pa'] * 1e-6:.3g}", f"{a['max_error_pa'] * 1e-6:.3g}",
                f"{_s(a['hyperelastic_moduli'])} (×{a['moduli_scale']:.3g})",
                "stable" if a["drucker_stable"] else _s(a["drucker_unstable"]),
            ])
            pg, pt = g["prony_g"][()], g["prony_tau_s"][()]
            pse, ptse = g["prony_g_stderr"][()], g["prony_tau_stderr_s"][()]
            for i in range(pg.size):
                rows2.append([name, i + 1, _pm(pg[i], pse[i]), _pm(pt[i], ptse[i])])
            rows2.append([name, "g∞", f"{a['g_inf']:.4f}", f"RMS {a['prony_rms']:.2g}, max {a['prony_max_error']:.2g}"])
            rows_td.append([name, temperature_text(a)] + [f"{a[f'tan_delta_{h}hz']:.3f}" for h in ("10", "20", "50", "100")])
            pf = PronyFit(pg, pt, pse, ptse, float(a["prony_rms"]), float(a["prony_max_error"]),
                          float(a["prony_rms_all_terms"]), int(a["prony_candidates"]))
            rl = g["data"].get("relaxation")
            prony_fits[name] = (pf, None if rl is None else Relaxation(
                rl["time_s"][()], rl["normalized_stress"][()], Path(_s(rl.attrs["file"])), ""))
            # ---- comparison models (paper Fig. 2) ------------------------------------------
            curves = {
                m: Curve(m, g["data"][m]["stretch"][()], g["data"][m]["nominal_stress_pa"][()] * 1e-6, Path(_s(g["data"][m].attrs["file"])), "")
                for m in MODES if m in g["data"]
            }
            fits = [_fit_from(g["models"][m], m) for m in g["models"]]
            for fr in fits:
                cs = ", ".join(
                    f"{n} = {_pm(v, e, 1.0)}" for n, v, e in zip(fr.model.param_names, fr.params, fr.stderr)
                )
                errs = "; ".join(f"{m} {fr.mode_errors[m][0]:.3g}/{fr.mode_errors[m][1]:.3g}" for m in MODES if m in fr.mode_errors)
                rows_cmp.append([name, fr.model.label, cs, errs, "stable" if fr.stable else fr_desc(fr)])
            ms = float(a["max_strain"])
            fig = plot_fits(fits, curves, title=f"{name}: hyperelastic fits (constants as fitted)", max_strain=None if np.isnan(ms) else ms)
            figs_h.append((save_figure(fig, fig_dir / f"materials_hyper_{name}.png"),
                           f"{name}: test data and every model (solid: fitted modes; dashed: predictions in modes not fitted), cf. paper Fig. 2"))
        if rows1:
            intro = (
                "<p>Constants the solver uses (PHYSICS §1.1; paper Table 1 analogue): instantaneous "
                "moduli, i.e. a long-term (quasi-static) fit divided by g∞ = 1 - Σg<sub>i</sub>. "
                "Standard errors from the fit's Jacobian. Drucker check: "
                f"{html.escape(_s(f.attrs['drucker_criterion']))}.</p>"
            )
            body = intro + table(
                ["rubber", "model", "C10 [MPa]", "C20 [MPa]", "C30 [MPa]", "D1 [1/MPa]", "K0/μ0", "ρ [kg/m³]",
                 "RMS [MPa]", "max err [MPa]", "fitted as", "Drucker"], rows1)
            body += "<h3>All models on the same data (constants in MPa as fitted; errors RMS/max in MPa per mode)</h3>"
            body += table(["rubber", "model", "constants", "error per mode", "Drucker"], rows_cmp)
            secs.append(Section("Materials: hyperelastic fits (Yeoh, P 1)", body, figs_h))
            # ---- Table 2 + Fig. 3 -------------------------------------------------------
            n = len(prony_fits)
            ncol = min(n, 2)
            nrow = -(-n // ncol)
            fig, axes = plt.subplots(nrow, ncol, figsize=(6.5 * ncol, 4.4 * nrow), squeeze=False)
            for ax, (name, (pf, rl)) in zip(axes.flat, prony_fits.items()):
                if rl is None:  # a DMA rubber: its data are in the frequency domain (figures below)
                    pf.plot(ax)
                    ax.set_title(f"{name} (from DMA, {temperature_text(rubbers[name].attrs)})")
                else:
                    pf.plot(ax, rl.time_s, rl.g)
                    ax.set_title(name)
                ax.legend(fontsize=6, loc="upper right")
            for ax in list(axes.flat)[n:]:
                ax.set_visible(False)
            fig.tight_layout()
            figs_v.append((save_figure(fig, fig_dir / "materials_prony.png"),
                           "Normalised stress relaxation: data, Prony fit and its terms g_i exp(-t/τ_i), cf. paper Fig. 3"))
            fig, ax = plt.subplots(figsize=(6.5, 4))
            for name in rubbers:
                td = rubbers[name]["tan_delta"]
                ax.semilogx(td["frequency_hz"][()], td["tan_delta"][()], label=name)
            ax.axvspan(10, 100, color="0.9", label="10-100 Hz (rolling)")
            ax.set_xlabel("frequency [Hz]")
            ax.set_ylabel("tan δ")
            ax.grid(alpha=0.3, which="both")
            ax.legend(fontsize=8)
            figs_v.append((save_figure(fig, fig_dir / "materials_tan_delta.png"),
                           "Loss factor tan δ(f) = G''/G' implied by each Prony series (generalized Maxwell model)"))
            body = f"<p><b>{html.escape(losses_at(f))}</b></p>"
            body += "<p>Prony series g<sub>R</sub>(t) = 1 - Σ g<sub>i</sub>(1 - exp(-t/τ<sub>i</sub>)) (P 2; paper Table 2 analogue).</p>"
            body += table(["rubber", "i", "g_i", "τ_i [s]"], rows2)
            body += "<h3>Loss factor implied by the Prony series, at each rubber's temperature</h3>" + table(
                ["rubber", "temperature", "tan δ 10 Hz", "20 Hz", "50 Hz", "100 Hz"], rows_td)
            secs.append(Section("Materials: viscoelasticity (Prony series, P 2)", body, figs_v))
            dsec = dma_report.section(rubbers, fig_dir)
            if dsec is not None:
                secs.append(dsec)
        # ---- cords and Rayleigh -----------------------------------------------------------
        rows_c = []
        for name in f.get("reinforcements", {}):
            a = f["reinforcements"][name].attrs
            rows_c.append([name, a["cord_modulus_gpa"], a["cord_area_mm2"], a["spacing_mm"], a["angle_deg"],
                           a["density_kg_m3"], a["EA_per_s_n_per_m"] / 1e3, a["area_density_kg_m2"], a["compression_factor"]])
        body = ""
        if rows_c:
            body += table(["layer", "E_c [GPa]", "A_c [mm²]", "spacing [mm]", "angle [°]", "ρ [kg/m³]",
                           "EA/s [kN/m]", "cord mass [kg/m²]", "compression factor"],
                          [[r[0]] + [float(v) for v in r[1:]] for r in rows_c])
        if "rayleigh" in f:
            a = f["rayleigh"].attrs
            al, be = float(a["alpha_per_s"]), float(a["beta_s"])
            freqs = [1.0, 10.0, 100.0, 1000.0]
            with np.errstate(divide="ignore"):
                z = damping_ratio(al, be, freqs)
            body += "<h3>Rayleigh damping (P 5-6)</h3>" + table(
                ["α [1/s]", "β [s]", "source"] + [f"ζ at {fq:g} Hz" for fq in freqs],
                [[al, be, _s(a["source"])] + [float(v) for v in z]])
        if body:
            secs.append(Section("Materials: reinforcements and damping", body))
    return secs


def fr_desc(fr: FitResult) -> str:
    from .drucker import describe

    return describe(fr.drucker)
