"""Helpers of the simulate stage's tests."""

import json
from pathlib import Path

import h5py
import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[2]


def _run_tiny(d: Path, src: Path, sets: list[str]):
    """gen-road, simulate and postprocess of configs/tiny.yaml with ``sets`` in folder ``d``
    (materials.h5 and mesh.h5 copied from ``src``); (every /history channel, sim.h5's meta,
    results.json)."""
    from tirerr_cli.config import load_config
    from tirerr_cli.stages import BY_NAME, execute

    cfg = load_config(ROOT / "configs" / "tiny.yaml", sets)
    d.mkdir(parents=True, exist_ok=True)
    for n in ("materials.h5", "mesh.h5"):
        (d / n).write_bytes((src / n).read_bytes())
    for st in ("gen-road", "simulate", "postprocess"):
        execute(BY_NAME[st], cfg, d, force=True)
    with h5py.File(d / "sim.h5") as f:
        hist = {}
        f["history"].visititems(lambda k, v: hist.__setitem__(k, v[()]) if isinstance(v, h5py.Dataset) else None)
        meta = json.loads(f.attrs["meta_json"])
    return hist, meta, json.loads((d / "results.json").read_text())


def assert_same_run(got, ref, result_keys, meta_keys) -> None:
    """Two run_tiny results equal bit for bit: every history channel, the named results and
    meta entries."""
    (hist, meta, res), (ref_hist, ref_meta, ref_res) = got, ref
    assert set(hist) == set(ref_hist)
    for k, v in ref_hist.items():
        np.testing.assert_array_equal(hist[k], v, err_msg=k)
    for k in result_keys:
        assert res[k] == ref_res[k], k
    for k in meta_keys:
        assert meta[k] == ref_meta[k], k


@pytest.fixture
def same_run():
    """same_run(got, ref, result keys, meta keys): assert two runs equal bit for bit."""
    return assert_same_run


@pytest.fixture
def run_tiny():
    """run_tiny(folder, run folder with materials.h5 and mesh.h5, --set list) -> (history, meta, results)."""
    return _run_tiny
