"""fit-materials end to end through the CLI, the artefact's contract names, Rayleigh damping,
cords, the report section, and the shipped data's provenance."""

import math
from pathlib import Path

import h5py
import numpy as np
import pytest
from materials_helpers import ROOT
from typer.testing import CliRunner

from tirerr_cli.cli import app
from tirerr_cli.config import load_config
from tirerr_cli.materials import prony, rayleigh
from tirerr_cli.stages import BY_NAME, compute_inputs_hash

DEFAULT = ROOT / "configs" / "materials_default.yaml"
RUBBERS = ("tread", "sidewall", "apex", "inner_liner")
LAYERS = ("belt_1", "belt_2", "cap_ply", "carcass", "bead")


@pytest.fixture(scope="module")
def default_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("mat")
    res = CliRunner().invoke(app, ["fit-materials", str(DEFAULT), "--out", str(out)])
    assert res.exit_code == 0, res.output
    return out


def test_artefact_has_contract_names(default_run):
    with h5py.File(default_run / "materials.h5", "r") as f:
        for k in ("tirerr_version", "stage", "created_utc", "inputs_sha256"):
            assert k in f.attrs
        assert f.attrs["stage"] == "fit-materials"
        assert "config_yaml" in f
        assert set(f["rubbers"]) == set(RUBBERS)
        for c in RUBBERS:
            g = f["rubbers"][c]
            for k in ("C10_pa", "C20_pa", "C30_pa", "D1_per_pa", "density_kg_m3"):
                assert np.isfinite(g.attrs[k]), (c, k)
            g_, tau = g["prony_g"][()], g["prony_tau_s"][()]
            assert g_.shape == tau.shape and g_.size >= 1
            assert np.all(g_ >= 0) and g_.sum() < 1 and np.all(tau > 0)
            assert "models/yeoh" in g and "models/ogden3" in g
        assert set(f["reinforcements"]) == set(LAYERS)
        for k in ("cord_modulus_gpa", "cord_area_mm2", "spacing_mm", "angle_deg", "density_kg_m3",
                  "EA_per_s_n_per_m", "area_density_kg_m2"):
            assert k in f["reinforcements/belt_1"].attrs
        assert "alpha_per_s" in f["rayleigh"].attrs and "beta_s" in f["rayleigh"].attrs


def test_constants_follow_physics(default_run):
    """D1 = 2/K0, K0 = ratio · 2 C10 (PHYSICS §1.1); long-term fits scaled by 1/g∞ (§1.2)."""
    cfg = load_config(DEFAULT)
    with h5py.File(default_run / "materials.h5", "r") as f:
        for c in RUBBERS:
            a = f["rubbers"][c].attrs
            ratio = cfg.materials.rubbers[c].bulk_to_shear_ratio
            assert a["D1_per_pa"] == pytest.approx(2.0 / (ratio * 2.0 * a["C10_pa"]), rel=1e-12)
            g_inf = 1.0 - f["rubbers"][c]["prony_g"][()].sum()
            assert a["g_inf"] == pytest.approx(g_inf, rel=1e-12)
            fitted = f["rubbers"][c]["models/yeoh"].attrs["C10_pa"]
            assert a["C10_pa"] == pytest.approx(fitted / g_inf, rel=1e-12)
            assert a["density_kg_m3"] == cfg.materials.rubbers[c].density_kg_m3
            assert a["drucker_stable"]


def test_compound_constants_recovered_and_ordered(default_run, load_script):
    """The shipped compound curves come from known long-term Yeoh constants
    (scripts/make_compounds.py); 0.5 % noise on 41 points must give them back closely, and
    the apex must be the stiffest rubber, the sidewall softer than the tread."""
    mc = load_script("make_compounds")
    with h5py.File(default_run / "materials.h5", "r") as f:
        c10 = {}
        for c in RUBBERS:
            y = f["rubbers"][c]["models/yeoh"]
            true = mc.COMPOUNDS[c][0]
            assert y.attrs["C10_pa"] == pytest.approx(true[0] * 1e6, rel=0.02), c
            c10[c] = y.attrs["C10_pa"]
            # the fit's error is at the noise level (sd 0.5 % + 2 kPa)
            assert y.attrs["rms_error_pa"] < 0.02e6
        assert c10["apex"] > 2 * c10["tread"] > 2 * c10["sidewall"]


def test_tan_delta_in_rolling_band(default_run):
    with h5py.File(default_run / "materials.h5", "r") as f:
        td = {c: f["rubbers"][c].attrs["tan_delta_10hz"] for c in RUBBERS}
        g = f["rubbers/tread"]
        f_hz = g["tan_delta/frequency_hz"][()]
        np.testing.assert_allclose(g["tan_delta/tan_delta"][()], prony.tan_delta(f_hz, g["prony_g"][()], g["prony_tau_s"][()]))
    assert 0.1 <= td["tread"] <= 0.2  # passenger tread, the brief's band
    assert td["sidewall"] < td["tread"]


def test_cord_derived_quantities(default_run):
    with h5py.File(default_run / "materials.h5", "r") as f:
        a = f["reinforcements/belt_1"].attrs
        E, A, s = a["cord_modulus_gpa"] * 1e9, a["cord_area_mm2"] * 1e-6, a["spacing_mm"] * 1e-3
        assert a["EA_per_s_n_per_m"] == pytest.approx(E * A / s, rel=1e-12)
        assert a["area_density_kg_m2"] == pytest.approx(a["density_kg_m3"] * A / s, rel=1e-12)
        assert f["reinforcements/belt_2"].attrs["angle_deg"] == -a["angle_deg"]
        assert f["reinforcements/carcass"].attrs["angle_deg"] == 90


def test_rayleigh_from_two_frequencies_matches_zeta(tmp_path):
    zeta, f1, f2 = 0.03, 8.0, 120.0
    res = CliRunner().invoke(app, [
        "fit-materials", str(DEFAULT), "--out", str(tmp_path),
        "--set", "materials.rubbers={}",
        "--set", f"materials.rayleigh={{damping_ratio: {zeta}, frequencies_hz: [{f1}, {f2}]}}",
    ])
    assert res.exit_code == 0, res.output
    with h5py.File(tmp_path / "materials.h5", "r") as f:
        a = f["rayleigh"].attrs
        al, be = a["alpha_per_s"], a["beta_s"]
    for fq in (f1, f2):
        w = 2 * math.pi * fq
        assert al / (2 * w) + be * w / 2 == pytest.approx(zeta, rel=1e-12)
    assert rayleigh.damping_ratio(al, be, math.sqrt(f1 * f2)) < zeta  # dips between them


def test_rayleigh_both_forms_is_an_error(tmp_path):
    res = CliRunner().invoke(app, [
        "fit-materials", str(DEFAULT), "--out", str(tmp_path),
        "--set", "materials.rayleigh.damping_ratio=0.02",
    ])
    assert res.exit_code == 2
    assert "materials.rayleigh" in res.output


def test_run_model_must_be_solver_form(tmp_path):
    res = CliRunner().invoke(app, [
        "fit-materials", str(DEFAULT), "--out", str(tmp_path),
        "--set", "materials.rubbers.tread.hyperelastic_model=ogden2",
    ])
    assert res.exit_code == 2
    assert "materials.rubbers.tread.hyperelastic_model" in res.output


def test_data_files_enter_inputs_hash(tmp_path):
    cfg = load_config(DEFAULT)
    stage = BY_NAME["fit-materials"]
    h0 = compute_inputs_hash(cfg, stage, tmp_path)
    src = Path(cfg.materials.rubbers["tread"].relaxation_csv)
    copy = tmp_path / "relax.csv"
    copy.write_text(src.read_text().replace("0.93246", "0.93247"))
    cfg2 = load_config(DEFAULT, [f"materials.rubbers.tread.relaxation_csv={copy}"])
    assert compute_inputs_hash(cfg2, stage, tmp_path) != h0


def test_treloar_config_and_report(tmp_path):
    """configs/treloar.yaml: tread uses Treloar's curves, fitted in uniaxial only, and the report
    renders its Tables 1-2 and Figs 2-3 analogues."""
    cfg_path = ROOT / "configs" / "treloar.yaml"
    r = CliRunner().invoke(app, ["fit-materials", str(cfg_path), "--out", str(tmp_path)])
    assert r.exit_code == 0, r.output
    with h5py.File(tmp_path / "materials.h5", "r") as f:
        g = f["rubbers/tread"]
        assert g.attrs["fitted_modes"] == "uniaxial"
        y = g["models/yeoh"].attrs
        assert y["C10_pa"] == pytest.approx(0.1755e6, rel=2e-3)
        assert "rms_error_pa_equibiaxial" in y and "rms_error_pa_pure_shear" in y
        assert set(g["data"]) == {"uniaxial", "equibiaxial", "pure_shear", "relaxation"}
    from tirerr_cli.materials.report import section

    secs = section(load_config(cfg_path), tmp_path, tmp_path)
    assert [s.title for s in secs][:2] == ["Materials: hyperelastic fits (Yeoh, P 1)",
                                           "Materials: viscoelasticity (Prony series, P 2)"]
    for s in secs:
        for png, _ in s.figures:
            assert (tmp_path / png).stat().st_size > 10_000
    assert "C10 [MPa]" in secs[0].html and "τ_i [s]" in secs[1].html and "EA/s" in secs[2].html


def test_report_section_absent_without_artefact(tmp_path):
    from tirerr_cli.materials.report import section

    assert section(load_config(DEFAULT), tmp_path, tmp_path) is None


def test_shipped_compounds_are_reproduced_by_the_script(tmp_path, load_script):
    """The files in tirerr_cli/data/compounds are exactly what the script writes (seeded)."""
    mc = load_script("make_compounds")
    mc.make(tmp_path, 2016)
    mc.make_dma(tmp_path, 2036)  # the DMA sweeps (issue 36), the script's --dma default seed
    shipped = ROOT / "tirerr_cli" / "data" / "compounds"
    names = sorted(p.name for p in tmp_path.glob("*.csv"))
    assert names == sorted(p.name for p in shipped.glob("*.csv"))
    for n in names:
        assert (tmp_path / n).read_text() == (shipped / n).read_text(), n


def test_treloar_copies_match_shared_data():
    shared = ROOT.parent / "shared" / "data"
    if not shared.is_dir():
        pytest.skip("no ../shared/data here")
    for p in shared.glob("treloar1944_*.csv"):
        assert (ROOT / "tirerr_cli" / "data" / p.name).read_text() == p.read_text()


def test_neo_hooke_run_model_and_instantaneous_moduli(tmp_path):
    comp = ROOT / "tirerr_cli" / "data" / "compounds"
    cfg = tmp_path / "nh.yaml"
    cfg.write_text(
        "materials:\n  rubbers:\n    tread:\n"
        f"      uniaxial_csv: {comp / 'tread_uniaxial.csv'}\n      relaxation_csv: {comp / 'tread_relaxation.csv'}\n"
        "      hyperelastic_model: neo_hooke\n      hyperelastic_moduli: instantaneous\n"
        "      compare_models: [yeoh]\n      prony_terms: 3\n"
    )
    r = CliRunner().invoke(app, ["fit-materials", str(cfg), "--out", str(tmp_path / "o")])
    assert r.exit_code == 0, r.output
    with h5py.File(tmp_path / "o" / "materials.h5", "r") as f:
        g = f["rubbers/tread"]
        assert g.attrs["C20_pa"] == 0 and g.attrs["C30_pa"] == 0
        assert g.attrs["C10_pa"] == g["models/neo_hooke"].attrs["C10_pa"]  # no g∞ scaling
        assert set(g["models"]) == {"neo_hooke", "yeoh"}
        assert g["prony_g"].shape == (3,)
        # Neo-Hooke's single constant, fitted to the same curve, sits near Yeoh's C10
        assert g.attrs["C10_pa"] == pytest.approx(g["models/yeoh"].attrs["C10_pa"], rel=0.25)
