"""Helpers of the simulate stage's tests."""

import json
from pathlib import Path

import h5py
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


@pytest.fixture
def run_tiny():
    """run_tiny(folder, run folder with materials.h5 and mesh.h5, --set list) -> (history, meta, results)."""
    return _run_tiny
