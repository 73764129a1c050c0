"""Deterministic assembly: per-element force slots gathered per node through a CSR table.

Element kernels write their nodal forces into private slots (no two threads write the
same address, no atomics); ``gather`` then sums, for every node, the slots listed in
``node_slot[node_ptr[i]:node_ptr[i+1]]`` in that fixed order.  Both loops run in
parallel, and since every sum has a fixed order the result is bit-for-bit the same for
any thread count.  Energies are reduced per fixed chunk (``chunks``), independent of the
thread count, then summed serially in chunk order.
"""

import math

import numpy as np
from numba import njit, prange

from .constitutive import JIT
from .loads import amp_eval

NP_KE, NP_DA, NP_WG, NP_WR, NP_DA_L, NP_WG_L, NP_WR_L = range(7)
N_NP = 7


def build_csr(n_nodes, slot_nodes):
    """CSR node -> slot list from the node index of every slot (slot order kept)."""
    slot_nodes = np.asarray(slot_nodes, dtype=np.int64)
    order = np.argsort(slot_nodes, kind="stable")
    counts = np.bincount(slot_nodes, minlength=n_nodes)
    ptr = np.zeros(n_nodes + 1, dtype=np.int64)
    np.cumsum(counts, out=ptr[1:])
    return ptr, order.astype(np.int64)


def chunks(n, size, groups=None):
    """Fixed chunk ranges [lo, hi) of at most ``size`` items that never straddle a group
    boundary (``groups``: sorted group id per item).  Returns lo, hi, group of each chunk."""
    if n == 0:
        z = np.zeros(0, dtype=np.int64)
        return z, z.copy(), z.copy()
    if groups is None:
        groups = np.zeros(n, dtype=np.int64)
    groups = np.asarray(groups)
    bounds = np.flatnonzero(np.diff(groups)) + 1
    starts = np.concatenate([[0], bounds])
    ends = np.concatenate([bounds, [n]])
    lo, hi, gr = [], [], []
    for s, e in zip(starts, ends):
        k = math.ceil((e - s) / size)
        cut = np.linspace(s, e, k + 1).round().astype(np.int64)
        lo.extend(cut[:-1])
        hi.extend(cut[1:])
        gr.extend([groups[s]] * k)
    return (np.asarray(lo, dtype=np.int64), np.asarray(hi, dtype=np.int64),
            np.asarray(gr, dtype=np.int64))


@njit(parallel=True, **JIT)
def gather(slots, node_ptr, node_slot, chunk_lo, chunk_hi, fn):
    """fn[i] = sum of the slot forces of node i, in CSR order."""
    for c in prange(chunk_lo.shape[0]):
        for i in range(chunk_lo[c], chunk_hi[c]):
            s0 = 0.0
            s1 = 0.0
            s2 = 0.0
            for j in range(node_ptr[i], node_ptr[i + 1]):
                k = node_slot[j]
                s0 += slots[k, 0]
                s1 += slots[k, 1]
                s2 += slots[k, 2]
            fn[i, 0] = s0
            fn[i, 1] = s1
            fn[i, 2] = s2


@njit(parallel=True, **JIT)
def node_update(x, v, fn, m, mphys, am, grav, node_rb, bc_code, bc_val, bc_amp, bc_group,
                akind, apar, aoff, atab_t, atab_a, t, dt, dt_prev, chunk_lo, chunk_hi,
                partial, react, bad_node):
    """Central difference for the nodes that are not rigid-body slaves (PHYSICS §3).

    v^{n+1/2} = v^{n-1/2} + dt_n (f + m_phys g - alpha m v^{n-1/2}) / m, dt_n = (dt_prev+dt)/2;
    fixed / prescribed dofs take their value and the reaction m dv/dt_n - f is summed per
    bc group; x^{n+1} = x^n + dt v^{n+1/2}.  Energies per chunk: kinetic 1/2 m v^- . v^+,
    Rayleigh-alpha dissipation, gravity and reaction work accumulated with the midpoint
    displacement (dt_prev v^- + dt v^+)/2, plus the 'lead' part 1/2 dt v^+ f^n of the
    current step: subtracting it gives exactly the trapezoid sum up to x^n, which balances
    the kinetic energy 1/2 m v^{n-1/2}.v^{n+1/2} and the state energies at x^n.
    """
    dtn = 0.5 * (dt + dt_prev) if dt_prev > 0.0 else dt   # start: v0 taken as v^{-1/2}
    th = t + 0.5 * dt
    ng3 = react.shape[1]
    for c in prange(chunk_lo.shape[0]):
        ke = 0.0
        da = 0.0
        wg = 0.0
        wr = 0.0
        dal = 0.0
        wgl = 0.0
        wrl = 0.0
        bad = -1
        for k in range(ng3):
            react[c, k] = 0.0
        for i in range(chunk_lo[c], chunk_hi[c]):
            if node_rb[i] != -1:
                continue
            mi = m[i]
            for k in range(3):
                vo = v[i, k]
                f = fn[i, k] + mphys[i] * grav[k] - am[i] * vo
                code = bc_code[i, k]
                if code == 0:
                    vn = vo + dtn * f / mi
                elif code == 1:
                    vn = 0.0
                else:
                    vn = bc_val[i, k] * amp_eval(akind, apar, aoff, atab_t, atab_a,
                                                 bc_amp[i, k], th)
                h = 0.5 * (dt_prev * vo + dt * vn)
                hl = 0.5 * dt * vn
                ke += 0.5 * mi * vo * vn
                wg += mphys[i] * grav[k] * h
                wgl += mphys[i] * grav[k] * hl
                da += am[i] * vo * h
                dal += am[i] * vo * hl
                if code != 0:
                    R = mi * (vn - vo) / dtn - f
                    wr += R * h
                    wrl += R * hl
                    g = bc_group[i, k]
                    if g >= 0:
                        react[c, 3 * g + k] += R
                if not math.isfinite(vn):
                    bad = i
                v[i, k] = vn
                x[i, k] += dt * vn
        partial[c, NP_KE] = ke
        partial[c, NP_DA] = da
        partial[c, NP_WG] = wg
        partial[c, NP_WR] = wr
        partial[c, NP_DA_L] = dal
        partial[c, NP_WG_L] = wgl
        partial[c, NP_WR_L] = wrl
        bad_node[c] = bad
