"""4-node rebar membranes: one family of cords per layer (PHYSICS §1.4).

Fibre stress from the Green strain along the cord, S_f = (E_c A_c / s) a0.E.a0, a force per
unit (reference) width, optionally multiplied by ``compression_factor`` when a0.E.a0 < 0
(cords buckle).  With t = F a0 = sum_a (dN_a/ds) x_a (s = arc length along a0 in the
reference configuration) the fibre Green strain is (t.t - 1)/2 and the nodal forces are
f_a = int S_f (dN_a/ds) t dA0 -- a bar along the cord through each Gauss point.

Integration: 2x2 Gauss.  A one-point quad membrane samples the cord strain only at the
centre, so the mode in which the cord strain varies linearly across the element (the
in-plane bending of a belt, which sets the footprint shape) and the two bilinear modes
would be zero-energy and need their own hourglass control; 2x2 has no spurious modes for a
single fibre family, and membranes are a small fraction of the elements, so the 4x cost of
this cheap kernel is negligible next to the hexes.
"""

import math

import numpy as np
from numba import njit, prange

from .constitutive import JIT_FAST

QXI = np.array([[-1, -1], [1, -1], [1, 1], [-1, 1]], dtype=np.float64)
MP_EL = 0
N_MP = 1


def _qshape(xi, eta):
    N = 0.25 * (1 + QXI[:, 0] * xi) * (1 + QXI[:, 1] * eta)
    dN = np.empty((4, 2))
    dN[:, 0] = 0.25 * QXI[:, 0] * (1 + QXI[:, 1] * eta)
    dN[:, 1] = 0.25 * QXI[:, 1] * (1 + QXI[:, 0] * xi)
    return N, dN


def _unit(v):
    return v / np.linalg.norm(v, axis=-1, keepdims=True)


def reference_data(X, quads, direction=None, angle_deg=None):
    """Cord derivative d (M,4gp,4) = dN_a/ds, area weights w (M,4), lumping weights (M,4),
    cord directions a0 (M,3) and areas (M,)."""
    Xe = X[quads]
    M = len(quads)
    _, dc = _qshape(0.0, 0.0)
    Xxi = np.einsum("mai,a->mi", Xe, dc[:, 0])
    Xeta = np.einsum("mai,a->mi", Xe, dc[:, 1])
    n = _unit(np.cross(Xxi, Xeta))
    if direction is not None:
        a0 = np.broadcast_to(np.asarray(direction, dtype=float), (M, 3)).copy()
    else:
        th = np.deg2rad(np.broadcast_to(np.asarray(0.0 if angle_deg is None else angle_deg,
                                                   dtype=float), (M,)))
        e1 = Xe[:, 1] - Xe[:, 0]
        e1 = _unit(e1 - np.sum(e1 * n, axis=1, keepdims=True) * n)
        e2 = np.cross(n, e1)
        a0 = np.cos(th)[:, None] * e1 + np.sin(th)[:, None] * e2
    a0 = a0 - np.sum(a0 * n, axis=1, keepdims=True) * n
    if np.any(np.linalg.norm(a0, axis=1) < 1e-12):
        raise ValueError("cord direction normal to a membrane element")
    a0 = _unit(a0)
    g = 1.0 / math.sqrt(3.0)
    d = np.zeros((M, 4, 4))
    w = np.zeros((M, 4))
    mw = np.zeros((M, 4))
    for k, s in enumerate(QXI):
        N, dN = _qshape(g * s[0], g * s[1])
        Xx = np.einsum("mai,a->mi", Xe, dN[:, 0])
        Xy = np.einsum("mai,a->mi", Xe, dN[:, 1])
        ng = _unit(np.cross(Xx, Xy))
        ag = _unit(a0 - np.sum(a0 * ng, axis=1, keepdims=True) * ng)
        bg = np.cross(ng, ag)
        j11 = np.sum(Xx * ag, 1)
        j12 = np.sum(Xx * bg, 1)
        j21 = np.sum(Xy * ag, 1)
        j22 = np.sum(Xy * bg, 1)
        det = j11 * j22 - j12 * j21
        if np.any(det <= 0):
            raise ValueError("degenerate membrane element")
        # [dN/ds, dN/dt] = J2^-1 [dN/dxi, dN/deta];  only d/ds is needed
        d[:, k, :] = (j22[:, None] * dN[None, :, 0] - j12[:, None] * dN[None, :, 1]) / det[:, None]
        w[:, k] = det
        mw += det[:, None] * N[None, :]
    return {"d": d, "w": w, "mass_w": mw, "a0": a0, "area": w.sum(1)}


@njit(parallel=True, **JIT_FAST)
def membrane_forces(x, mconn, md, mw, mlayer, lay_k, lay_cf, chunk_lo, chunk_hi, slot0,
                    slots, partial):
    """Cord forces into slots[slot0 + 4m + a]; partial[c, 0] = stored cord energy (state)."""
    for c in prange(chunk_lo.shape[0]):
        eel = 0.0
        for m in range(chunk_lo[c], chunk_hi[c]):
            L = mlayer[m]
            k = lay_k[L]
            cf = lay_cf[L]
            n0 = mconn[m, 0]
            n1 = mconn[m, 1]
            n2 = mconn[m, 2]
            n3 = mconn[m, 3]
            f00 = 0.0
            f01 = 0.0
            f02 = 0.0
            f10 = 0.0
            f11 = 0.0
            f12 = 0.0
            f20 = 0.0
            f21 = 0.0
            f22 = 0.0
            f30 = 0.0
            f31 = 0.0
            f32 = 0.0
            for g in range(4):
                d0 = md[m, g, 0]
                d1 = md[m, g, 1]
                d2 = md[m, g, 2]
                d3 = md[m, g, 3]
                tx = d0 * x[n0, 0] + d1 * x[n1, 0] + d2 * x[n2, 0] + d3 * x[n3, 0]
                ty = d0 * x[n0, 1] + d1 * x[n1, 1] + d2 * x[n2, 1] + d3 * x[n3, 1]
                tz = d0 * x[n0, 2] + d1 * x[n1, 2] + d2 * x[n2, 2] + d3 * x[n3, 2]
                eps = 0.5 * (tx * tx + ty * ty + tz * tz - 1.0)
                ke = k if eps >= 0.0 else k * cf
                w = mw[m, g]
                eel += 0.5 * w * ke * eps * eps
                s = w * ke * eps
                sx = s * tx
                sy = s * ty
                sz = s * tz
                f00 += d0 * sx
                f01 += d0 * sy
                f02 += d0 * sz
                f10 += d1 * sx
                f11 += d1 * sy
                f12 += d1 * sz
                f20 += d2 * sx
                f21 += d2 * sy
                f22 += d2 * sz
                f30 += d3 * sx
                f31 += d3 * sy
                f32 += d3 * sz
            b = slot0 + 4 * m
            slots[b, 0] = -f00
            slots[b, 1] = -f01
            slots[b, 2] = -f02
            slots[b + 1, 0] = -f10
            slots[b + 1, 1] = -f11
            slots[b + 1, 2] = -f12
            slots[b + 2, 0] = -f20
            slots[b + 2, 1] = -f21
            slots[b + 2, 2] = -f22
            slots[b + 3, 0] = -f30
            slots[b + 3, 1] = -f31
            slots[b + 3, 2] = -f32
        partial[c, MP_EL] = eel
