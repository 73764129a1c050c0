"""The fluctuation keys of a real (tiny) run against a direct recomputation from sim.h5, and
the report's spectrum figure and paragraph made from what postprocess stored."""


import h5py
import numpy as np
import pytest

from tirerr_cli.post import metrics


def test_fluctuation_keys_match_the_histories(tiny_chain, tiny_results):
    _cfg, run = tiny_chain
    res, h, x, (lo, hi) = tiny_results
    sel = (x >= lo) & (x <= hi)
    if sel.sum() < 16:
        pytest.skip("tiny run: too few history samples in the calculation window")
    fx = h["spindle_fx_n"][sel]
    assert res["fx_mean_n"] == pytest.approx(fx.mean(), rel=1e-12, abs=1e-9)
    assert res["fx_std_n"] == pytest.approx(fx.std(), rel=1e-12)
    assert res["rim_omega_std_rad_s"] == pytest.approx(h["rim_omega_rad_s"][sel].std(), rel=1e-12)
    assert res["fx_gaussian_abs_mean_n"] == pytest.approx(metrics.folded_normal_mean(fx.mean(), fx.std()), rel=1e-12)
    with h5py.File(run / "results.h5", "r") as f:
        fr, psd = f["fx_psd/f_hz"][()], f["fx_psd/psd_n2_per_hz"][()]
    assert fr[np.argmax(psd[1:]) + 1] == pytest.approx(res["fx_peak_frequency_hz"])
    page = (run / "report" / "index.html").read_text()
    assert "post_fx_psd.png" in page and f"{res['fx_std_n']:.1f} N" in page
