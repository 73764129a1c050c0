"""Stage fit-materials: CONFIG -> RUN/materials.h5 (CONTRACT: Artefacts; PHYSICS §1).

For every rubber, as the paper does (P 1, P 2; its Figs 2-3):
- fit the run's hyperelastic model (Yeoh by default) to the uniaxial test (and to equibiaxial
  / pure-shear tests when given and listed in fit_modes), plus the comparison models on the
  same data, each with standard errors, RMS / max error and a Drucker check;
- fit a Prony series to the normalised relaxation test;
- D1 from the bulk/shear ratio: μ0 = 2 C10, K0 = ratio · μ0, D1 = 2 / K0.
Cord layers and Rayleigh damping are carried through with their derived SI quantities.

Layout of materials.h5 (contract names first, the rest is ours):
    /rubbers/<c>               attrs C10_pa C20_pa C30_pa D1_per_pa density_kg_m3 (solver-ready:
                               instantaneous constants), model, hyperelastic_moduli, g_inf,
                               mu0_pa, K0_pa, rms_error_pa, max_error_pa, drucker_stable, ...
                               datasets prony_g prony_tau_s, prony_g_stderr, prony_tau_stderr_s,
                               stderr_pa (of C10..C30), tan_delta/{frequency_hz,tan_delta,storage_ratio}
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
from . import cords, drucker, prony, rayleigh
from .data import Curve, Relaxation, read_curve, read_relaxation
from .fit import FitResult, fit
from .hyperelastic import MODES
from .schema import RubberCfg

log = logging.getLogger("tirerr")

CSV_KEYS = ("uniaxial_csv", "equibiaxial_csv", "pure_shear_csv", "relaxation_csv")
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
class RubberResult:
    name: str
    cfg: RubberCfg
    curves: dict[str, Curve]
    relaxation: Relaxation
    main: FitResult
    models: dict[str, FitResult]
    prony: prony.PronyFit
    constants_pa: dict[str, float] = field(default_factory=dict)  # solver-ready C10/C20/C30/D1


def fit_rubber(name: str, rc: RubberCfg) -> RubberResult:
    curves = {"uniaxial": read_curve(rc.uniaxial_csv, "uniaxial")}
    for m in ("equibiaxial", "pure_shear"):
        v = getattr(rc, f"{m}_csv")
        if v:
            curves[m] = read_curve(v, m)
    relax = read_relaxation(rc.relaxation_csv)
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
    pf = prony.fit(
        relax.time_s, relax.g, rc.prony_terms, rel_tol=rc.prony_rel_tolerance, abs_tol=rc.prony_abs_tolerance
    )
    # The solver's S0 is the instantaneous elastic stress (PHYSICS §1.2: long-term = g∞ S0_dev).
    scale = 1.0 / pf.g_inf if rc.hyperelastic_moduli == "long_term" else 1.0
    if pf.g_inf < 0.05:
        log.warning("%s: the Prony series leaves only g∞ = %.3g of the modulus at long times", name, pf.g_inf)
    c_pa = p * 1e6 * scale
    mu0 = 2.0 * c_pa[0]
    k0 = rc.bulk_to_shear_ratio * mu0
    res = RubberResult(name, rc, curves, relax, main, models, pf)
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
    g.attrs["relaxation_csv"] = str(rc.relaxation_csv)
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
    d = dg.create_group("relaxation")
    d.create_dataset("time_s", data=r.relaxation.time_s)
    d.create_dataset("normalized_stress", data=r.relaxation.g)
    d.attrs["file"] = str(r.relaxation.path)
    g.attrs["max_strain"] = np.nan if rc.max_strain is None else rc.max_strain
    mg = g.create_group("models")
    for name, fr in r.models.items():
        _write_fit(mg.create_group(name), fr)


def run(ctx) -> None:
    cfg: Config = ctx.cfg
    mat = cfg.materials
    results = [fit_rubber(name, rc) for name, rc in mat.rubbers.items()]
    alpha, beta, how = rayleigh.coefficients(mat.rayleigh)
    with ctx.open_artefact() as f:
        f.attrs["drucker_criterion"] = DRUCKER_CRITERION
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
