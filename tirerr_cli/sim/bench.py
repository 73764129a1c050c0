"""Cost of the tyre model's step, split: everything, without road contact, and the rim and
quarter-car update alone (issue: contact and rim coupling must not cost more than 20 % of the
step).  The rim cannot be taken out of a running model (the tyre would fly off), so its kernel
(`rigid_update`: gather of the slave-node forces, rigid-body and quarter-car integration,
scatter of the slave motion) is timed by itself on the model's own arrays.

    python -m tirerr_cli.sim.bench RUN_DIR [n_steps]

RUN_DIR must hold materials.h5, mesh.h5 and road.h5 (e.g. runs/quickstart after `make run`).
"""

from __future__ import annotations

import json
import sys
import time
from pathlib import Path

import numpy as np

from ..artefacts import read_config_yaml
from ..config import validate
from .inputs import load_materials, load_mesh, load_road
from .tyre import PhaseSpec, TyreModelFactory


def _time(model, n_steps: int) -> float:
    model.run(10, history_every=10)  # compile / warm up
    t0 = time.perf_counter()
    model.run(n_steps, history_every=50, chunk=n_steps)
    return (time.perf_counter() - t0) / n_steps


def _time_rim(model, n_steps: int) -> float:
    """Seconds per call of the rim + quarter-car kernel, on the model's arrays (it advances the
    rigid bodies of a throw-away model: the timing is what matters here).  Each call from
    Python adds the dispatch overhead that the compiled time loop does not pay, so this is
    an upper bound of the share."""
    from ..solver.integrator import SC_DT, SC_DTPREV, SC_T, rim_update

    M, S = model._MA, model._ST

    def once():
        rim_update(M, S, S.scal[SC_T], S.scal[SC_DT], S.scal[SC_DTPREV])

    once()
    t0 = time.perf_counter()
    for _ in range(n_steps):
        once()
    return (time.perf_counter() - t0) / n_steps


def run_bench(run_dir: Path, n_steps: int = 1000) -> dict:
    import yaml

    run_dir = Path(run_dir)
    cfg = validate(yaml.safe_load(read_config_yaml(run_dir / "mesh.h5")))
    mesh, mats, road = load_mesh(run_dir / "mesh.h5"), load_materials(run_dir / "materials.h5"), load_road(run_dir / "road.h5")
    fac = TyreModelFactory(cfg, mesh, mats, road)
    # road 1 mm under the unloaded tread: every contact node is searched and its gap evaluated
    # each step (the cost that scales with the contact set); the few active footprint nodes of
    # a loaded tyre add little to that
    datum = float(mesh.nodes_m[fac.tread_nodes, 2].min()) - 1e-3
    out = {"n_hex": int(mesh.hex.shape[0]), "n_membranes": int(sum(len(m) for m in mesh.membranes.values())),
           "n_contact_nodes": int(len(fac.tread_nodes))}
    full = fac.build(PhaseSpec("roll", None, "rolling", True), datum)
    full.set_dt(None)
    t_full = _time(full, n_steps)
    no_contact = fac.build(PhaseSpec("roll", None, "rolling", True), datum)
    no_contact.set_road(fac.road_polyline(datum), np.zeros(0, np.int64))
    no_contact.set_dt(full.dt)
    t_nc = _time(no_contact, n_steps)
    t_rim = _time_rim(full, n_steps)
    out.update(
        step_s=t_full,
        step_ns_per_element=t_full / out["n_hex"] * 1e9,
        step_without_contact_s=t_nc,
        contact_share=(t_full - t_nc) / t_full,
        rim_s=t_rim,
        rim_share=t_rim / t_full,
        contact_and_rim_share=(t_full - t_nc + t_rim) / t_full,
        n_rim_nodes=int(len(fac.rim_nodes)),
        threads=full.num_threads,
    )
    return out


if __name__ == "__main__":
    rd = Path(sys.argv[1] if len(sys.argv) > 1 else "runs/quickstart")
    n = int(sys.argv[2]) if len(sys.argv) > 2 else 1000
    print(json.dumps(run_bench(rd, n), indent=2))
