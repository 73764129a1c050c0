"""Timing of road generation: `python -m tirerr_cli.road.bench [--length-m 1000] [--spacing-mm 5]`.

Prints the best of several runs of (1) the synthesis of a stationary road of that length
(P 13-19) and (2) everything gen-road computes for a road whose calculation section is that
long (profile, Welch estimate, IRI), without writing the file.
"""

from __future__ import annotations

import argparse
import json
import math
import time

from ..config import validate
from .psd import surface_psd
from .stage import build_road
from .synth import StationaryRoad


def _best(fn, repeat: int) -> float:
    best = math.inf
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - t0)
    return best


def run(length_m: float = 1000.0, spacing_mm: float = 5.0, repeat: int = 5) -> dict:
    dx = spacing_mm * 1e-3
    psd = surface_psd("rough_runway")
    band = (0.09, 4.5)
    synth_s = _best(
        lambda: StationaryRoad.generate(psd.spatial_m3, length_m, dx, band, 1).samples(), repeat
    )
    circ = math.pi * 0.7392
    revs = min(100.0, length_m / circ)
    cfg = validate(
        {
            "road": {
                "surface": "rough_runway",
                "spacing_mm": spacing_mm,
                "flat_length_m": 0.0,
                "transition_length_m": max(0.0, length_m - revs * circ),
                "run_out_m": 0.0,
                "calc_revolutions": revs,
            }
        }
    )
    road = build_road(cfg)
    stage_s = _best(lambda: build_road(cfg), repeat)
    return {
        "length_m": length_m,
        "spacing_mm": spacing_mm,
        "synthesis_samples": StationaryRoad.generate(
            psd.spatial_m3, length_m, dx, band, 1
        ).n_samples,
        "synthesis_s": synth_s,
        "gen_road_length_m": float(road.profile.x_m[-1]),
        "gen_road_compute_s": stage_s,
    }


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--length-m", type=float, default=1000.0)
    ap.add_argument("--spacing-mm", type=float, default=5.0)
    ap.add_argument("--repeat", type=int, default=5)
    a = ap.parse_args()
    print(json.dumps(run(a.length_m, a.spacing_mm, a.repeat), indent=2))


if __name__ == "__main__":
    main()
