"""Collect the run folders of `make sweep` (one `tirerr run` per make target), or the finished
points of any sweep folder, into summary.csv, ensemble.csv and the sweep report, as
`tirerr sweep` does for its own grid.

    python -m tirerr_cli.post.sweep_collect runs/sweep
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

from .sweep import EXTRA_KEYS, RESULT_KEYS, sim_wall_s, write_summary
from .sweep_report import build_sweep_report

KEYS = ["vehicle.speed_kmh", "road.surface", "road.seed"]


def collect(root: Path) -> Path:
    rows = []
    for d in sorted(p for p in Path(root).iterdir() if p.is_dir() and p.name != "report"):
        res_p = d / "results.json"
        if not res_p.is_file():
            rows.append({"vehicle.speed_kmh": None, "road.surface": d.name, "road.seed": None,
                         **{k: None for k in RESULT_KEYS},
                         "wall_s": None, "status": "failed: no results.json"})
            continue
        res = json.loads(res_p.read_text())
        row = {"vehicle.speed_kmh": res["speed_kmh"], "road.surface": res["surface"],
               "road.seed": res.get("road_seed")}
        row.update({k: res.get(k) for k in RESULT_KEYS + EXTRA_KEYS})
        row.update(wall_s=sim_wall_s(d), invocation_wall_s=None, status="ok", run_dir=str(d))
        rows.append(row)
    path = write_summary(Path(root), KEYS, rows)
    build_sweep_report(Path(root), KEYS, rows)
    return path


if __name__ == "__main__":
    print(collect(Path(sys.argv[1] if len(sys.argv) > 1 else "runs/sweep")))
