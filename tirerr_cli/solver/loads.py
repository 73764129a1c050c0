"""Amplitudes and follower pressure on quad faces (PHYSICS §3 "Inflation").

Amplitude tables (all numba arrays): kind 0 constant 1, 1 linear ramp 0->1 over
[t0, t0+tr], 2 smooth step 10s^3-15s^4+6s^5 over the same window (zero velocity and
acceleration at both ends, as Abaqus SMOOTH STEP), 3 piecewise-linear table.

Pressure: for the bilinear face x = a0 + a1 xi + a2 eta + a3 xi eta the area vector
x_xi x x_eta = a1 x a2 + (a1 x a3) xi + (a3 x a2) eta is linear, so the consistent nodal
force f_a = -p int N_a (x_xi x x_eta) dxi deta has the closed form
-p [a1 x a2 + (a1 x a3) xi_a/3 + (a3 x a2) eta_a/3]  (exact, no quadrature).
"""

import numpy as np
from numba import njit, prange

from .constitutive import JIT, JIT_FAST


@njit(**JIT)
def amp_eval(kinds, par, off, tab_t, tab_a, k, t):
    """Value of amplitude k at time t."""
    if k < 0:
        return 1.0
    kind = kinds[k]
    if kind == 0:
        return 1.0
    if kind == 1 or kind == 2:
        tr = par[k, 1]
        s = (t - par[k, 0]) / tr if tr > 0.0 else 1.0
        if s <= 0.0:
            return 0.0
        if s >= 1.0:
            return 1.0
        if kind == 1:
            return s
        return s * s * s * (10.0 + s * (-15.0 + 6.0 * s))
    lo = off[k]
    hi = off[k + 1]
    if t <= tab_t[lo]:
        return tab_a[lo]
    if t >= tab_t[hi - 1]:
        return tab_a[hi - 1]
    for i in range(lo, hi - 1):
        if t <= tab_t[i + 1]:
            w = (t - tab_t[i]) / (tab_t[i + 1] - tab_t[i])
            return tab_a[i] + w * (tab_a[i + 1] - tab_a[i])
    return tab_a[hi - 1]


@njit(**JIT_FAST)
def _face_force(x, f, faces, p, ox, oy, oz, use_off):
    """Nodal forces of one face (12-tuple).  (ox,oy,oz) per node offsets are applied when
    use_off (positions at the previous step: x - dt v), passed via the v array."""
    n0 = faces[f, 0]
    n1 = faces[f, 1]
    n2 = faces[f, 2]
    n3 = faces[f, 3]
    p0 = (x[n0, 0] - use_off * ox[n0, 0], x[n0, 1] - use_off * ox[n0, 1],
          x[n0, 2] - use_off * ox[n0, 2])
    p1 = (x[n1, 0] - use_off * ox[n1, 0], x[n1, 1] - use_off * ox[n1, 1],
          x[n1, 2] - use_off * ox[n1, 2])
    p2 = (x[n2, 0] - use_off * ox[n2, 0], x[n2, 1] - use_off * ox[n2, 1],
          x[n2, 2] - use_off * ox[n2, 2])
    p3 = (x[n3, 0] - use_off * ox[n3, 0], x[n3, 1] - use_off * ox[n3, 1],
          x[n3, 2] - use_off * ox[n3, 2])
    a1 = (0.25 * (-p0[0] + p1[0] + p2[0] - p3[0]), 0.25 * (-p0[1] + p1[1] + p2[1] - p3[1]),
          0.25 * (-p0[2] + p1[2] + p2[2] - p3[2]))
    a2 = (0.25 * (-p0[0] - p1[0] + p2[0] + p3[0]), 0.25 * (-p0[1] - p1[1] + p2[1] + p3[1]),
          0.25 * (-p0[2] - p1[2] + p2[2] + p3[2]))
    a3 = (0.25 * (p0[0] - p1[0] + p2[0] - p3[0]), 0.25 * (p0[1] - p1[1] + p2[1] - p3[1]),
          0.25 * (p0[2] - p1[2] + p2[2] - p3[2]))
    c0 = (a1[1] * a2[2] - a1[2] * a2[1], a1[2] * a2[0] - a1[0] * a2[2],
          a1[0] * a2[1] - a1[1] * a2[0])
    cx = (a1[1] * a3[2] - a1[2] * a3[1], a1[2] * a3[0] - a1[0] * a3[2],
          a1[0] * a3[1] - a1[1] * a3[0])
    ce = (a3[1] * a2[2] - a3[2] * a2[1], a3[2] * a2[0] - a3[0] * a2[2],
          a3[0] * a2[1] - a3[1] * a2[0])
    r = -p
    t = 1.0 / 3.0
    # xi_a = (-1, 1, 1, -1), eta_a = (-1, -1, 1, 1)
    return (r * (c0[0] - t * cx[0] - t * ce[0]), r * (c0[1] - t * cx[1] - t * ce[1]),
            r * (c0[2] - t * cx[2] - t * ce[2]),
            r * (c0[0] + t * cx[0] - t * ce[0]), r * (c0[1] + t * cx[1] - t * ce[1]),
            r * (c0[2] + t * cx[2] - t * ce[2]),
            r * (c0[0] + t * cx[0] + t * ce[0]), r * (c0[1] + t * cx[1] + t * ce[1]),
            r * (c0[2] + t * cx[2] + t * ce[2]),
            r * (c0[0] - t * cx[0] + t * ce[0]), r * (c0[1] - t * cx[1] + t * ce[1]),
            r * (c0[2] - t * cx[2] + t * ce[2]))


@njit(parallel=True, **JIT_FAST)
def pressure_forces(x, v, faces, fp, famp, akind, apar, aoff, atab_t, atab_a, t, dt_prev,
                    chunk_lo, chunk_hi, slot0, slots, partial):
    """Follower-pressure nodal forces at x^n, t^n into slots[slot0+4f+a]; partial[c,0]
    = trapezoid work increment 1/2 (f^{n-1} + f^n) . (x^n - x^{n-1}), f^{n-1} recomputed
    from x^{n-1} = x^n - dt_prev v^{n-1/2} (no stored forces)."""
    # the amplitudes at t^n and t^{n-1} once per step, not twice per face (the last entry
    # stands for 'no amplitude', k = -1)
    na = akind.shape[0]
    a_now = np.ones(na + 1)
    a_old = np.ones(na + 1)
    for k in range(na):
        a_now[k] = amp_eval(akind, apar, aoff, atab_t, atab_a, k, t)
        a_old[k] = amp_eval(akind, apar, aoff, atab_t, atab_a, k, t - dt_prev)
    for c in prange(chunk_lo.shape[0]):
        w = 0.0
        for f in range(chunk_lo[c], chunk_hi[c]):
            k = famp[f] if famp[f] >= 0 else na
            p = fp[f] * a_now[k]
            fn = _face_force(x, f, faces, p, v, v, v, 0.0)
            b = slot0 + 4 * f
            for a in range(4):
                slots[b + a, 0] = fn[3 * a]
                slots[b + a, 1] = fn[3 * a + 1]
                slots[b + a, 2] = fn[3 * a + 2]
            if dt_prev > 0.0:
                po = fp[f] * a_old[k]
                fo = _face_force(x, f, faces, po, v, v, v, dt_prev)
                for a in range(4):
                    nd = faces[f, a]
                    for i in range(3):
                        w += 0.5 * (fn[3 * a + i] + fo[3 * a + i]) * dt_prev * v[nd, i]
        partial[c, 0] = w


def face_forces_np(X, face, p):
    """Reference implementation (2x2 Gauss) used by the tests: nodal forces (4,3)."""
    X = np.asarray(X, float)[face]
    g = 1 / np.sqrt(3)
    out = np.zeros((4, 3))
    xi_a = np.array([-1, 1, 1, -1.0])
    eta_a = np.array([-1, -1, 1, 1.0])
    for s in (-g, g):
        for r in (-g, g):
            N = 0.25 * (1 + xi_a * s) * (1 + eta_a * r)
            dxi = 0.25 * xi_a * (1 + eta_a * r)
            deta = 0.25 * eta_a * (1 + xi_a * s)
            n = np.cross(dxi @ X, deta @ X)
            out += -p * N[:, None] * n[None, :]
    return out
