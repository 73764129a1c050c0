"""Measure pyvisco against tirerr's own DMA pieces on the same data (issue 36, part 2).
Not a test (pytest does not collect it): the figures in docs/howto/compounds.md come from it.

    # tirerr's path (the project's venv):
    PYTHONPATH=. .venv/bin/python tests/materials/pyvisco_compare.py ours
    # pyvisco 2.1.3 in a venv of its own (python3 -m venv /tmp/pyvisco-venv;
    # /tmp/pyvisco-venv/bin/pip install pyvisco):
    /tmp/pyvisco-venv/bin/python tests/materials/pyvisco_compare.py pyvisco

Data: pyvisco's example freq_user_raw.csv (measured DMA, BSD-3, tests/materials/data/pyvisco/)
at T_ref -5 °C, the whole master curve fitted; and the shipped representative tread sweeps
(tirerr_cli/data/compounds/tread_dma.csv) at 60 °C, window 1e-3-1e4 Hz for both. Each tool's
Prony series is scored on its own master curve with the same measure: RMS and max relative
error of E' and of E''. pyvisco's steps are those of its verification notebook
(load.user_raw, master.get_aT, master.get_curve, shift.fit_WLF / fit_poly, prony.discretize,
prony.fit, opt.nprony for the reduced series).
"""

from __future__ import annotations

import json
import sys
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
PV_RAW = HERE / "data" / "pyvisco" / "freq_user_raw.csv"
TREAD = HERE.parents[1] / "tirerr_cli" / "data" / "compounds" / "tread_dma.csv"
CASES = {"pyvisco_example": (PV_RAW, -5.0, None), "tread_dma": (TREAD, 60.0, (1e-3, 1e4))}


def pyvisco_rows(path: Path) -> list[tuple[float, float, float, float, int]]:
    """(T, f, E', E'', sweep) rows of either file format: pyvisco's Set column, or sweeps by
    temperature chained within 1 K (tirerr_cli.materials.dma.group_sweeps)."""
    text = path.read_text(encoding="utf-8-sig").splitlines()
    rows = [r for r in text if r.strip() and not r.startswith("#")]
    if rows[0].startswith("f,"):
        return [(float(c[3]), float(c[0]), float(c[1]), float(c[2]), int(c[4])) for c in (r.split(",") for r in rows[2:])]
    vals = [tuple(float(v) for v in r.split(",")) for r in rows[1:]]
    ts = sorted({v[0] for v in vals})
    sweep, k = {}, 0
    for i, t in enumerate(ts):
        k += int(i > 0 and t - ts[i - 1] > 1.0)
        sweep[t] = k
    return [(*v, sweep[v[0]]) for v in vals]


def scores(f_hz, e1, e2, e0, e_inf, g, tau):
    import numpy as np

    wt = 2 * np.pi * np.asarray(f_hz)[:, None] * np.asarray(tau)[None, :]
    gi = np.asarray(g) * e0
    s = e_inf + (gi * wt**2 / (1 + wt**2)).sum(1)
    lo = (gi * wt / (1 + wt**2)).sum(1)
    r1, r2 = s / e1 - 1, lo / e2 - 1
    return dict(storage_rms_rel=float(np.sqrt(np.mean(r1**2))), storage_max_rel=float(np.abs(r1).max()),
                loss_rms_rel=float(np.sqrt(np.mean(r2**2))), loss_max_rel=float(np.abs(r2).max()), n_terms=len(tau))


def ours() -> dict:
    import tempfile

    import numpy as np

    from tirerr_cli.materials import dma, prony_dma

    out = {}
    for name, (path, t_ref, win) in CASES.items():
        with tempfile.TemporaryDirectory() as tmp:
            p = Path(tmp) / "dma.csv"
            p.write_text("temperature_c,frequency_hz,storage_modulus_mpa,loss_modulus_mpa\n"
                         + "\n".join(",".join(repr(v) for v in r[:4]) for r in pyvisco_rows(path)) + "\n")
            t0 = time.perf_counter()
            d = dma.read_dma(p)
            mc = dma.build(d, t_ref, t_ref)
            t1 = time.perf_counter()
            fr = mc.reduced_frequency_hz
            m = np.ones(fr.size, bool) if win is None else (fr >= win[0]) & (fr <= win[1])
            fit = prony_dma.fit(fr[m], d.storage_mpa[m], d.loss_mpa[m])
            t2 = time.perf_counter()
        out[name] = dict(shift_s=t1 - t0, fit_s=t2 - t1, law=mc.law.describe(), law_rms_decades=mc.law.rms_decades,
                         temperature_c=d.sweep_temperature_c.tolist(), log10_aT=mc.sweep_log10_aT.tolist(),
                         **scores(fr[m], d.storage_mpa[m], d.loss_mpa[m], fit.e0_mpa, fit.e_inf_mpa, fit.prony.g, fit.prony.tau_s))
    return out


def pyvisco() -> dict:
    import io
    import warnings
    from contextlib import redirect_stdout

    warnings.filterwarnings("ignore")
    t0 = time.perf_counter()
    from pyvisco import load, master, opt, prony, shift

    out = {"import_s": time.perf_counter() - t0}
    for name, (path, t_ref, win) in CASES.items():
        rows = pyvisco_rows(path)
        # pyvisco's own layout: two header rows and a Set column (sweeps in rising temperature)
        text = "f,E_stor,E_loss,T,Set\nHz,MPa,MPa,C,-\n" + "\n".join(
            f"{r[1]!r},{r[2]!r},{r[3]!r},{r[0]!r},{r[4]}" for r in rows) + "\n"
        t0 = time.perf_counter()
        df_raw, _, _ = load.user_raw(text.encode(), "freq", "E")
        df_aT, _ = master.get_aT(df_raw, t_ref)
        df_master = master.get_curve(df_raw, df_aT, t_ref)
        df_wlf = shift.fit_WLF(df_master.RefT, df_aT)
        shift.fit_poly(df_aT)
        t1 = time.perf_counter()
        if win is not None:
            keep = (df_master["f"] >= win[0]) & (df_master["f"] <= win[1])
            attrs = {k: getattr(df_master, k) for k in ("RefT", "domain", "modul")}
            df_master = df_master[keep].reset_index(drop=True)
            for k, v in attrs.items():
                setattr(df_master, k, v)
        df_master = master.smooth(df_master, 1)
        df_dis = prony.discretize(df_master)
        pr, _ = prony.fit(df_dis, df_master, opt=False)
        t2 = time.perf_counter()
        with redirect_stdout(io.StringIO()):
            dict_prony, n_opt, _ = opt.nprony(df_master, pr, window="min")
        t3 = time.perf_counter()
        f, e1, e2 = df_master["f"].values, df_master["E_stor"].values, df_master["E_loss"].values

        def sc(p, f=f, e1=e1, e2=e2):
            a, tau, e0 = p["df_terms"]["alpha_i"].values, p["df_terms"]["tau_i"].values, p["E_0"]
            return scores(f, e1, e2, e0, e0 * (1 - a.sum()), a, tau)

        out[name] = dict(shift_s=t1 - t0, fit_s=t2 - t1, nprony_s=t3 - t2, wlf_c1=float(df_wlf["C1"].iloc[0]),
                         wlf_c2=float(df_wlf["C2"].iloc[0]), temperature_c=df_aT["T"].tolist(),
                         log10_aT=df_aT["log_aT"].tolist(), one_per_decade=sc(pr), reduced=sc(dict_prony[n_opt]))
    return out


if __name__ == "__main__":
    which = sys.argv[1] if len(sys.argv) > 1 else "ours"
    print(json.dumps(ours() if which == "ours" else pyvisco(), indent=1))
