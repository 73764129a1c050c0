"""Stage fit-materials: CONFIG -> RUN/materials.h5 (CONTRACT: Artefacts; PHYSICS §1).

For every rubber, as the paper does (P 1, P 2; its Figs 2-3):
- fit the run's hyperelastic model (Yeoh by default) to the uniaxial test (and to equibiaxial
  / pure-shear tests when given and listed in fit_modes), plus the comparison models on the
  same data, each with standard errors, RMS / max error and a Drucker check;
- fit a Prony series to the normalised relaxation test, or (dma_csv) build the DMA master curve
  by time-temperature superposition and fit the series to it in the frequency domain at the
  running temperature materials.temperature_c (PHYSICS §1.5; dma.py, prony_dma.py);
- D1 from the bulk/shear ratio: μ0 = 2 C10, K0 = ratio · μ0, D1 = 2 / K0.
Cord layers and Rayleigh damping are carried through with their derived SI quantities.

Layout of materials.h5 (contract names first, the rest is ours):
    /rubbers/<c>               attrs C10_pa C20_pa C30_pa D1_per_pa density_kg_m3 (solver-ready:
                               instantaneous constants), model, hyperelastic_moduli, g_inf,
                               mu0_pa, K0_pa, rms_error_pa, max_error_pa, drucker_stable, ...
                               datasets prony_g prony_tau_s, prony_g_stderr, prony_tau_stderr_s,
                               stderr_pa (of C10..C30), tan_delta/{frequency_hz,tan_delta,storage_ratio},
                               temperature_c (the running temperature its losses are at; NaN: not
                               stated), temperature_source
    DMA rubbers also:          attrs tref_c wlf_c1 wlf_c2 (NaN when the law is a polynomial),
                               shift_law, dma_mode, dma_modulus, dma_e0_pa, dma_e_inf_pa,
                               dma_{storage,loss}_{rms,max}_rel_error, shift_rms_decades, ...;
                               shift/{temperature_c, log10_aT, polynomial, pair_mismatch_decades},
                               data/dma/{temperature_c, frequency_hz, storage_modulus_pa,
                               loss_modulus_pa, sweep, reduced_frequency_hz, fitted},
                               tan_delta_vs_temperature/{temperature_c, tan_delta_10hz, measured_*}
    /rubbers/<c>/drucker/<mode>          (k,2) unstable stretch intervals of the run's model
    /rubbers/<c>/data/<mode>/{stretch,nominal_stress_pa}, /data/relaxation/{time_s,normalized_stress}
    /rubbers/<c>/models/<model>          every fitted model, constants as fitted (attrs in SI,
                               datasets params/stderr/param_names), errors per mode, drucker/<mode>
    /reinforcements/<layer>    attrs: the config keys + cord_modulus_pa, cord_area_m2, spacing_m,
                               angle_rad, EA_per_s_n_per_m, area_density_kg_m2, wave_speed_m_s
    /rayleigh                  attrs alpha_per_s, beta_s, source
"""

from __future__ import annotations

import logging
from dataclasses import dataclass, field
from pathlib import Path

import h5py
import numpy as np

from ..config import Config, ConfigError
from . import cords, dma, drucker, prony, prony_dma, rayleigh
from .data import Curve, Relaxation, read_curve, read_relaxation
from .fit import FitResult, fit
from .hyperelastic import MODES
from .schema import RubberCfg

log = logging.getLogger("tirerr")

CSV_KEYS = ("uniaxial_csv", "equibiaxial_csv", "pure_shear_csv", "relaxation_csv", "dma_csv")
TAN_DELTA_HZ = np.geomspace(0.01, 1e4, 121)
REPORT_HZ = (10.0, 20.0, 50.0, 100.0)
DRUCKER_CRITERION = "dP/dlambda > 0 along uniaxial, equibiaxial and pure-shear paths"


def data_files(cfg: Config) -> list[Path]:
    """Every test-data CSV the stage reads (their contents enter the inputs hash)."""
    out = []
    for name, rc in cfg.materials.rubbers.items():
        for key in CSV_KEYS:
            v = getattr(rc, key)
            if not v:
                continue
            p = Path(v)
            if not p.is_file():
                raise ConfigError(f"materials.rubbers.{name}.{key}: data file not found: {p}")
            out.append(p)
    return out


@dataclass
class DmaResult:
    master: dma.MasterCurve
    fit: prony_dma.DmaPronyFit
    fitted: np.ndarray  # rows inside dma_fit_window_hz at the running temperature


@dataclass
class RubberResult:
    name: str
    cfg: RubberCfg
    curves: dict[str, Curve]
    relaxation: Relaxation | None
    main: FitResult
    models: dict[str, FitResult]
    prony: prony.PronyFit
    constants_pa: dict[str, float] = field(default_factory=dict)  # solver-ready C10/C20/C30/D1
    temperature_c: float = np.nan  # the temperature the Prony series is at (NaN: not stated)
    temperature_source: str = ""
    dma: DmaResult | None = None


def relaxation_temperature(name: str, rc: RubberCfg, t_run: float | None) -> tuple[float, str]:
    """The temperature a relaxation rubber's Prony series is at. A relaxation test comes with no
    shift law, so a running temperature other than the test's is refused (PHYSICS §1.5)."""
    td = rc.relaxation_temperature_c
    if t_run is None:
        return (np.nan, "not stated (the relaxation data's)") if td is None else (float(td), "relaxation data")
    if td is None or abs(td - t_run) > dma.T_MATCH_K:
        at = "states no temperature (relaxation_temperature_c)" if td is None else f"is at {td:g} °C"
        raise ConfigError(
            f"materials.temperature_c is {t_run:g} °C but materials.rubbers.{name}.relaxation_csv {at}, and a "
            "relaxation test carries no shift law: give that rubber a dma_csv, or leave temperature_c out"
        )
    return float(t_run), "materials.temperature_c"


def fit_dma(name: str, rc: RubberCfg, t_run: float | None) -> tuple[DmaResult, float, str]:
    d = dma.read_dma(rc.dma_csv, rc.dma_mode)
    where = f"materials.rubbers.{name}"
    if t_run is not None:
        t, src = float(t_run), "materials.temperature_c"
    elif rc.tref_c is not None:
        t, src = float(rc.tref_c), "tref_c (no materials.temperature_c)"
    elif d.sweep_temperature_c.size == 1:
        t, src = float(d.sweep_temperature_c[0]), "the DMA's one temperature"
    else:
        raise ConfigError(
            f"materials.temperature_c: not given, and {rc.dma_csv} has sweeps at {d.sweep_temperature_c.size} "
            "temperatures; state the tyre's running temperature (or the rubber's tref_c)"
        )
    mc = dma.build(d, t, rc.tref_c, rc.shift_law, rc.shift_tolerance_decades, where)
    fr = mc.reduced_frequency_hz
    win = rc.dma_fit_window_hz
    m = np.ones(fr.size, bool) if win is None else (fr >= win[0]) & (fr <= win[1])
    if m.sum() < 5:
        raise ConfigError(
            f"{rc.dma_csv}: {int(m.sum())} point(s) of the master curve at {t:g} °C lie inside "
            f"{where}.dma_fit_window_hz {list(win)} Hz; at least 5 needed (widen the window or measure more)"
        )
    fit = prony_dma.fit(fr[m], d.storage_mpa[m], d.loss_mpa[m], rc.prony_terms,
                        rel_tol=rc.prony_rel_tolerance, abs_tol=rc.prony_abs_tolerance)
    log.info("%s: DMA master curve (%s), %s; fit RMS error %s' %.2g %%, %s'' %.2g %% over %d points",
             name, mc.law.describe(), f"{t:g} °C", d.modulus, 100 * fit.storage_rms_rel, d.modulus,
             100 * fit.loss_rms_rel, fit.n_points)
    return DmaResult(mc, fit, m), t, src


def fit_rubber(name: str, rc: RubberCfg, t_run: float | None = None) -> RubberResult:
    curves = {"uniaxial": read_curve(rc.uniaxial_csv, "uniaxial")}
    for m in ("equibiaxial", "pure_shear"):
        v = getattr(rc, f"{m}_csv")
        if v:
            curves[m] = read_curve(v, m)
    relax, dres = None, None
    if rc.relaxation_csv is not None:
        t_c, t_src = relaxation_temperature(name, rc, t_run)
        relax = read_relaxation(rc.relaxation_csv)
    else:
        dres, t_c, t_src = fit_dma(name, rc, t_run)
    modes = tuple(rc.fitted_modes())
    weights = dict(rc.mode_weights)
    names = [rc.hyperelastic_model] + [m for m in rc.compare_models if m != rc.hyperelastic_model]
    models: dict[str, FitResult] = {}
    for mname in names:
        try:
            models[mname] = fit(mname, curves, modes, weights, rc.max_strain, tuple(rc.drucker_stretch_range))
        except ValueError as exc:
            if mname == rc.hyperelastic_model:
                src = ", ".join(str(curves[m].path) for m in modes)
                raise ConfigError(f"{src}: cannot fit {mname} ({exc}); give more data points") from None
            log.info("%s: %s not fitted for comparison: %s", name, mname, exc)
            continue
        f = models[mname]
        if not f.stable:
            log.warning(
                "%s: %s fit is Drucker-unstable (dP/dλ ≤ 0) at %s (checked λ %.3g-%.3g)",
                name, f.model.label, drucker.describe(f.drucker), *rc.drucker_stretch_range,
            )
    main = models[rc.hyperelastic_model]
    p = np.zeros(3)
    p[: main.params.size] = main.params  # neo-Hooke: C20 = C30 = 0
    if not p[0] > 0:
        raise ConfigError(
            f"{rc.uniaxial_csv}: the {main.model.label} fit gives C10 = {p[0]:.4g} MPa; the initial "
            "shear modulus 2 C10 must be positive (check the stress column's sign and units, MPa)"
        )
    if relax is not None:
        pf = prony.fit(
            relax.time_s, relax.g, rc.prony_terms, rel_tol=rc.prony_rel_tolerance, abs_tol=rc.prony_abs_tolerance
        )
    else:
        pf = dres.fit.prony
    # The solver's S0 is the instantaneous elastic stress (PHYSICS §1.2: long-term = g∞ S0_dev).
    scale = 1.0 / pf.g_inf if rc.hyperelastic_moduli == "long_term" else 1.0
    if pf.g_inf < 0.05:
        log.warning("%s: the Prony series leaves only g∞ = %.3g of the modulus at long times", name, pf.g_inf)
    c_pa = p * 1e6 * scale
    mu0 = 2.0 * c_pa[0]
    k0 = rc.bulk_to_shear_ratio * mu0
    res = RubberResult(name, rc, curves, relax, main, models, pf, temperature_c=t_c, temperature_source=t_src, dma=dres)
    res.constants_pa = {"C10_pa": c_pa[0], "C20_pa": c_pa[1], "C30_pa": c_pa[2], "D1_per_pa": 2.0 / k0,
                        "mu0_pa": mu0, "K0_pa": k0, "moduli_scale": scale}
    log.info("%s: %s", name, main.summary())
    log.info(
        "%s: Prony %d terms, RMS %.2g, g∞ %.3f; tan δ %s at %s Hz", name, pf.g.size, pf.rms, pf.g_inf,
        " ".join(f"{v:.3f}" for v in pf.tan_delta(np.array(REPORT_HZ))), "/".join(f"{f:g}" for f in REPORT_HZ),
    )
    return res


def _str_array(xs) -> np.ndarray:
    return np.array([str(x) for x in xs], dtype=h5py.string_dtype())


def _write_fit(g: h5py.Group, f: FitResult) -> None:
    g.attrs["label"] = f.model.label
    for k, v in f.params_si().items():
        g.attrs[k] = v
    g.create_dataset("param_names", data=_str_array(f.model.si_names()))
    g.create_dataset("params", data=np.array(list(f.params_si().values())))
    g.create_dataset("stderr", data=f.stderr_si())
    g.attrs["fitted_modes"] = ",".join(f.fitted_modes)
    g.attrs["n_points"] = f.n_points
    g.attrs["rms_error_pa"] = f.rms_mpa * 1e6
    g.attrs["max_error_pa"] = f.max_err_mpa * 1e6
    for m, (rms, mx, _n) in f.mode_errors.items():
        g.attrs[f"rms_error_pa_{m}"] = rms * 1e6
        g.attrs[f"max_error_pa_{m}"] = mx * 1e6
    g.attrs["mu0_pa"] = f.model.initial_shear_modulus(f.params) * 1e6
    _write_drucker(g, f)


def _write_drucker(g: h5py.Group, f: FitResult) -> None:
    g.attrs["drucker_stable"] = bool(f.stable)
    g.attrs["drucker_unstable"] = drucker.describe(f.drucker)
    g.attrs["drucker_criterion"] = DRUCKER_CRITERION
    g.attrs["drucker_stretch_range"] = np.array(f.stretch_range, float)
    dg = g.create_group("drucker")
    for m in MODES:
        dg.create_dataset(m, data=drucker.to_array(f.drucker.get(m, [])))


def write_rubber(g: h5py.Group, r: RubberResult) -> None:
    rc, pf, c = r.cfg, r.prony, r.constants_pa
    for k in ("C10_pa", "C20_pa", "C30_pa", "D1_per_pa", "mu0_pa", "K0_pa"):
        g.attrs[k] = float(c[k])
    g.attrs["density_kg_m3"] = rc.density_kg_m3
    g.attrs["bulk_to_shear_ratio"] = rc.bulk_to_shear_ratio
    g.attrs["model"] = rc.hyperelastic_model
    g.attrs["hyperelastic_moduli"] = rc.hyperelastic_moduli
    g.attrs["moduli_scale"] = float(c["moduli_scale"])  # C_artefact = moduli_scale · C_fitted
    g.attrs["g_inf"] = pf.g_inf
    g.attrs["uniaxial_csv"] = str(rc.uniaxial_csv)
    g.attrs["relaxation_csv"] = str(rc.relaxation_csv or "")
    g.attrs["temperature_c"] = float(r.temperature_c)
    g.attrs["temperature_source"] = r.temperature_source
    f = r.main
    se = np.zeros(3)
    se[: f.stderr.size] = f.stderr
    g.create_dataset("stderr_pa", data=se * 1e6 * c["moduli_scale"])
    g.attrs["fitted_modes"] = ",".join(f.fitted_modes)
    g.attrs["rms_error_pa"] = f.rms_mpa * 1e6
    g.attrs["max_error_pa"] = f.max_err_mpa * 1e6
    _write_drucker(g, f)
    g.create_dataset("prony_g", data=pf.g)
    g.create_dataset("prony_tau_s", data=pf.tau_s)
    g.create_dataset("prony_g_stderr", data=pf.stderr)
    g.create_dataset("prony_tau_stderr_s", data=pf.tau_stderr_s)
    g.attrs["prony_rms"] = pf.rms
    g.attrs["prony_max_error"] = pf.max_err
    g.attrs["prony_rms_all_terms"] = pf.rms_all_terms
    g.attrs["prony_candidates"] = pf.n_candidates
    td = g.create_group("tan_delta")
    gp, gpp = prony.moduli(TAN_DELTA_HZ, pf.g, pf.tau_s)
    td.create_dataset("frequency_hz", data=TAN_DELTA_HZ)
    td.create_dataset("tan_delta", data=gpp / gp)
    td.create_dataset("storage_ratio", data=gp)  # G'(f)/G0
    for fhz in REPORT_HZ:
        g.attrs[f"tan_delta_{fhz:g}hz"] = float(pf.tan_delta(np.array([fhz]))[0])
    dg = g.create_group("data")
    for m, cv in r.curves.items():
        d = dg.create_group(m)
        d.create_dataset("stretch", data=cv.stretch)
        d.create_dataset("nominal_stress_pa", data=cv.stress_mpa * 1e6)
        d.attrs["file"] = str(cv.path)
    if r.relaxation is not None:
        d = dg.create_group("relaxation")
        d.create_dataset("time_s", data=r.relaxation.time_s)
        d.create_dataset("normalized_stress", data=r.relaxation.g)
        d.attrs["file"] = str(r.relaxation.path)
    if r.dma is not None:
        write_dma(g, r.dma)
    g.attrs["max_strain"] = np.nan if rc.max_strain is None else rc.max_strain
    mg = g.create_group("models")
    for name, fr in r.models.items():
        _write_fit(mg.create_group(name), fr)


TAN_DELTA_T_HZ = 10.0  # the report's tan δ against temperature (PHYSICS §1.5: 10-100 Hz)


def write_dma(g: h5py.Group, dr: DmaResult) -> None:
    """The master curve, shift law and fit errors of a DMA rubber (module docstring)."""
    mc, fit, d = dr.master, dr.fit, dr.master.data
    law = mc.law
    g.attrs["tref_c"] = law.tref_c
    g.attrs["wlf_c1"] = law.wlf_c1
    g.attrs["wlf_c2"] = law.wlf_c2
    g.attrs["shift_law"] = law.law
    g.attrs["shift_law_text"] = law.describe()
    g.attrs["shift_rms_decades"] = law.rms_decades
    g.attrs["shift_rms_wlf_decades"] = law.rms_wlf
    g.attrs["shift_rms_polynomial_decades"] = law.rms_polynomial
    g.attrs["log10_aT_run"] = mc.log10_aT_run
    g.attrs["temperature_extrapolated"] = mc.extrapolated
    g.attrs["dma_csv"] = str(d.path)
    g.attrs["dma_mode"] = d.mode
    g.attrs["dma_modulus"] = d.modulus
    g.attrs["dma_e0_pa"] = fit.e0_mpa * 1e6
    g.attrs["dma_e_inf_pa"] = fit.e_inf_mpa * 1e6
    g.attrs["dma_fit_points"] = fit.n_points
    for k in ("storage_rms_rel", "storage_max_rel", "loss_rms_rel", "loss_max_rel"):
        kind, stat, _ = k.split("_")
        g.attrs[f"dma_{kind}_{stat}_rel_error"] = getattr(fit, k)
    sg = g.create_group("shift")
    sg.create_dataset("temperature_c", data=d.sweep_temperature_c)
    sg.create_dataset("log10_aT", data=mc.sweep_log10_aT)
    sg.create_dataset("pair_mismatch_decades", data=mc.pair_mismatch)
    sg.create_dataset("polynomial", data=np.asarray(law.poly if law.poly is not None else [], float))
    dd = g["data"].create_group("dma") if "data" in g else g.create_group("data/dma")
    dd.attrs["file"] = str(d.path)
    dd.create_dataset("temperature_c", data=d.temperature_c)
    dd.create_dataset("frequency_hz", data=d.frequency_hz)
    dd.create_dataset("storage_modulus_pa", data=d.storage_mpa * 1e6)
    dd.create_dataset("loss_modulus_pa", data=d.loss_mpa * 1e6)
    dd.create_dataset("sweep", data=d.sweep)
    dd.create_dataset("reduced_frequency_hz", data=mc.reduced_frequency_hz)
    dd.create_dataset("fitted", data=dr.fitted)
    # tan δ at 10 Hz against temperature: the model (the fitted series moved by the shift law)
    # only where 10 Hz maps inside the fitted reduced-frequency range; the data per sweep.
    tg = g.create_group("tan_delta_vs_temperature")
    ts = d.sweep_temperature_c
    tt = np.unique(np.r_[np.linspace(ts.min(), ts.max(), 61), mc.temperature_c])
    shift = law(tt) - mc.log10_aT_run  # log10 of τ(T)/τ(T_run)
    fr = TAN_DELTA_T_HZ * 10.0**shift
    frf = mc.reduced_frequency_hz[dr.fitted]
    ok = (fr >= frf.min()) & (fr <= frf.max())
    td = np.array([prony.tan_delta(np.array([TAN_DELTA_T_HZ]), fit.prony.g, fit.prony.tau_s * 10.0**s)[0] for s in shift])
    tg.attrs["frequency_hz"] = TAN_DELTA_T_HZ
    tg.create_dataset("temperature_c", data=tt[ok])
    tg.create_dataset("tan_delta_10hz", data=td[ok])
    mt, mtd = dma.measured_tan_delta_at(d, TAN_DELTA_T_HZ)
    tg.create_dataset("measured_temperature_c", data=mt)
    tg.create_dataset("measured_tan_delta_10hz", data=mtd)


def run(ctx) -> None:
    cfg: Config = ctx.cfg
    mat = cfg.materials
    results = [fit_rubber(name, rc, mat.temperature_c) for name, rc in mat.rubbers.items()]
    alpha, beta, how = rayleigh.coefficients(mat.rayleigh)
    with ctx.open_artefact() as f:
        f.attrs["drucker_criterion"] = DRUCKER_CRITERION
        f.attrs["temperature_c"] = np.nan if mat.temperature_c is None else float(mat.temperature_c)
        rg = f.create_group("rubbers")
        for r in results:
            write_rubber(rg.create_group(r.name), r)
        cg = f.create_group("reinforcements")
        for name, cc in mat.reinforcements.items():
            g = cg.create_group(name)
            for k, v in cc.model_dump().items():
                g.attrs[k] = v
            for k, v in cords.derived(cc).items():
                g.attrs[k] = v
        ray = f.create_group("rayleigh")
        ray.attrs["alpha_per_s"] = alpha
        ray.attrs["beta_s"] = beta
        ray.attrs["source"] = how
        if mat.rayleigh.damping_ratio is not None:
            ray.attrs["damping_ratio"] = mat.rayleigh.damping_ratio
            ray.attrs["frequencies_hz"] = np.array(mat.rayleigh.frequencies_hz, float)
