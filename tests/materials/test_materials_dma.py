"""DMA input (issue 36; PHYSICS §1.5): a known Prony series and WLF shift recovered from DMA
points made from them (the points computed here from the generalized Maxwell formulas and the
WLF law, independently of tirerr's code), the running temperature, the artefact names, the bad
inputs (one line, exit 2), and the relaxation path unchanged."""

import sys

import h5py
import numpy as np
import pytest
import yaml
from materials_helpers import DATA, ROOT
from typer.testing import CliRunner

from tirerr_cli.cli import app
from tirerr_cli.config import ConfigError, load_config, section
from tirerr_cli.materials import dma, prony
from tirerr_cli.materials.schema import NEW_MATERIALS_DEFAULTS, NEW_RUBBER_DEFAULTS
from tirerr_cli.materials.stage import fit_rubber

COMP = DATA / "compounds"
# The known series: the shipped tread compound's (scripts/make_compounds.py), E0 10 MPa, and a
# WLF law at 60 °C (universal constants at T_g = -25 °C rewritten at 60 °C).
G = np.array([0.04, 0.08, 0.13, 0.13, 0.08, 0.04, 0.025, 0.02, 0.015])
TAU = np.array([3e-5, 3e-4, 2e-3, 1e-2, 5e-2, 3e-1, 3.0, 30.0, 300.0])
E0, C1, C2, TREF = 10.0, 6.59, 136.6, 60.0
TEMPS = np.arange(20.0, 101.0, 10.0)
FREQ = np.geomspace(0.1, 100.0, 10)


def wlf_exact(t):
    return -C1 * (t - TREF) / (C2 + t - TREF)


def maxwell(f, tau_scale=1.0):
    """E', E'' of the known series (independent of tirerr_cli.materials.prony)."""
    w = 2 * np.pi * np.asarray(f, float)[:, None]
    wt = w * TAU * tau_scale
    return E0 * (1 - (G / (1 + wt**2)).sum(1)), E0 * (G * wt / (1 + wt**2)).sum(1)


def write_dma(path, temps=TEMPS, noise=None, seed=0, rows_edit=None):
    rng = np.random.default_rng(seed)
    lines = ["# test DMA sweeps", "temperature_c,frequency_hz,storage_modulus_mpa,loss_modulus_mpa"]
    for t in temps:
        e1, e2 = maxwell(FREQ * 10.0 ** wlf_exact(t))
        if noise:
            e1 = e1 * (1 + noise[0] * rng.normal(size=e1.size))
            e2 = e2 * (1 + noise[1] * rng.normal(size=e2.size))
        lines += [f"{float(t)!r},{float(f)!r},{float(a)!r},{float(b)!r}" for f, a, b in zip(FREQ, e1, e2)]
    if rows_edit:
        lines = rows_edit(lines)
    path.write_text("\n".join(lines) + "\n")
    return path


def write_config(tmp_path, rubber: dict, materials: dict | None = None):
    rc = {"uniaxial_csv": str(COMP / "tread_uniaxial.csv"), "compare_models": ["yeoh"], **rubber}
    cfg = {"name": "dma_test", "materials": {"rubbers": {"tread": rc}, **(materials or {})}}
    p = tmp_path / "cfg.yaml"
    p.write_text(yaml.safe_dump(cfg))
    return p


def fit_cli(cfg, out):
    return CliRunner().invoke(app, ["fit-materials", str(cfg), "--out", str(out)])


@pytest.fixture(scope="module")
def exact_run(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("dma_exact")
    csv = write_dma(tmp / "dma.csv")
    cfg = write_config(tmp, {"dma_csv": str(csv), "tref_c": TREF, "dma_fit_window_hz": [1e-3, 1e4]},
                       {"temperature_c": TREF})
    res = fit_cli(cfg, tmp / "run")
    assert res.exit_code == 0, res.output
    return tmp / "run" / "materials.h5"


def test_known_wlf_and_prony_recovered(exact_run):
    """Exact DMA points from the known series and law: C1, C2 within 1.5 %, the measured shift
    factors within 0.01 decade of the law, the g_i and τ_i inside the fitted window (τ ≤ 3 s:
    the window's lowest frequency, 1e-3 Hz, is τ = 160 s, where the 30 s and 300 s terms merge)
    within 0.002 and 3 %, tan δ at 10-100 Hz within 0.3 %, E' and E'' within 1 %."""
    with h5py.File(exact_run, "r") as f:
        g = f["rubbers/tread"]
        a = g.attrs
        assert f.attrs["temperature_c"] == TREF and a["temperature_c"] == TREF and a["tref_c"] == TREF
        assert a["shift_law"] == "wlf"
        assert a["wlf_c1"] == pytest.approx(C1, rel=0.015)
        assert a["wlf_c2"] == pytest.approx(C2, rel=0.015)
        np.testing.assert_allclose(g["shift/temperature_c"][()], TEMPS)
        np.testing.assert_allclose(g["shift/log10_aT"][()], wlf_exact(TEMPS), atol=0.01)
        pg, pt = g["prony_g"][()], g["prony_tau_s"][()]
        for gi, ti in zip(G[:7], TAU[:7]):
            j = int(np.argmin(np.abs(np.log(pt / ti))))
            assert pt[j] == pytest.approx(ti, rel=0.03), (ti, pt)
            assert pg[j] == pytest.approx(gi, abs=0.002), (ti, pg)
        assert a["dma_e0_pa"] == pytest.approx(E0 * 1e6, rel=0.005)
        for fhz in (10, 20, 50, 100):
            e1, e2 = maxwell([fhz])
            assert a[f"tan_delta_{fhz}hz"] == pytest.approx(e2[0] / e1[0], rel=0.003)
        assert a["dma_storage_rms_rel_error"] < 0.01 and a["dma_loss_rms_rel_error"] < 0.01
        assert a["dma_modulus"] == "E" and a["dma_mode"] == "tension"
        tv = g["tan_delta_vs_temperature"]
        assert tv["temperature_c"].size > 10 and tv["measured_temperature_c"].size == TEMPS.size


def test_running_temperature_moves_the_relaxation_times(tmp_path):
    """At 80 °C the series is the 60 °C one with every τ times a_T(80) (PHYSICS §1.5): tan δ
    at 10 Hz as the known series' with τ scaled by the exact law, within 0.5 %."""
    csv = write_dma(tmp_path / "dma.csv")
    cfg = write_config(tmp_path, {"dma_csv": str(csv)}, {"temperature_c": 80.0})
    r = fit_rubber("tread", load_config(cfg).materials.rubbers["tread"], 80.0)
    assert r.temperature_c == 80.0 and r.dma.master.law.tref_c == 80.0  # nearest measured
    for fhz in (10.0, 100.0):
        e1, e2 = maxwell([fhz], tau_scale=10.0 ** wlf_exact(80.0))
        assert prony.tan_delta(np.array([fhz]), r.prony.g, r.prony.tau_s)[0] == pytest.approx(e2[0] / e1[0], rel=0.005)
    # between measured temperatures (75 °C): the law's shift
    r75 = fit_rubber("tread", load_config(cfg).materials.rubbers["tread"], 75.0)
    e1, e2 = maxwell([10.0], tau_scale=10.0 ** wlf_exact(75.0))
    assert r75.dma.master.law.law == "wlf"
    assert prony.tan_delta(np.array([10.0]), r75.prony.g, r75.prony.tau_s)[0] == pytest.approx(e2[0] / e1[0], rel=0.01)


def test_noisy_sweeps_still_give_the_law(tmp_path):
    """The shipped example's noise (0.5 % on E', 1.5 % on E'', seeded): C1 and C2 within 10 %
    and tan δ at 10 Hz within 2 % - a DMA's own repeatability is ~1-2 %."""
    csv = write_dma(tmp_path / "dma.csv", noise=(0.005, 0.015), seed=7)
    cfg = write_config(tmp_path, {"dma_csv": str(csv), "tref_c": TREF}, {"temperature_c": TREF})
    r = fit_rubber("tread", load_config(cfg).materials.rubbers["tread"], TREF)
    law = r.dma.master.law
    assert law.law == "wlf"
    assert law.wlf_c1 == pytest.approx(C1, rel=0.10) and law.wlf_c2 == pytest.approx(C2, rel=0.10)
    e1, e2 = maxwell([10.0])
    assert r.prony.tan_delta(np.array([10.0]))[0] == pytest.approx(e2[0] / e1[0], rel=0.02)


def test_polynomial_where_wlf_does_not_fit(tmp_path, monkeypatch):
    """Sweeps shifted by a concave law, log10 a_T = -0.08 ΔT - 0.0008 ΔT² (WLF is convex in T
    for C1, C2 > 0, so it cannot follow): auto takes the polynomial, WLF's misfit over the
    tolerance, and the polynomial's coefficients come back within 5 %."""
    monkeypatch.setattr(sys.modules[__name__], "wlf_exact", lambda t: -0.08 * (t - TREF) - 0.0008 * (t - TREF) ** 2)
    csv = write_dma(tmp_path / "dma.csv")
    cfg = write_config(tmp_path, {"dma_csv": str(csv), "tref_c": TREF}, {"temperature_c": TREF})
    law = fit_rubber("tread", load_config(cfg).materials.rubbers["tread"], TREF).dma.master.law
    assert law.law == "polynomial" and law.rms_wlf > 0.1 and law.rms_polynomial < 0.01
    assert law.poly[0] == pytest.approx(-0.08, rel=0.05) and law.poly[1] == pytest.approx(-0.0008, rel=0.05)
    assert abs(law.poly[2]) < 1e-5 if law.poly.size > 2 else True


def test_one_temperature(tmp_path):
    csv = write_dma(tmp_path / "dma.csv", temps=[60.0])
    cfg = write_config(tmp_path, {"dma_csv": str(csv)})
    r = fit_rubber("tread", load_config(cfg).materials.rubbers["tread"], None)
    assert r.temperature_c == 60.0 and r.dma.master.law.law == "none"
    with pytest.raises(ConfigError, match="one temperature only"):
        fit_rubber("tread", load_config(cfg).materials.rubbers["tread"], 80.0)


def test_sweeps_grouped_by_temperature_within_a_kelvin():
    t = np.array([-49.96, -49.81, -50.0, -42.4, -42.5, 10.2, 9.9])
    sweep, means = dma.group_sweeps(t)
    assert list(sweep) == [0, 0, 0, 1, 1, 2, 2]
    np.testing.assert_allclose(means, [t[:3].mean(), t[3:5].mean(), t[5:].mean()])


def _one_line_exit_2(res, *needles):
    assert res.exit_code == 2, res.output
    text = res.output.strip()
    assert len(text.splitlines()) == 1 and "Traceback" not in text, text
    for n in needles:
        assert n in text, text


def _edit_row(k, new):
    def edit(lines):
        lines[2 + k] = new
        return lines

    return edit


@pytest.mark.parametrize("edit,needles", [
    (_edit_row(5, "20,1.0,-3.2,0.5"), ["storage_modulus_mpa", "negative"]),
    (_edit_row(5, "20,1.0,3.2,nan"), ["loss_modulus_mpa", "finite"]),
    (_edit_row(5, "20,1.0,3.2"), ["expected 4"]),
    (lambda ls: ls[:1] + ["temperature_c,frequency_hz,storage_modulus_mpa"] + [",".join(r.split(",")[:3]) for r in ls[2:]],
     ["header", "temperature_c,frequency_hz,storage_modulus_mpa,loss_modulus_mpa"]),
])
def test_bad_dma_file_one_line_exit_2(tmp_path, edit, needles):
    csv = write_dma(tmp_path / "bad.csv", rows_edit=edit)
    cfg = write_config(tmp_path, {"dma_csv": str(csv)}, {"temperature_c": 60.0})
    _one_line_exit_2(fit_cli(cfg, tmp_path / "run"), "bad.csv", *needles)
    assert not (tmp_path / "run" / "materials.h5").exists()


def test_curves_that_do_not_overlap_exit_2(tmp_path):
    """Sweeps at 20 and 100 °C only: 5 decades apart, their storage moduli share no range."""
    csv = write_dma(tmp_path / "gap.csv", temps=[20.0, 100.0])
    cfg = write_config(tmp_path, {"dma_csv": str(csv)}, {"temperature_c": 60.0})
    _one_line_exit_2(fit_cli(cfg, tmp_path / "run"), "gap.csv", "cannot build a master curve", "do not overlap")


def test_one_temperature_other_running_temperature_exit_2(tmp_path):
    csv = write_dma(tmp_path / "one.csv", temps=[60.0])
    cfg = write_config(tmp_path, {"dma_csv": str(csv)}, {"temperature_c": 80.0})
    _one_line_exit_2(fit_cli(cfg, tmp_path / "run"), "one.csv", "one temperature only")


@pytest.mark.parametrize("rubber,needle", [
    ({"dma_csv": "x.csv", "relaxation_csv": str(COMP / "tread_relaxation.csv")}, "got both"),
    ({}, "got neither"),
])
def test_both_or_neither_exit_2(tmp_path, rubber, needle):
    if "dma_csv" in rubber:
        rubber["dma_csv"] = str(write_dma(tmp_path / "x.csv"))
    cfg = write_config(tmp_path, rubber)
    _one_line_exit_2(fit_cli(cfg, tmp_path / "run"), "materials.rubbers.tread", "exactly one of relaxation_csv and dma_csv", needle)


def test_relaxation_rubber_at_another_temperature_exit_2(tmp_path):
    cfg = write_config(tmp_path, {"relaxation_csv": str(COMP / "tread_relaxation.csv")}, {"temperature_c": 60.0})
    _one_line_exit_2(fit_cli(cfg, tmp_path / "run"), "materials.temperature_c", "relaxation_temperature_c")


# --- the relaxation path unchanged ----------------------------------------------------------------

DEFAULT = ROOT / "configs" / "materials_default.yaml"


def test_new_keys_at_defaults_leave_the_dumped_config_alone(tmp_path):
    """An existing config's resolved config (and so every inputs hash and archived answer) is
    what it was: the new keys at their defaults are not dumped, and stating them at their
    defaults changes nothing; stated otherwise, they are dumped."""
    cfg = load_config(DEFAULT)
    mat = section(cfg, "materials")
    assert not set(NEW_MATERIALS_DEFAULTS) & set(mat)
    for rc in mat["rubbers"].values():
        assert not set(NEW_RUBBER_DEFAULTS) & set(rc)
    sets = ["materials.temperature_c=null"] + [
        f"materials.rubbers.tread.{k}={'null' if v is None else list(v) if isinstance(v, tuple) else v}"
        for k, v in NEW_RUBBER_DEFAULTS.items()
    ]
    assert section(load_config(DEFAULT, sets), "materials") == mat
    assert section(load_config(DEFAULT, ["materials.rubbers.tread.relaxation_temperature_c=60"]),
                   "materials")["rubbers"]["tread"]["relaxation_temperature_c"] == 60


def test_relaxation_prony_bit_for_bit():
    """A relaxation rubber's series is prony.fit on its data with its settings, bit for bit,
    whether or not a temperature is stated (the running temperature equal to the data's)."""
    cfg = load_config(DEFAULT)
    rc = cfg.materials.rubbers["sidewall"]
    from tirerr_cli.materials.data import read_relaxation

    rl = read_relaxation(rc.relaxation_csv)
    ref = prony.fit(rl.time_s, rl.g, rc.prony_terms, rel_tol=rc.prony_rel_tolerance, abs_tol=rc.prony_abs_tolerance)
    r0 = fit_rubber("sidewall", rc, None)
    rc60 = load_config(DEFAULT, ["materials.rubbers.sidewall.relaxation_temperature_c=60"]).materials.rubbers["sidewall"]
    r60 = fit_rubber("sidewall", rc60, 60.0)
    for r in (r0, r60):
        assert np.array_equal(r.prony.g, ref.g) and np.array_equal(r.prony.tau_s, ref.tau_s)
        assert r.constants_pa == r0.constants_pa
    assert np.isnan(r0.temperature_c) and r60.temperature_c == 60.0
