"""tirerr's DMA path on measured data: pyvisco's example DMA sweeps (NREL, BSD-3; see
tests/materials/data/pyvisco/README.md), -50 to 100 °C, 21 temperatures, at T_ref ≈ -5 °C
(the sweep at -4.76 °C), the whole master curve fitted. The tolerances are what
tests/materials/pyvisco_compare.py measured (docs/howto/compounds.md), not loosened: storage
RMS relative error 0.0766 and loss 0.1731 (28 terms), each shift factor within 0.414 decade of
pyvisco 2.1.3's own (master.get_aT on the same file, its numbers below)."""

from pathlib import Path

import numpy as np
import pytest

from tirerr_cli.materials import dma, prony_dma

RAW = Path(__file__).resolve().parent / "data" / "pyvisco" / "freq_user_raw.csv"
# pyvisco 2.1.3, master.get_aT(df_raw, -5) on freq_user_raw.csv (pyvisco_compare.py pyvisco)
PYVISCO_LOG_AT = [10.236, 9.363, 7.84, 6.095, 4.264, 1.99, 0.0, -1.911, -3.409, -5.033, -6.689, -8.445,
                  -10.305, -12.101, -13.425, -14.511, -15.457, -16.306, -17.067, -17.75, -18.345]


@pytest.fixture(scope="module")
def converted(tmp_path_factory) -> Path:
    """pyvisco's layout (two header rows; f, E_stor, E_loss, T, Set) in tirerr's columns, the
    thermocouple's per-point temperature kept (the sweeps are grouped by it)."""
    rows = [r.split(",") for r in RAW.read_text(encoding="utf-8-sig").splitlines()[2:] if r.strip()]
    p = tmp_path_factory.mktemp("pv") / "pyvisco_dma.csv"
    p.write_text("temperature_c,frequency_hz,storage_modulus_mpa,loss_modulus_mpa\n"
                 + "\n".join(f"{r[3]},{r[0]},{r[1]},{r[2]}" for r in rows) + "\n")
    return p


@pytest.mark.slow
def test_measured_master_curve_and_fit(converted):
    d = dma.read_dma(converted)
    assert d.sweep_temperature_c.size == 21
    mc = dma.build(d, -5.0, -5.0)
    assert mc.law.tref_c == pytest.approx(-4.7617, abs=1e-3)  # the measured sweep nearest -5 °C
    # glassy below ~10 °C, so WLF misses the factors (0.78 decade RMS): the polynomial
    assert mc.law.law == "polynomial" and mc.law.rms_wlf > 0.1
    assert np.all(np.diff(mc.sweep_log10_aT) < 0)  # warmer: shorter relaxation times
    assert np.max(np.abs(mc.sweep_log10_aT - np.array(PYVISCO_LOG_AT))) <= 0.414 + 5e-4
    fit = prony_dma.fit(mc.reduced_frequency_hz, d.storage_mpa, d.loss_mpa)
    assert fit.prony.g.size == 28
    assert fit.storage_rms_rel <= 0.0766 + 5e-5
    assert fit.loss_rms_rel <= 0.1731 + 5e-5
    assert fit.prony.g.sum() < 1 and np.all(fit.prony.g >= 0)
