"""The flat rolling start's cache (sim/roll_cache.py): a point that continues from the rolling
start another road's point computed gives, bit for bit, the run that rolls its own; the entry
is keyed by what the start reads and taken before the tyre can reach the road's first uneven
height."""

from pathlib import Path

import numpy as np
import pytest

from tirerr_cli.sim import roll_cache, static_cache

ROOT = Path(__file__).resolve().parents[2]
# a rough road whose flat start holds a few chunks of 1000 steps before the contact's reach;
# seeds 1 and 4 of it have no sharp vertex (seed 2 has two: the edge pass, no cache)
ROUGH = ["road.profile=psd", "road.surface=iso8608_D", "road.flat_length_m=0.9",
         "road.transition_length_m=0.1", "road.calc_revolutions=0.25", "road.run_out_m=0.0"]


def test_first_departure_and_cut_step():
    z = np.array([-0.4, -0.4, -0.4, -0.3999, -0.4])
    assert roll_cache.first_departure_index(z) == 3
    assert roll_cache.first_departure_index(np.full(4, 2.0)) == 4
    # 10 m/s, 1e-4 s a step: the axle at 0 m reaches 1.0 - 0.4 = 0.6 m after 600 steps
    assert roll_cache.cut_step(1001, 0.0, 10.0, 1e-4, 1.0, 0.4, 100) == 1600
    assert roll_cache.cut_step(1001, 0.0, 10.0, 1e-4, 1.0, 0.4, 1000) is None   # no boundary after start
    assert roll_cache.cut_step(1, 0.7, 10.0, 1e-4, 1.0, 0.4, 100) is None       # already within reach


def test_key_follows_speed_step_and_the_level_road():
    z = np.zeros(100)
    k = roll_cache.roll_key("s", 60.0, 5e-6, 4000, 0.2, -0.7, 0.01, z)
    assert roll_cache.roll_key("s", 60.0, 5e-6, 4000, 0.2, -0.7, 0.01, z.copy()) == k
    for other in (roll_cache.roll_key("t", 60.0, 5e-6, 4000, 0.2, -0.7, 0.01, z),
                  roll_cache.roll_key("s", 90.0, 5e-6, 4000, 0.2, -0.7, 0.01, z),
                  roll_cache.roll_key("s", 60.0, 4e-6, 4000, 0.2, -0.7, 0.01, z),
                  roll_cache.roll_key("s", 60.0, 5e-6, 5000, 0.2, -0.7, 0.01, z),
                  roll_cache.roll_key("s", 60.0, 5e-6, 4000, 0.3, -0.7, 0.01, z),
                  roll_cache.roll_key("s", 60.0, 5e-6, 4000, 0.2, -0.7, 0.01, np.zeros(101)),
                  # a process whose own estimate of the step differs sets another contact penalty
                  roll_cache.roll_key("s", 60.0, 5e-6, 4000, 0.2, -0.7, 0.01, z, estimate_dt_s=5e-6 * (1 + 1e-15))):
        assert other != k
    assert roll_cache.roll_key("s", 60.0, 5e-6, 4000, 0.2, -0.7, 0.01, z, estimate_dt_s=5e-6) == k


@pytest.mark.slow
def test_reused_rolling_start_gives_the_same_run_bit_for_bit(tiny_chain, tmp_path, monkeypatch, run_tiny, same_run):
    _, src = tiny_chain
    ref_hist, ref_meta, ref_res = run_tiny(tmp_path / "plain", src, ROUGH + ["road.seed=4"])
    assert ref_meta["rolling_state"].startswith("off")
    monkeypatch.setenv(static_cache.ENV, str(tmp_path / "cache"))
    _, m1, _ = run_tiny(tmp_path / "seed1", src, ROUGH + ["road.seed=1"])
    assert m1["rolling_state"] == "computed"
    # one static state and one rolling start
    assert len(list((tmp_path / "cache").glob("*.npz"))) == 2
    hist, meta, res = run_tiny(tmp_path / "seed4", src, ROUGH + ["road.seed=4"])
    assert meta["rolling_state"] == "reused"
    same_run((hist, meta, res), (ref_hist, ref_meta, ref_res),
             ("crr_effective", "crr_signed", "crr_tyre_loss", "rr_effective_n", "fz_n"),
             ("roll_start_step", "roll_end_step", "initial_rolling_radius_m", "loaded_radius_m"))
