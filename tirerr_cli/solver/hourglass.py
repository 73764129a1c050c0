"""Physical hourglass stabilisation of the one-point hexahedron: bending that is as stiff and
dissipates as the material makes it (issue: the tyre validated; PHYSICS §1).

The Flanagan-Belytschko stiffness form (hex8.py) gives the four hourglass modes an isotropic
spring k = kappa (8/3) mu V sum|dN|^2: one layer of elements then bends with a stiffness set by
kappa, not by the material, and the bending never reaches the Prony branches. Here the
stiffness of each mode is the strain energy of the linear strain field the mode carries in
the element (the assumed-strain idea of Belytschko & Bindeman 1993 and Puso 2000), written in
the element's corotated frame:

* the frame e1, e2, e3 is Gram-Schmidt of the current Jacobian columns dx/dxi, dx/deta,
  dx/dzeta; a, b, c are the reference half-lengths |dX/dxi|, ... The local amplitudes
  d_{i alpha} = e_i . q_alpha, with q_alpha the FB hourglass vectors (for a rectangular element
  d is the amplitude of the displacement field u_i = d h_alpha(xi, eta, zeta)).
* bending: the normal strain of mode (i, alpha) where alpha depends on the coordinate i, e.g.
  u_1 = d xi eta gives eps_11 = d eta / a. The shear strain such a mode also shows (d xi / b)
  is the parasitic shear of the bilinear element in bending (what locks a fully integrated
  hex); it is left out. The normal strains that vary along the same coordinate pair up in a
  plane-stress block about that coordinate, E/(1-nu^2) [[1, nu], [nu, 1]]: a free lateral
  strain then gives the beam's E, a held one the plate's E/(1-nu^2). Energy over the element:
  (V/3) because the mean of eta^2 over the element is 1/3.
* twist: the modes whose displacement is normal to both of their coordinates (u_3 = d xi eta,
  u_1 = d eta zeta, u_2 = d xi zeta) carry shear strains; these combine (gamma_13 from u_3 and
  u_1, ...) and are kept in full, so a plate's twist w = k x y with its in-plane companions has
  zero transverse shear and the exact twisting shear.
* the fourth mode xi eta zeta: its normal strains, uniaxial modulus E, mean (V/9).

For a rectangular element these strain fields are those of pure bending and twist, so one
element through the thickness bends exactly (no kappa); on distorted elements the same
formulas act on the corotated amplitudes. The stiffness is proportional to the shear modulus
(E and E/(1-nu^2) are 3 mu and 4 mu within 2 % for bulk/shear >= 20), so the generalised
hourglass forces relax with the material's Prony series exactly as the deviatoric stress does
(PHYSICS §1.2): P0 = K d with the instantaneous moduli, P = (1 - sum g) P0 + sum h_i,
h_i <- a_i h_i + b_i (P0^n - P0^(n-1)). The branch dashpots dissipate h_i^T (g_i tau_i K)^-1
h_i per unit time: that is the bending loss the one-layer mesh was missing.

Energy booking: the long-term part (1 - sum g) 1/2 d.P0 is the artificial (hourglass) energy,
a state function; the branch work and its dissipation go with the material's Prony work and
dissipation (internal and viscous energy), and so into the loss split by component.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit, prange

from .constitutive import JIT, JIT_FAST, prony_step_coeffs
from .hexcore import M_K0, M_MU0, M_SUMG, XI, _unwalsh, _walsh7

# per-chunk partial columns
HG_AE, HG_WPRONY, HG_VD = range(3)
N_HGP = 3
# the 12 local amplitudes d[i, alpha] are stored alpha-major: k = 3 alpha + i
N_HGC = 12


def half_lengths(X, conn) -> np.ndarray:
    """Reference half-lengths (E, 3): |dX/dxi|, |dX/deta|, |dX/dzeta| at the centroid."""
    Xe = X[conn]
    cols = np.einsum("eai,aj->eij", Xe, XI / 8.0)   # dX_i/dxi_j at the centroid
    return np.ascontiguousarray(np.linalg.norm(cols, axis=1))


def element_factors(X, conn, V0) -> np.ndarray:
    """What the kernels read per element (E, 4): the inverse reference half-lengths 1/a, 1/b, 1/c
    (half_lengths) and sqrt(V0), computed once: in the kernel they were three divisions and a
    square root per element and step (0.3 of the 4.4 ms of the hex kernel with the physical
    hourglass on the paper mesh, 1 thread)."""
    L = half_lengths(X, conn)
    return np.ascontiguousarray(np.column_stack([1.0 / L, np.sqrt(np.asarray(V0, float))]))


def moduli(mu, K):
    """(E, nu, E/(1-nu^2)) of an isotropic material with shear modulus mu and bulk modulus K."""
    E = 9.0 * K * mu / (3.0 * K + mu)
    nu = (3.0 * K - 2.0 * mu) / (2.0 * (3.0 * K + mu))
    return E, nu, E / (1.0 - nu * nu)


@njit(**JIT)
def local_forces(d, a, b, c, V, E, nu, Ep, mu, out):
    """P0 = K d in the element frame (the energy's gradient), and returns 1/2 d.K d.

    d, out: 12 amplitudes / forces, index 3 alpha + i (alpha: xi eta, eta zeta, xi zeta,
    xi eta zeta; i: 1, 2, 3 -> 0, 1, 2)."""
    s = V / 3.0
    sb = s * Ep
    # plane-stress pairs: (eps_11 ~ zeta: d[6] = (x, xi zeta), eps_22 ~ zeta: d[4] = (y, eta zeta))
    t1 = d[6] / a
    t2 = d[4] / b
    out[6] = sb * (t1 + nu * t2) / a
    out[4] = sb * (t2 + nu * t1) / b
    w = 0.5 * sb * (t1 * t1 + t2 * t2 + 2.0 * nu * t1 * t2)
    # (eps_11 ~ eta: d[0] = (x, xi eta), eps_33 ~ eta: d[5] = (z, eta zeta))
    t1 = d[0] / a
    t2 = d[5] / c
    out[0] = sb * (t1 + nu * t2) / a
    out[5] = sb * (t2 + nu * t1) / c
    w += 0.5 * sb * (t1 * t1 + t2 * t2 + 2.0 * nu * t1 * t2)
    # (eps_22 ~ xi: d[1] = (y, xi eta), eps_33 ~ xi: d[8] = (z, xi zeta))
    t1 = d[1] / b
    t2 = d[8] / c
    out[1] = sb * (t1 + nu * t2) / b
    out[8] = sb * (t2 + nu * t1) / c
    w += 0.5 * sb * (t1 * t1 + t2 * t2 + 2.0 * nu * t1 * t2)
    # twist: (z, xi eta) d[2], (x, eta zeta) d[3], (y, xi zeta) d[7]
    sm = s * mu
    y1 = d[2] / a + d[3] / c          # gamma_13 / eta
    y2 = d[2] / b + d[7] / c          # gamma_23 / xi
    y3 = d[3] / b + d[7] / a          # gamma_12 / zeta
    out[2] = sm * (y1 / a + y2 / b)
    out[3] = sm * (y1 / c + y3 / b)
    out[7] = sm * (y2 / c + y3 / a)
    w += 0.5 * sm * (y1 * y1 + y2 * y2 + y3 * y3)
    # xi eta zeta: normal strains only, uniaxial
    s4 = V / 9.0 * E
    out[9] = s4 * d[9] / (a * a)
    out[10] = s4 * d[10] / (b * b)
    out[11] = s4 * d[11] / (c * c)
    w += 0.5 * s4 * (d[9] * d[9] / (a * a) + d[10] * d[10] / (b * b) + d[11] * d[11] / (c * c))
    return w


@njit(**JIT)
def compliance_form(p, a, b, c, V, E, nu, Ep, mu):
    """p^T K^-1 p for generalised forces p (the inverse of local_forces' quadratic form): the
    tests' independent reference for the kernel's energy coordinates (to_energy_coords)."""
    s = V / 3.0
    r = 0.0
    for i1, l1, i2, l2 in ((6, a, 4, b), (0, a, 5, c), (1, b, 8, c)):
        p1 = p[i1] * l1
        p2 = p[i2] * l2
        r += p1 * p1 + p2 * p2 - 2.0 * nu * p1 * p2
    r /= s * Ep * (1.0 - nu * nu)
    # twist block K = s mu M^T M, M = [[A, C, 0], [B, 0, C], [0, B, A]] (A = 1/a, ...):
    # p^T K^-1 p = |M^-T p|^2 / (s mu), M^-1 = [[-BC, -AC, C^2], [-AB, A^2, -AC], [B^2, -AB, -BC]] / (-2ABC)
    A = 1.0 / a
    B = 1.0 / b
    C = 1.0 / c
    f = 1.0 / (-2.0 * A * B * C)
    y1 = f * (-B * C * p[2] - A * B * p[3] + B * B * p[7])
    y2 = f * (-A * C * p[2] + A * A * p[3] - A * B * p[7])
    y3 = f * (C * C * p[2] - A * C * p[3] - B * C * p[7])
    r += (y1 * y1 + y2 * y2 + y3 * y3) / (s * mu)
    s4 = V * E / 9.0
    return r + (p[9] * p[9] * a * a + p[10] * p[10] * b * b + p[11] * p[11] * c * c) / s4


@njit(**JIT_FAST)
def energy_scales(V, E, nu, Ep, mu):
    """The element's factors of K = L L^T: sqrt(V Ep / 3) (plane-stress pairs), sqrt(1 - nu^2),
    sqrt(V mu / 3) (twist), sqrt(V E / 9) (the xi eta zeta mode)."""
    return (math.sqrt(V * Ep / 3.0), math.sqrt(1.0 - nu * nu), math.sqrt(V * mu / 3.0),
            math.sqrt(V * E / 9.0))


@njit(**JIT_FAST)
def to_energy_coords(d, a, b, c, nu, ps, snu, tw, s4, z):
    """z = L^T d with K = L L^T (K: local_forces' stiffness): the amplitudes in coordinates
    where the stored energy is 1/2 |z|^2 and the forces P0 = K d are L z.

    The kernel keeps the amplitudes and the Prony branch forces in these coordinates: a
    branch's dissipation h^T (g tau K)^-1 h is then a sum of squares, and the recursion
    h <- a h + b (P0 - P0_old) reads h~ <- a h~ + b (z - z_old) (L is constant: reference
    half-lengths, volume and instantaneous moduli). Blocks as in local_forces: each
    plane-stress pair K = s Ep [[1/l1^2, nu/(l1 l2)], [., 1/l2^2]] by its Cholesky factor,
    the twist block K = s mu M^T M by L = sqrt(s mu) M^T, the xi eta zeta mode diagonal."""
    for i1, l1, i2, l2 in ((6, a, 4, b), (0, a, 5, c), (1, b, 8, c)):
        z[i1] = ps * (d[i1] / l1 + nu * d[i2] / l2)
        z[i2] = ps * snu * d[i2] / l2
    z[2] = tw * (d[2] / a + d[3] / c)
    z[3] = tw * (d[2] / b + d[7] / c)
    z[7] = tw * (d[3] / b + d[7] / a)
    z[9] = s4 * d[9] / a
    z[10] = s4 * d[10] / b
    z[11] = s4 * d[11] / c


@njit(**JIT_FAST)
def from_energy_coords(q, a, b, c, nu, ps, snu, tw, s4, p):
    """p = L q: generalised forces from energy coordinates (the transpose of to_energy_coords)."""
    for i1, l1, i2, l2 in ((6, a, 4, b), (0, a, 5, c), (1, b, 8, c)):
        p[i1] = ps * q[i1] / l1
        p[i2] = ps * (nu * q[i1] + snu * q[i2]) / l2
    p[2] = tw * (q[2] / a + q[3] / b)
    p[3] = tw * (q[2] / c + q[7] / b)
    p[7] = tw * (q[3] / c + q[7] / a)
    p[9] = s4 * q[9] / a
    p[10] = s4 * q[10] / b
    p[11] = s4 * q[11] / c


@njit(**JIT_FAST)
def _row4(A, r, k):
    """A[r, k:k+4] as a 4-tuple (the kernel's coordinates live in registers, not arrays)."""
    return (A[r, k], A[r, k + 1], A[r, k + 2], A[r, k + 3])


@njit(**JIT_FAST)
def _set_row4(A, r, k, t):
    A[r, k] = t[0]
    A[r, k + 1] = t[1]
    A[r, k + 2] = t[2]
    A[r, k + 3] = t[3]


@njit(**JIT_FAST)
def _axpby4(a, x, b, y):
    """a x + b y of 4-tuples."""
    return (a * x[0] + b * y[0], a * x[1] + b * y[1], a * x[2] + b * y[2], a * x[3] + b * y[3])


@njit(**JIT_FAST)
def _scale4(a, x):
    return (a * x[0], a * x[1], a * x[2], a * x[3])


@njit(**JIT_FAST)
def _dot4(x, y):
    return x[0] * y[0] + x[1] * y[1] + x[2] * y[2] + x[3] * y[3]


@njit(**JIT_FAST)
def _mode_amplitudes(gx, gy, gz, hB, e, al, fr):
    """The local amplitudes (e1, e2, e3 . q_alpha) of FB hourglass mode alpha, q_alpha =
    (h_alpha.x - G hB_alpha) / 8; fr: the frame e1, e2, e3 as a 9-tuple."""
    h0 = hB[e, al, 0]
    h1 = hB[e, al, 1]
    h2 = hB[e, al, 2]
    qx = 0.125 * (gx[3 + al] - (gx[0] * h0 + gx[1] * h1 + gx[2] * h2))
    qy = 0.125 * (gy[3 + al] - (gy[0] * h0 + gy[1] * h1 + gy[2] * h2))
    qz = 0.125 * (gz[3 + al] - (gz[0] * h0 + gz[1] * h1 + gz[2] * h2))
    return (fr[0] * qx + fr[1] * qy + fr[2] * qz, fr[3] * qx + fr[4] * qy + fr[5] * qz,
            fr[6] * qx + fr[7] * qy + fr[8] * qz)


@njit(inline="always", **JIT_FAST)
def phys_material(mu, K, sumg, prony_g_m, prony_tau_m, dt_prev, pk):
    """A material's constants for phys_element: (fel, nu, ps1, snu, tw1, s41), and the
    dissipation factors of its branches into pk (their recursion coefficients are the
    material's own, constitutive.prony_step_coeffs)."""
    E = 9.0 * K * mu / (3.0 * K + mu)
    nu = (3.0 * K - 2.0 * mu) / (2.0 * (3.0 * K + mu))
    Ep = E / (1.0 - nu * nu)
    # the element's factors are these times sqrt(V) (energy_scales)
    ps1, snu, tw1, s41 = energy_scales(1.0, E, nu, Ep, mu)
    for i in range(prony_g_m.shape[0]):
        g = prony_g_m[i]
        # 1/4: h^n + h^(n+1) is twice the mid-step
        pk[i] = dt_prev * 0.25 / (g * prony_tau_m[i]) if g > 0.0 else 0.0
    return 1.0 - sumg, nu, ps1, snu, tw1, s41


@njit(inline="always", **JIT_FAST)
def corotated_frame(gx, gy, gz):
    """The element's corotated frame (e1, e2, e3 as nine numbers): Gram-Schmidt of the Jacobian
    columns (dx/dxi = G[:, 0] / 8) from its butterfly sums; phys_element's and the strain-cycle
    method's (steady/cycle.py) one definition."""
    e1x, e1y, e1z = gx[0], gy[0], gz[0]
    r = 1.0 / math.sqrt(e1x * e1x + e1y * e1y + e1z * e1z)
    e1x *= r
    e1y *= r
    e1z *= r
    t = gx[1] * e1x + gy[1] * e1y + gz[1] * e1z
    e2x = gx[1] - t * e1x
    e2y = gy[1] - t * e1y
    e2z = gz[1] - t * e1z
    r = 1.0 / math.sqrt(e2x * e2x + e2y * e2y + e2z * e2z)
    e2x *= r
    e2y *= r
    e2z *= r
    return (e1x, e1y, e1z, e2x, e2y, e2z, e1y * e2z - e1z * e2y, e1z * e2x - e1x * e2z,
            e1x * e2y - e1y * e2x)


@njit(inline="always", **JIT_FAST)
def phys_element(gx, gy, gz, e, hB, Lf, zold, Hh, nact, pa, pb, pk, fel, nu, ps1, snu, tw1, s41,
                 update_history):
    """One element's physical hourglass from its butterfly sums gx, gy, gz (_walsh7 of the
    nodal coordinates): (long-term energy, branch work increment, branch dissipation
    increment, then the generalised forces Q_alpha / 8 as Qx0, Qy0, Qz0, ..., Qz3), the
    history advanced when update_history. Both kernels run it: hourglass_forces on its own,
    hex8.hex_hg_forces inside the element loop that already holds gx, gy, gz."""
    e1x, e1y, e1z, e2x, e2y, e2z, e3x, e3y, e3z = corotated_frame(gx, gy, gz)
    fr = (e1x, e1y, e1z, e2x, e2y, e2z, e3x, e3y, e3z)
    d0, d1, d2 = _mode_amplitudes(gx, gy, gz, hB, e, 0, fr)
    d3, d4, d5 = _mode_amplitudes(gx, gy, gz, hB, e, 1, fr)
    d6, d7, d8 = _mode_amplitudes(gx, gy, gz, hB, e, 2, fr)
    d9, d10, d11 = _mode_amplitudes(gx, gy, gz, hB, e, 3, fr)
    ia = Lf[e, 0]
    ib = Lf[e, 1]
    ic = Lf[e, 2]
    sv = Lf[e, 3]
    ps = ps1 * sv
    pn = ps * snu
    tw = tw1 * sv
    s4 = s41 * sv
    # z = L^T d (to_energy_coords)
    z6 = ps * (d6 * ia + nu * d4 * ib)
    z4 = pn * d4 * ib
    z0 = ps * (d0 * ia + nu * d5 * ic)
    z5 = pn * d5 * ic
    z1 = ps * (d1 * ib + nu * d8 * ic)
    z8 = pn * d8 * ic
    z2 = tw * (d2 * ia + d3 * ic)
    z3 = tw * (d2 * ib + d7 * ic)
    z7 = tw * (d3 * ib + d7 * ia)
    z9 = s4 * d9 * ia
    z10 = s4 * d10 * ib
    z11 = s4 * d11 * ic
    # the 12 coordinates in three 4-tuples (components 0-3, 4-7, 8-11)
    za = (z0, z1, z2, z3)
    zb = (z4, z5, z6, z7)
    zc = (z8, z9, z10, z11)
    ae = 0.5 * fel * (_dot4(za, za) + _dot4(zb, zb) + _dot4(zc, zc))
    w_pr = 0.0
    vd = 0.0
    qa = _scale4(fel, za)
    qb = _scale4(fel, zb)
    qc = _scale4(fel, zc)
    if nact > 0:
        dza = _axpby4(1.0, za, -1.0, _row4(zold, e, 0))
        dzb = _axpby4(1.0, zb, -1.0, _row4(zold, e, 4))
        dzc = _axpby4(1.0, zc, -1.0, _row4(zold, e, 8))
        # the branches' work is (sum of their mid-step forces) . dz: one dot per element
        sa = (0.0, 0.0, 0.0, 0.0)
        sb = (0.0, 0.0, 0.0, 0.0)
        sc = (0.0, 0.0, 0.0, 0.0)
        for i in range(nact):
            # h~ <- a h~ + b dz; the mid-step sum u = h~_n + h~_(n+1) books work and loss
            oa = _row4(Hh[e], i, 0)
            ob = _row4(Hh[e], i, 4)
            oc = _row4(Hh[e], i, 8)
            na = _axpby4(pa[i], oa, pb[i], dza)
            nb = _axpby4(pa[i], ob, pb[i], dzb)
            nc = _axpby4(pa[i], oc, pb[i], dzc)
            qa = _axpby4(1.0, qa, 1.0, na)
            qb = _axpby4(1.0, qb, 1.0, nb)
            qc = _axpby4(1.0, qc, 1.0, nc)
            ua = _axpby4(1.0, oa, 1.0, na)
            ub = _axpby4(1.0, ob, 1.0, nb)
            uc = _axpby4(1.0, oc, 1.0, nc)
            vd += pk[i] * (_dot4(ua, ua) + _dot4(ub, ub) + _dot4(uc, uc))
            sa = _axpby4(1.0, sa, 1.0, ua)
            sb = _axpby4(1.0, sb, 1.0, ub)
            sc = _axpby4(1.0, sc, 1.0, uc)
            if update_history:
                _set_row4(Hh[e], i, 0, na)
                _set_row4(Hh[e], i, 4, nb)
                _set_row4(Hh[e], i, 8, nc)
        w_pr = 0.5 * (_dot4(sa, dza) + _dot4(sb, dzb) + _dot4(sc, dzc))
    if update_history:
        _set_row4(zold, e, 0, za)
        _set_row4(zold, e, 4, zb)
        _set_row4(zold, e, 8, zc)
    q0, q1, q2, q3 = qa
    q4, q5, q6, q7 = qb
    q8, q9, q10, q11 = qc
    # p = L q (from_energy_coords)
    p6 = ps * q6 * ia
    p4 = (ps * nu * q6 + pn * q4) * ib
    p0 = ps * q0 * ia
    p5 = (ps * nu * q0 + pn * q5) * ic
    p1 = ps * q1 * ib
    p8 = (ps * nu * q1 + pn * q8) * ic
    p2 = tw * (q2 * ia + q3 * ib)
    p3 = tw * (q2 * ic + q7 * ib)
    p7 = tw * (q3 * ic + q7 * ia)
    p9 = s4 * q9 * ia
    p10 = s4 * q10 * ib
    p11 = s4 * q11 * ic
    # back to global generalised forces Q_alpha / 8, scattered like hex8's hourglass part
    Qx0 = 0.125 * (p0 * e1x + p1 * e2x + p2 * e3x)
    Qy0 = 0.125 * (p0 * e1y + p1 * e2y + p2 * e3y)
    Qz0 = 0.125 * (p0 * e1z + p1 * e2z + p2 * e3z)
    Qx1 = 0.125 * (p3 * e1x + p4 * e2x + p5 * e3x)
    Qy1 = 0.125 * (p3 * e1y + p4 * e2y + p5 * e3y)
    Qz1 = 0.125 * (p3 * e1z + p4 * e2z + p5 * e3z)
    Qx2 = 0.125 * (p6 * e1x + p7 * e2x + p8 * e3x)
    Qy2 = 0.125 * (p6 * e1y + p7 * e2y + p8 * e3y)
    Qz2 = 0.125 * (p6 * e1z + p7 * e2z + p8 * e3z)
    Qx3 = 0.125 * (p9 * e1x + p10 * e2x + p11 * e3x)
    Qy3 = 0.125 * (p9 * e1y + p10 * e2y + p11 * e3y)
    Qz3 = 0.125 * (p9 * e1z + p10 * e2z + p11 * e3z)
    return (ae, w_pr, vd, Qx0, Qy0, Qz0, Qx1, Qy1, Qz1, Qx2, Qy2, Qz2, Qx3, Qy3, Qz3)


@njit(parallel=True, **JIT_FAST)
def hourglass_forces(x, conn, hB, Lf, zold, Hh, chunk_lo, chunk_hi, chunk_mat, hg_on,
                     matp, prony_g, prony_tau, dt_prev, slots, partial, update_history):
    """Physical hourglass forces of the hexes whose material has ``hg_on`` set, added into
    ``slots`` (after hex_forces, which leaves these elements' FB stiffness at zero).

    ``zold`` (E, 12): the last step's amplitudes in energy coordinates (to_energy_coords);
    ``Hh`` (E, nt, 12): the Prony branch forces in the same coordinates (h = L h~).
    ``partial[c]``: long-term hourglass energy (state), branch work increment (trapezoid on
    the amplitude increment), branch dissipation increment dt/(4 g tau) |h~_n + h~_(n+1)|^2.
    Fixed chunks: the sums do not depend on the thread count.

    The 12 amplitudes, their energy coordinates and forces are scalars written out (the
    arithmetic of to_energy_coords / from_energy_coords, which the tests hold it to): in small
    arrays the compiler had to assume every store might alias the history it streams, and the
    kernel ran 20-25 % slower (make bench, the quick-start tyre)."""
    nch = chunk_lo.shape[0]
    nt = Hh.shape[1]
    for c in prange(nch):
        partial[c, HG_AE] = 0.0
        partial[c, HG_WPRONY] = 0.0
        partial[c, HG_VD] = 0.0
        m = chunk_mat[c]
        if hg_on[m] == 0:
            continue
        pa = np.zeros(max(nt, 1))
        pb = np.zeros(max(nt, 1))
        pk = np.zeros(max(nt, 1))
        nact = prony_step_coeffs(prony_g[m, :nt], prony_tau[m, :nt], dt_prev, pa, pb)
        fel, nu, ps1, snu, tw1, s41 = phys_material(matp[m, M_MU0], matp[m, M_K0], matp[m, M_SUMG],
                                                    prony_g[m, :nt], prony_tau[m, :nt], dt_prev, pk)
        ae = 0.0
        w_pr = 0.0
        vd = 0.0
        for e in range(chunk_lo[c], chunk_hi[c]):
            n0 = conn[e, 0]
            n1 = conn[e, 1]
            n2 = conn[e, 2]
            n3 = conn[e, 3]
            n4 = conn[e, 4]
            n5 = conn[e, 5]
            n6 = conn[e, 6]
            n7 = conn[e, 7]
            gx = _walsh7(x[n0, 0], x[n1, 0], x[n2, 0], x[n3, 0], x[n4, 0], x[n5, 0], x[n6, 0], x[n7, 0])
            gy = _walsh7(x[n0, 1], x[n1, 1], x[n2, 1], x[n3, 1], x[n4, 1], x[n5, 1], x[n6, 1], x[n7, 1])
            gz = _walsh7(x[n0, 2], x[n1, 2], x[n2, 2], x[n3, 2], x[n4, 2], x[n5, 2], x[n6, 2], x[n7, 2])
            (a_e, w_e, v_e, Qx0, Qy0, Qz0, Qx1, Qy1, Qz1, Qx2, Qy2, Qz2, Qx3, Qy3,
             Qz3) = phys_element(gx, gy, gz, e, hB, Lf, zold, Hh, nact, pa, pb, pk, fel, nu, ps1,
                                 snu, tw1, s41, update_history)
            ae += a_e
            w_pr += w_e
            vd += v_e
            b00 = hB[e, 0, 0]
            b01 = hB[e, 0, 1]
            b02 = hB[e, 0, 2]
            b10 = hB[e, 1, 0]
            b11 = hB[e, 1, 1]
            b12 = hB[e, 1, 2]
            b20 = hB[e, 2, 0]
            b21 = hB[e, 2, 1]
            b22 = hB[e, 2, 2]
            b30 = hB[e, 3, 0]
            b31 = hB[e, 3, 1]
            b32 = hB[e, 3, 2]
            fx = _unwalsh(-(Qx0 * b00 + Qx1 * b10 + Qx2 * b20 + Qx3 * b30),
                          -(Qx0 * b01 + Qx1 * b11 + Qx2 * b21 + Qx3 * b31),
                          -(Qx0 * b02 + Qx1 * b12 + Qx2 * b22 + Qx3 * b32), Qx0, Qx1, Qx2, Qx3)
            fy = _unwalsh(-(Qy0 * b00 + Qy1 * b10 + Qy2 * b20 + Qy3 * b30),
                          -(Qy0 * b01 + Qy1 * b11 + Qy2 * b21 + Qy3 * b31),
                          -(Qy0 * b02 + Qy1 * b12 + Qy2 * b22 + Qy3 * b32), Qy0, Qy1, Qy2, Qy3)
            fz = _unwalsh(-(Qz0 * b00 + Qz1 * b10 + Qz2 * b20 + Qz3 * b30),
                          -(Qz0 * b01 + Qz1 * b11 + Qz2 * b21 + Qz3 * b31),
                          -(Qz0 * b02 + Qz1 * b12 + Qz2 * b22 + Qz3 * b32), Qz0, Qz1, Qz2, Qz3)
            base = 8 * e
            for n in range(8):
                slots[base + n, 0] -= fx[n]
                slots[base + n, 1] -= fy[n]
                slots[base + n, 2] -= fz[n]
        partial[c, HG_AE] = ae
        partial[c, HG_WPRONY] = w_pr
        partial[c, HG_VD] = vd
