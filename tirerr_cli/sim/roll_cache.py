"""The rolling start on the flat, computed once per speed and tyre (issue 34, part 4).

Every point of a roughness sweep at one speed rolls the same flat start before its road begins
(PHYSICS §4, P Fig. 11: the flat length, v x 0.38 s, lets the start of rolling ring down): at
60 km/h that is 6.4 m of a 16 m run, at 90 km/h 9.6 of 19. Until the tyre reaches the first
road height that differs from the standing one, the run cannot tell one road from another:
the contact (solver/contact.py) reads the heights within its search window of each node only.
So the state at the last chunk boundary before any node comes within reach of that height is
cached like the static state (sim/static_cache.py: the same folder, TIRERR_STATIC_CACHE, the
same atomic entries), by the hash of what it depends on:

* the static state's key (config sections, upstream materials and mesh, code, the road under
  the standing tyre, the folded Prony terms);
* the speed, the roll phase's time step, the Prony window (set by the run's length) and the
  step at which the entry is taken;
* the road's origin, spacing and every height before the first one that differs from the
  standing height (so an entry is only ever used on a road that is the same wherever the
  tyre has been).

A point whose key matches continues from the entry as a resumed run does (the step loop is
chunked at fixed step counts, so a resume at a chunk boundary is bit for bit the uninterrupted
run: tests/sim/test_roll_cache.py holds a reused and a fresh run of another road equal). Only
profile roads without sharp vertices take part (a height field or the edge-contact state would
need their own reach rules); on those the cache is off and the run says so in its meta.
"""

from __future__ import annotations

import hashlib
import math

import numpy as np

from . import static_cache

# beyond its axle a tread node lies at most an outer radius ahead; 1.25 R0 leaves room for
# the tread's spread and the start's motion, plus the contact's search window (segments)
REACH_RADII = 1.25
EXTRA_SEGMENTS = 2
# meta the roll phase computes from this run's road (recomputed after a hit, never restored),
# and the entry's own key (static_cache.save stamps it; this run's static key stays its own)
_ROAD_OWN = ("roll_end_step", "static_key")


def first_departure_index(z: np.ndarray) -> int:
    """Index of the first height of the polyline that differs from its first (the standing
    height); len(z) when the road is level throughout."""
    diff = np.flatnonzero(z != z[0])
    return int(diff[0]) if diff.size else len(z)


def node_reach_m(dx_m: float, m_search: int) -> float:
    """How far from a node the contact reads heights: its search window of segments."""
    return (m_search + EXTRA_SEGMENTS) * dx_m


def reach_m(R0_m: float, dx_m: float, m_search: int) -> float:
    """How far ahead of the axle the contact may read a height: an outer radius with margin,
    plus a node's search window."""
    return REACH_RADII * R0_m + node_reach_m(dx_m, m_search)


def cut_step(roll_start_step: int, x_axle0_m: float, v_m_s: float, dt_s: float, x_dev_m: float,
             reach: float, chunk_steps: int) -> int | None:
    """The last chunk boundary before the axle comes within `reach` of x_dev_m, moving at the
    rig's speed from x_axle0_m at roll_start_step; None when that is not after the start."""
    t = (x_dev_m - reach - x_axle0_m) / v_m_s
    if not (t > 0 and math.isfinite(t)):
        return None
    step = (roll_start_step + int(math.floor(t / dt_s))) // chunk_steps * chunk_steps
    return step if step > roll_start_step else None


def roll_key(static_key: str, speed_kmh: float, dt_s: float, step: int, prony_window_s: float,
             x0_m: float, dx_m: float, z_level: np.ndarray, estimate_dt_s: float | None = None) -> str:
    """The hash of what the flat rolling start up to `step` reads (module docstring): dt_s the
    step it runs with (the loaded state's), estimate_dt_s the process's own estimate, which sets
    the contact penalty (None: the same as dt_s)."""
    est = dt_s if estimate_dt_s is None else estimate_dt_s
    h = hashlib.sha256()
    h.update(f"rolling start\nstatic {static_key}\nspeed {speed_kmh!r} dt {dt_s!r} step {step}\n".encode())
    if est != dt_s:
        h.update(f"estimate {est!r}\n".encode())
    h.update(f"prony window {prony_window_s!r}\nroad x0 {x0_m!r} dx {dx_m!r} n {len(z_level)}\n".encode())
    h.update(np.ascontiguousarray(z_level, dtype=np.float64).tobytes())
    return h.hexdigest()


def load(key: str) -> tuple[dict, dict, dict] | None:
    """The cached (state, histories, meta) of the rolling start, or None; the meta holds
    nothing this run's road decides."""
    hit = static_cache.load(key)
    if hit is None:
        return None
    state, hist, meta = hit
    return state, hist, {k: v for k, v in meta.items() if k not in _ROAD_OWN}


def save(key: str, state: dict, hist: dict, meta: dict):
    return static_cache.save(key, state, hist, meta)
