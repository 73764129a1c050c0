"""Solver benchmark: ns per element per time step (issue 4).

``run_bench(n_elements=50000, threads=2)`` builds a hex block (Yeoh + 3-term Prony +
Rayleigh beta + hourglass stiffness + bulk viscosity, one cord layer on the top face),
and measures: the hex kernel alone on 1 thread, the whole step (hex kernel, membranes,
CSR gather, nodal update, energies) on 1 thread and on ``threads`` threads, and the
first-call (compile or cache-load) time.  ``python -m tirerr_cli.solver.bench`` prints JSON.
"""

from __future__ import annotations

import json
import math
import time

import numba
import numpy as np

from .hex8 import hex_forces
from .meshes import box_mesh, select
from .model import Material, Model


def _model(n_elements):
    n = max(round(n_elements ** (1 / 3)), 2)
    L = 0.1
    X, conn = box_mesh(n, n, n, L, L, L)
    mat = Material(density=1100.0, C10=0.5e6, C20=-0.02e6, C30=0.003e6, bulk_to_shear=20.0,
                   prony_g=(0.2, 0.1, 0.05), prony_tau=(1e-4, 1e-3, 1e-2), beta=1e-7,
                   hourglass=0.1)
    m = Model(X)
    m.add_hexes(conn, m.add_material(mat))
    # one cord layer on the top face
    top = select(X, 2, L)
    k = np.arange(n * n)
    i, j = k % n, k // n
    nid = lambda a, b: top[0] + a + (n + 1) * b
    quads = np.stack([nid(i, j), nid(i + 1, j), nid(i + 1, j + 1), nid(i, j + 1)], 1)
    m.add_membranes(quads, 200e9, 0.2e-6, 1e-3, 1.5, angle_deg=20.0)
    m.fix(select(X, 2, 0.0), "xyz")
    rng = np.random.default_rng(0)
    m.set_initial_velocity(1e-3 * rng.standard_normal((len(X), 3)))
    return m, n


_COMPILE_SNIPPET = """
import time, numpy as np
t0 = time.perf_counter()
from tirerr_cli.solver.bench import _model
m, n = _model(8)
m.set_dt(None)
m.run(2, history_every=1)
print(time.perf_counter() - t0)
"""


def measure_compile_s():
    """Wall time of a tiny run in a fresh process with an EMPTY numba cache: the time to
    compile every kernel (import and the tiny run itself are negligible)."""
    import os
    import subprocess
    import sys
    import tempfile
    with tempfile.TemporaryDirectory() as d:
        env = dict(os.environ, NUMBA_CACHE_DIR=d)
        out = subprocess.run([sys.executable, "-c", _COMPILE_SNIPPET], env=env,
                             capture_output=True, text=True, check=True)
    return float(out.stdout.strip().splitlines()[-1])


def run_bench(n_elements=50000, threads=2, n_kernel=20, n_steps=20, measure_compile=True):
    """Returns a dict of timings; see the module docstring.  ``compile_s`` is measured in a
    subprocess with an empty numba cache (set measure_compile=False to skip, ~1-2 min)."""
    t0 = time.perf_counter()
    m, _n = _model(n_elements)
    t1 = time.perf_counter()
    m.set_dt(None)                  # element + global (power-iteration) estimate
    t_dt = time.perf_counter() - t1
    t_build = time.perf_counter() - t0
    E = m.n_hex
    nthreads_max = numba.config.NUMBA_NUM_THREADS
    numba.set_num_threads(1)
    t0 = time.perf_counter()
    m.run(1, history_every=1)                  # compiles (or loads the cache)
    first_call_s = time.perf_counter() - t0
    compile_s = measure_compile_s() if measure_compile else float("nan")
    MA, ST = m._MA, m._ST

    def kernel():
        hex_forces(ST.x, ST.v, MA.conn, MA.Bj, MA.V0, MA.L0, MA.hB, MA.khg, ST.H, ST.S0old, MA.h_lo,
                   MA.h_hi, MA.h_mat, MA.matp, MA.prony_g, MA.prony_tau, m.dt, ST.slots, ST.hp,
                   ST.minJ, ST.minJ_e, True)

    def timed(f, reps, nrep=3):
        best = math.inf
        for _ in range(nrep):
            t = time.perf_counter()
            f(reps)
            best = min(best, time.perf_counter() - t)
        return best / reps

    kernel()
    t_kernel = timed(lambda r: [kernel() for _ in range(r)], n_kernel)
    t_step1 = timed(lambda r: m.run(r, history_every=r, energy_tol=0.0), n_steps)
    res = {"n_elements": E, "n_membranes": len(m._mconn), "n_nodes": m.n_nodes,
               "threads": int(threads), "compile_s": compile_s, "first_run_call_s": first_call_s,
               "build_s": t_build, "dt_estimate_s": t_dt,
               "dt": m.dt,
               "slp_vectorize": bool(numba.config.SLP_VECTORIZE),  # which build was timed
               "kernel_ns_per_element_cycle": t_kernel / E * 1e9,
               "step_ns_per_element_cycle": t_step1 / E * 1e9}
    nt = min(int(threads), nthreads_max)
    numba.set_num_threads(nt)
    kernel()
    t_kernel_n = timed(lambda r: [kernel() for _ in range(r)], n_kernel)
    t_stepn = timed(lambda r: m.run(r, history_every=r, energy_tol=0.0), n_steps)
    res.update({f"kernel_ns_per_element_cycle_{nt}_threads": t_kernel_n / E * 1e9,
                f"step_ns_per_element_cycle_{nt}_threads": t_stepn / E * 1e9,
                f"speedup_{nt}_threads": t_step1 / t_stepn,
                "speedup_2_threads": t_step1 / t_stepn if nt == 2 else float("nan"),
                "kernel_speedup_threads": t_kernel / t_kernel_n})
    per_elem = sum(getattr(MA, k).nbytes for k in ("conn", "Bj", "V0", "L0", "hB", "khg"))
    per_elem += ST.H.nbytes + ST.S0old.nbytes + 8 * E * 3 * 8      # + the force slots
    node_bytes = sum(a.nbytes for a in (ST.x, ST.v, ST.fn, MA.m, MA.mphys, MA.am, MA.bc_code,
                                        MA.bc_val, MA.bc_amp, MA.bc_group, MA.node_rb,
                                        MA.node_ptr, MA.node_slot))
    res.update(memory_bytes_per_element=per_elem / E,
               memory_bytes_per_element_incl_nodes=(per_elem + node_bytes) / E,
               note="machine shared with other jobs: timings and speed-ups are noisy; "
                    "compile_s = all kernels compiled from an empty cache; build_s includes "
                    "the stable-step estimate (dt_estimate_s)")
    numba.set_num_threads(nthreads_max)
    return res


if __name__ == "__main__":
    import sys
    n = int(sys.argv[1]) if len(sys.argv) > 1 else 50000
    print(json.dumps(run_bench(n), indent=2))
