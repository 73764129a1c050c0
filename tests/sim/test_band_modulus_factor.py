"""scripts/band_static_check.py --modulus-factor: the rubbers' stress curves scaled and refitted
(the diagnostic behind the "do the structure and pressure shares add" table of docs/validation/characterization.md)."""

from pathlib import Path

import h5py
import numpy as np
import pytest

from tirerr_cli.config import ConfigError
from tirerr_cli.materials.data import read_curve

ROOT = Path(__file__).resolve().parents[2]
TINY = ROOT / "configs" / "tiny.yaml"


def test_scaled_curve_scales_the_stress_and_keeps_the_rest(tmp_path, load_script):
    """Read back by the project's own reader: the stresses times 2, the strains the same, and
    every comment and header line unchanged."""
    mod = load_script("band_static_check")
    src = ROOT / "tirerr_cli" / "data" / "compounds" / "tread_uniaxial.csv"
    dst = tmp_path / "t.csv"
    mod.scaled_curve(src, dst, 2.0)
    a, b = read_curve(src, "uniaxial"), read_curve(dst, "uniaxial")
    np.testing.assert_array_equal(b.stretch, a.stretch)
    np.testing.assert_allclose(b.stress_mpa, 2.0 * a.stress_mpa, rtol=1e-10, atol=0.0)
    assert len(b.stress_mpa) > 10
    keep = lambda p: [ln for ln in p.read_text().splitlines() if ln.startswith("#") or ln[:1].isalpha()]
    assert keep(dst) == keep(src)


def _c10(run_dir, name):
    with h5py.File(run_dir / "materials.h5") as f:
        return f[f"rubbers/{name}/models/yeoh/params"][()], f[f"rubbers/{name}/prony_g"][()]


def test_prepare_refits_every_rubber_and_a_reused_folder(tmp_path, load_script):
    """prepare(): each Yeoh constant times the factor (the fit is linear in the stress scale),
    the Prony series (from the unchanged relaxation curves) the same, mesh.h5 rebuilt from the
    new materials.h5; the same folder prepared again with factor 1 is refitted back (never used
    with another factor's materials); a factor that is not a number > 0 is refused."""
    mod = load_script("band_static_check")
    base, scaled = tmp_path / "x1", tmp_path / "x2"
    cfg = mod.prepare(TINY, [], base, 1.0)
    mod.prepare(TINY, [], scaled, 2.0)
    assert sorted(p.name for p in (scaled / "compounds_x2").glob("*.csv")) == sorted(
        f"{n}_uniaxial.csv" for n in cfg.materials.rubbers)
    for n in cfg.materials.rubbers:
        (p1, g1), (p2, g2) = _c10(base, n), _c10(scaled, n)
        np.testing.assert_allclose(p2, 2.0 * p1, rtol=1e-6, err_msg=n)
        np.testing.assert_array_equal(g2, g1)
    from tirerr_cli.artefacts import stored_inputs_sha256
    assert stored_inputs_sha256(scaled / "mesh.h5") != stored_inputs_sha256(base / "mesh.h5")
    mod.prepare(TINY, [], scaled, 1.0)
    for n in cfg.materials.rubbers:
        np.testing.assert_array_equal(_c10(scaled, n)[0], _c10(base, n)[0])
    for bad in (0.0, -1.0, float("nan"), float("inf")):
        with pytest.raises(ConfigError, match="modulus-factor"):
            mod.prepare(TINY, [], tmp_path / "bad", bad)
    # a missing curve: the materials stage's own message, and nothing written
    with pytest.raises(ConfigError, match="data file not found"):
        mod.prepare(TINY, [f"materials.rubbers.tread.uniaxial_csv={tmp_path / 'none.csv'}"], tmp_path / "gone", 2.0)
    assert not (tmp_path / "gone").exists()
