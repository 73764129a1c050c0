"""The static-state cache (sim/static_cache.py): a sweep point that starts from the inflated
and loaded tyre another point computed gives the same simulation, bit for bit, as one that
computes it; the key follows what the inflate and load steps read, and not the speed."""

from pathlib import Path

import numpy as np
import pytest

from tirerr_cli.config import load_config
from tirerr_cli.sim import static_cache
from tirerr_cli.sim.stage import STATE_LAYOUT

ROOT = Path(__file__).resolve().parents[2]
SHORT = ["road.profile=flat", "road.calc_revolutions=0.25", "road.run_out_m=0.0",
         "road.transition_length_m=0.05", "road.flat_length_m=0.1"]


def _key(tmp_path, sets):
    cfg = load_config(ROOT / "configs" / "tiny.yaml", sets)
    return static_key_of(cfg, tmp_path)


def static_key_of(cfg, run_dir, z=np.zeros(50)):
    return static_cache.static_key(cfg, run_dir, -0.7, 0.005, z, STATE_LAYOUT)


def test_key_ignores_speed_and_follows_load_mesh_and_road(tmp_path):
    k = _key(tmp_path, [])
    assert _key(tmp_path, ["vehicle.speed_kmh=90"]) == k
    assert _key(tmp_path, ["road.seed=7"]) == k          # the road enters by its heights only
    assert _key(tmp_path, ["vehicle.wheel_load_n=4000"]) != k
    assert _key(tmp_path, ["tyre.inflation_kpa=250"]) != k
    assert _key(tmp_path, ["simulation.settle_time_s=0.2"]) != k
    cfg = load_config(ROOT / "configs" / "tiny.yaml", [])
    bump = np.zeros(50)
    bump[30] = 1e-3
    assert static_key_of(cfg, tmp_path, bump) != k
    # a road with edges anywhere has the edge-contact state the cached one must match
    assert static_cache.static_key(cfg, tmp_path, -0.7, 0.005, np.zeros(50), STATE_LAYOUT, True) != k


@pytest.mark.slow
def test_reused_state_gives_the_same_run_bit_for_bit(tiny_chain, tmp_path, monkeypatch, run_tiny, same_run):
    _, src = tiny_chain
    ref_hist, ref_meta, ref_res = run_tiny(tmp_path / "plain", src, SHORT + ["vehicle.speed_kmh=60"])
    assert ref_meta["static_state"] == "off"
    monkeypatch.setenv(static_cache.ENV, str(tmp_path / "cache"))
    _, m30, _ = run_tiny(tmp_path / "p30", src, SHORT + ["vehicle.speed_kmh=30"])
    assert m30["static_state"] == "computed"
    assert len(list((tmp_path / "cache").glob("*.npz"))) == 1
    hist, meta, res = run_tiny(tmp_path / "p60", src, SHORT + ["vehicle.speed_kmh=60"])
    assert meta["static_state"] == "reused"
    same_run((hist, meta, res), (ref_hist, ref_meta, ref_res),
             ("crr_effective", "crr_signed", "crr_tyre_loss", "rr_effective_n"),
             ("loaded_radius_m", "static_road_load_n", "initial_rolling_radius_m", "roll_end_step"))
    # a damaged entry is not an error: the point computes its own loaded state
    for p in (tmp_path / "cache").glob("*.npz"):
        p.write_bytes(b"garbage")
    _, m_bad, res_bad = run_tiny(tmp_path / "p60b", src, SHORT + ["vehicle.speed_kmh=60"])
    assert m_bad["static_state"] == "computed" and res_bad["crr_effective"] == ref_res["crr_effective"]
