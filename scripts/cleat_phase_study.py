#!/usr/bin/env python
"""How a cleat's force peak depends on the mesh and on where the tread nodes fall (issue 18).

For each sector count and each cleat position (the flat length before the cleat, so the
cleat meets the tread at another phase of the node spacing), with the road-edge contact pass
on (contact.edge_angle_deg 5) and off (0), run CONFIG at fixed axle height over the cleat
and print the cleat metrics postprocess writes (results.json `cleat`, tirerr_cli/post/cleat.py:
over the travel in which the tyre's unloaded circle reaches the cleat, the peak rise of the
spindle's vertical force over its value before the cleat, the extremes and the peak-to-peak of
the longitudinal force; the ringing after the cleat is not in that window). Runs go to
runs/cleat_phase/<label>/ (skipped when their inputs are unchanged, like `tirerr run`).

Usage: python scripts/cleat_phase_study.py configs/tiny.yaml --sectors 24 96 \
           --flat 0.400 0.448 [--height-mm 10] [--edges on off] [--set key=value ...]
"""

from __future__ import annotations

import argparse
from pathlib import Path

from tirerr_cli.artefacts import read_json
from tirerr_cli.config import load_config
from tirerr_cli.stages import execute, pipeline

BASE = ["road.profile=cleat", "vehicle.speed_kmh=30", "road.calc_revolutions=0.25",
        "road.transition_length_m=0.0", "road.run_out_m=0.0", "vehicle.rig=fixed_axle"]


def peaks(run: Path) -> tuple[float, float, float, float]:
    c = read_json(run / "results.json")["cleat"]
    return (float(c["fz_peak_rise_n"]), float(c["fx_max_n"]), float(c["fx_min_n"]),
            float(c["fx_peak_to_peak_n"]))


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("config")
    ap.add_argument("--sectors", type=int, nargs="+", required=True)
    ap.add_argument("--flat", type=float, nargs="+", required=True, help="flat lengths before the cleat [m]")
    ap.add_argument("--height-mm", type=float, default=10.0)
    ap.add_argument("--edges", nargs="+", choices=("on", "off"), default=["on", "off"],
                    help="the road-edge contact pass on (contact.edge_angle_deg 5) and/or off (0)")
    ap.add_argument("--set", action="append", default=[])
    ap.add_argument("--out", default="runs/cleat_phase")
    a = ap.parse_args()
    print("sectors  edges  flat_m  dFz_peak_n  Fx_max_n  Fx_min_n  Fx_pp_n")
    for n in a.sectors:
        for edge in [5.0 if e == "on" else 0.0 for e in a.edges]:
            for flat in a.flat:
                # the study's own keys last: --set cannot override them
                sets = BASE + a.set + [f"road.cleat.height_mm={a.height_mm}", f"contact.edge_angle_deg={edge}",
                                       f"road.flat_length_m={flat}", f"tyre.mesh.circumferential_elements={n}"]
                cfg = load_config(Path(a.config), sets)
                run = Path(a.out) / f"s{n}_e{edge:g}_f{flat:g}_h{a.height_mm:g}"
                for st in pipeline(cfg):
                    execute(st, cfg, run)
                dfz, fxmax, fxmin, fxpp = peaks(run)
                print(f"{n:7d}  {'on ' if edge else 'off'}  {flat:6.3f}  {dfz:10.0f}  {fxmax:+8.0f}  {fxmin:+8.0f}"
                      f"  {fxpp:7.0f}", flush=True)


if __name__ == "__main__":
    main()
