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

from .constitutive import JIT, prony_coeffs
from .hex8 import M_K0, M_MU0, M_SUMG, _unwalsh, _walsh7

# per-chunk partial columns
HG_AE, HG_WPRONY, HG_VD = range(3)
N_HGP = 3
# the 12 local amplitudes d[i, alpha] are stored alpha-major: k = 3 alpha + i
N_HGC = 12


def half_lengths(X, conn) -> np.ndarray:
    """Reference half-lengths (E, 3): |dX/dxi|, |dX/deta|, |dX/dzeta| at the centroid."""
    from .hex8 import XI

    Xe = X[conn]
    cols = np.einsum("eai,aj->eij", Xe, XI / 8.0)   # dX_i/dxi_j at the centroid
    return np.ascontiguousarray(np.linalg.norm(cols, axis=1))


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
def compliance_constants(a, b, c, V, E, nu, Ep, mu):
    """The element's constants of p^T K^-1 p (the inverse of local_forces' quadratic form):
    computed once per element, applied to every Prony branch by compliance_apply."""
    s = V / 3.0
    c_ps = 1.0 / (s * Ep * (1.0 - nu * nu))
    # twist block K = s mu M^T M, M = [[A, C, 0], [B, 0, C], [0, B, A]] (A = 1/a, ...):
    # p^T K^-1 p = |M^-T p|^2 / (s mu), M^-1 = [[-BC, -AC, C^2], [-AB, A^2, -AC], [B^2, -AB, -BC]] / (-2ABC)
    A = 1.0 / a
    B = 1.0 / b
    C = 1.0 / c
    f = 1.0 / (-2.0 * A * B * C)
    s4i = 9.0 / (V * E)
    return (c_ps, -f * B * C, -f * A * B, f * B * B, -f * A * C, f * A * A, -f * A * B,
            f * C * C, -f * A * C, -f * B * C, 1.0 / (s * mu), a * a * s4i, b * b * s4i, c * c * s4i)


@njit(**JIT)
def compliance_apply(p, a, b, c, nu, k):
    """p^T K^-1 p with the constants k of compliance_constants."""
    r = 0.0
    for i1, l1, i2, l2 in ((6, a, 4, b), (0, a, 5, c), (1, b, 8, c)):
        p1 = p[i1] * l1
        p2 = p[i2] * l2
        r += p1 * p1 + p2 * p2 - 2.0 * nu * p1 * p2
    r *= k[0]
    y1 = k[1] * p[2] + k[2] * p[3] + k[3] * p[7]
    y2 = k[4] * p[2] + k[5] * p[3] + k[6] * p[7]
    y3 = k[7] * p[2] + k[8] * p[3] + k[9] * p[7]
    r += (y1 * y1 + y2 * y2 + y3 * y3) * k[10]
    return r + p[9] * p[9] * k[11] + p[10] * p[10] * k[12] + p[11] * p[11] * k[13]


@njit(**JIT)
def compliance_form(p, a, b, c, V, E, nu, Ep, mu):
    """p^T K^-1 p for generalised forces p (the inverse of local_forces' quadratic form)."""
    return compliance_apply(p, a, b, c, nu, compliance_constants(a, b, c, V, E, nu, Ep, mu))


@njit(parallel=True, **JIT)
def hourglass_forces(x, conn, hB, V0, L, dold, Hh, chunk_lo, chunk_hi, chunk_mat, hg_on,
                     matp, prony_g, prony_tau, dt_prev, slots, partial, update_history):
    """Physical hourglass forces of the hexes whose material has ``hg_on`` set, added into
    ``slots`` (after hex_forces, which leaves these elements' FB stiffness at zero).

    ``dold`` (E, 12): the local amplitudes of the last step; ``Hh`` (E, nt, 12): the Prony
    branch forces. ``partial[c]``: long-term hourglass energy (state), branch work increment
    (trapezoid on the amplitude increment), branch dissipation increment. Fixed chunks: the
    sums do not depend on the thread count."""
    nch = chunk_lo.shape[0]
    nt = Hh.shape[1]
    for c in prange(nch):
        partial[c, HG_AE] = 0.0
        partial[c, HG_WPRONY] = 0.0
        partial[c, HG_VD] = 0.0
        m = chunk_mat[c]
        if hg_on[m] == 0:
            continue
        mu = matp[m, M_MU0]
        K = matp[m, M_K0]
        E = 9.0 * K * mu / (3.0 * K + mu)
        nu = (3.0 * K - 2.0 * mu) / (2.0 * (3.0 * K + mu))
        Ep = E / (1.0 - nu * nu)
        fel = 1.0 - matp[m, M_SUMG]
        pa = np.zeros(max(nt, 1))
        pb = np.zeros(max(nt, 1))
        pk = np.zeros(max(nt, 1))
        nact = 0
        for i in range(nt):
            g = prony_g[m, i]
            if g > 0.0:
                nact = i + 1
                pa[i], pb[i] = prony_coeffs(dt_prev, g, prony_tau[m, i])
                pk[i] = 0.25 / (g * prony_tau[m, i])   # 1/4: h^n + h^(n+1) is twice the mid-step
        d = np.empty(N_HGC)
        p0 = np.empty(N_HGC)
        p0o = np.empty(N_HGC)
        q = np.empty(N_HGC)
        mid = np.empty(N_HGC)
        hs_old = np.empty(N_HGC)
        Qx = np.empty(4)
        Qy = np.empty(4)
        Qz = np.empty(4)
        U = np.empty(9)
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
            # corotated frame: Gram-Schmidt of the Jacobian columns (dx/dxi = G[:, 0] / 8)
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
            e3x = e1y * e2z - e1z * e2y
            e3y = e1z * e2x - e1x * e2z
            e3z = e1x * e2y - e1y * e2x
            # FB hourglass vectors q_alpha = (h_alpha.x - G hB_alpha) / 8, then local amplitudes
            for al in range(4):
                h0 = hB[e, al, 0]
                h1 = hB[e, al, 1]
                h2 = hB[e, al, 2]
                qx = 0.125 * (gx[3 + al] - (gx[0] * h0 + gx[1] * h1 + gx[2] * h2))
                qy = 0.125 * (gy[3 + al] - (gy[0] * h0 + gy[1] * h1 + gy[2] * h2))
                qz = 0.125 * (gz[3 + al] - (gz[0] * h0 + gz[1] * h1 + gz[2] * h2))
                d[3 * al + 0] = e1x * qx + e1y * qy + e1z * qz
                d[3 * al + 1] = e2x * qx + e2y * qy + e2z * qz
                d[3 * al + 2] = e3x * qx + e3y * qy + e3z * qz
            a = L[e, 0]
            b = L[e, 1]
            cc = L[e, 2]
            V = V0[e]
            w0 = local_forces(d, a, b, cc, V, E, nu, Ep, mu, p0)
            ae += fel * w0
            for k in range(N_HGC):
                q[k] = fel * p0[k]
            if nact > 0:
                local_forces(dold[e], a, b, cc, V, E, nu, Ep, mu, p0o)
                for k in range(N_HGC):
                    hs_old[k] = 0.0
                kc = compliance_constants(a, b, cc, V, E, nu, Ep, mu)  # once for all branches
                for i in range(nact):
                    for k in range(N_HGC):
                        ho = Hh[e, i, k]
                        hn = pa[i] * ho + pb[i] * (p0[k] - p0o[k])
                        hs_old[k] += ho
                        q[k] += hn
                        mid[k] = ho + hn
                        if update_history:
                            Hh[e, i, k] = hn
                    r = compliance_apply(mid, a, b, cc, nu, kc)
                    vd += dt_prev * pk[i] * r
                # branch work: the mean branch force over the step times the amplitude increment
                for k in range(N_HGC):
                    w_pr += 0.5 * (hs_old[k] + (q[k] - fel * p0[k])) * (d[k] - dold[e, k])
            if update_history:
                for k in range(N_HGC):
                    dold[e, k] = d[k]
            # back to global generalised forces Q_alpha / 8, scattered like hex8's hourglass part
            base = 8 * e
            for al in range(4):
                l1 = q[3 * al]
                l2 = q[3 * al + 1]
                l3 = q[3 * al + 2]
                Qx[al] = 0.125 * (l1 * e1x + l2 * e2x + l3 * e3x)
                Qy[al] = 0.125 * (l1 * e1y + l2 * e2y + l3 * e3y)
                Qz[al] = 0.125 * (l1 * e1z + l2 * e2z + l3 * e3z)
            for j in range(9):
                U[j] = 0.0
            for al in range(4):
                for j in range(3):
                    hj = hB[e, al, j]
                    U[j] -= Qx[al] * hj
                    U[3 + j] -= Qy[al] * hj
                    U[6 + j] -= Qz[al] * hj
            fx = _unwalsh(U[0], U[1], U[2], Qx[0], Qx[1], Qx[2], Qx[3])
            fy = _unwalsh(U[3], U[4], U[5], Qy[0], Qy[1], Qy[2], Qy[3])
            fz = _unwalsh(U[6], U[7], U[8], Qz[0], Qz[1], Qz[2], Qz[3])
            for n in range(8):
                slots[base + n, 0] -= fx[n]
                slots[base + n, 1] -= fy[n]
                slots[base + n, 2] -= fz[n]
        partial[c, HG_AE] = ae
        partial[c, HG_WPRONY] = w_pr
        partial[c, HG_VD] = vd
