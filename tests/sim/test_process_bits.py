"""The same inputs give the same bits in every process (issue 38): a simulate whose kernels were
compiled in its own process and one that loads them from numba's on-disk cache agree on every
history channel, bit for bit.

The first process starts from an empty cache directory (NUMBA_CACHE_DIR), so it compiles every
kernel the run needs and writes them there; the second loads what the first wrote.  With the
element kernels' fast-math flags (FMA contraction alone was enough) the two parted from the
first recorded step: numba links a copy of each callee into every caller's module and
optimises it again there, and which copy a call reaches depends on what the process has
compiled or loaded before (docs/reference/reproducibility.md).

The cost is the first process's compile of the kernels a tiny run needs: 1-3 min on a 2-core
host, the rest is seconds.
"""

import os
import subprocess
import sys
from pathlib import Path

import h5py
import numpy as np
import pytest

from tirerr_cli.config import load_config
from tirerr_cli.stages import BY_NAME, execute

ROOT = Path(__file__).resolve().parents[2]
CONFIG = ROOT / "configs" / "tiny.yaml"
pytestmark = pytest.mark.slow

# the tiny tyre, inflated, loaded and rolled a quarter revolution (the least allowed): every
# parallel kernel of the step (hexes, membranes, pressure, contact) runs from the first preload
# step on
SHORT = ["road.calc_revolutions=0.25", "road.run_out_m=0.0", "road.transition_length_m=0.05",
         "road.flat_length_m=0.1", "simulation.settle_time_s=0.05"]


def _channels(path: Path) -> dict:
    """Every dataset under /history and /preload_history of a sim.h5, by its path."""
    out = {}
    with h5py.File(path) as f:
        for grp in ("history", "preload_history"):
            if grp in f:
                f[grp].visititems(lambda k, v, g=grp: out.__setitem__(f"{g}/{k}", v[()])
                                  if isinstance(v, h5py.Dataset) else None)
    return out


def _simulate(run: Path, cache_dir: Path) -> str:
    """`tirerr simulate` on SHORT in a process of its own with numba's cache in cache_dir, two
    threads (the parallel kernels' chunks split between them); its output with numba's cache
    log (NUMBA_DEBUG_CACHE), which says what the process compiled and what it loaded."""
    env = dict(os.environ, NUMBA_CACHE_DIR=str(cache_dir), NUMBA_NUM_THREADS="2", NUMBA_DEBUG_CACHE="1",
               PYTHONPATH=os.pathsep.join([str(ROOT), os.environ.get("PYTHONPATH", "")]))
    env.pop("TIRERR_STATIC_CACHE", None)    # no sweep's static states: the run computes its own
    sets = [a for s in SHORT for a in ("--set", s)]
    res = subprocess.run([sys.executable, "-m", "tirerr_cli", "simulate", str(CONFIG), "--out", str(run),
                          *sets], env=env, capture_output=True, text=True, timeout=1200)
    assert res.returncode == 0, res.stdout[-3000:] + res.stderr[-3000:]
    return res.stdout + res.stderr


def test_compiled_and_cache_loaded_kernels_give_the_same_history(tmp_path):
    cfg = load_config(CONFIG, SHORT)
    up = tmp_path / "up"
    for st in ("fit-materials", "build-mesh", "gen-road"):
        execute(BY_NAME[st], cfg, up)
    runs = {}
    for name in ("compiled", "loaded"):
        runs[name] = tmp_path / name
        runs[name].mkdir()
        for n in ("materials.h5", "mesh.h5", "road.h5"):
            (runs[name] / n).write_bytes((up / n).read_bytes())
    cache = tmp_path / "numba_cache"
    cache.mkdir()
    log_first = _simulate(runs["compiled"], cache)
    log_second = _simulate(runs["loaded"], cache)
    # the first process compiled the step loop and wrote it; the second loaded it and compiled
    # nothing (else this would compare two compiles)
    assert any("data saved to" in ln and "integrator.advance" in ln for ln in log_first.splitlines())
    assert "data loaded from" in log_second and "data saved to" not in log_second
    a, b = _channels(runs["compiled"] / "sim.h5"), _channels(runs["loaded"] / "sim.h5")
    assert set(a) == set(b) and any(k.startswith("history/") for k in a)
    differ = [k for k in sorted(a) if not np.array_equal(a[k], b[k], equal_nan=True)]
    assert not differ, f"{len(differ)} of {len(a)} channels differ, first {differ[:6]}"
