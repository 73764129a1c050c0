"""Total-Lagrangian 8-node hexahedron, one-point integration + hourglass stiffness.

Reference quantities (computed once, numpy): centroid shape-function gradients
``dN`` (E,8,3) = dN_a/dX at the centroid, one-point volume ``V0`` = 8 det J0, the
hourglass base vectors ``hX`` (E,4,3) = sum_a h_alpha,a X_a, exact volumes and the
row-sum lumped mass (2x2x2 Gauss), characteristic length V / largest face area.

Element kernel (``hex_forces``): F = sum_a x_a (x) dN_a at the centroid, S from
constitutive.py (Yeoh + Prony + beta damping + bulk viscosity), nodal force
f_a = V0 (F S) dN_a (PHYSICS §3, TL form, objective because S is a function of C only).

Hourglass (Flanagan-Belytschko stiffness form, cf. LS-DYNA type 4, C3D8R "stiffness"):
gamma_alpha,a = (h_alpha,a - (hX_alpha . dN_a)) / 8 is orthogonal to every linear field,
so q_alpha = sum_a gamma_alpha,a x_a vanishes for any homogeneous deformation x = F X + c.
The hourglass energy AE = 1/2 k_hg sum_alpha |q_alpha|^2 depends only on |q_alpha|, which a
superposed rigid rotation leaves unchanged (q -> R q), so the hourglass force is objective
under large rotation without an explicit corotational frame, conserves energy exactly,
and AE is a state function (no incremental bookkeeping).  Using x instead of u = x - X
is the same thing because sum_a gamma_a X_a = 0.  We chose the stiffness form over the
viscous form because rubber in a rolling tyre is loaded for many periods: a viscous form
would add numerical rolling resistance.
k_hg = kappa * (8/3) * mu0 * V0 * sum_a |dN_a|^2, so kappa = 1 reproduces the exact
pure-bending stiffness of a cube of incompressible material (E = 3 mu0).
The elegant part for speed: q_alpha = (h_alpha.x - F hX_alpha)/8 reuses F, and the
back-projection folds into one 3x3 matrix added to V0 P.
"""

import math

import numpy as np
from numba import njit, prange

from .constitutive import (
    JIT,
    JIT_FAST,
    beta_damping_stress,
    bulk_viscosity_pressure,
    ddot6,
    det9,
    f_times_sym,
    ftf,
    prony_coeffs,
    sym_atb,
    yeoh_pk2,
    yeoh_pk2_full,
)

# VTK_HEXAHEDRON natural coordinates of the nodes
XI = np.array([[-1, -1, -1], [1, -1, -1], [1, 1, -1], [-1, 1, -1],
               [-1, -1, 1], [1, -1, 1], [1, 1, 1], [-1, 1, 1]], dtype=np.float64)
# hourglass base vectors h1 = xi eta, h2 = eta zeta, h3 = xi zeta, h4 = xi eta zeta
HG = np.ascontiguousarray(np.stack([XI[:, 0] * XI[:, 1], XI[:, 1] * XI[:, 2],
                                    XI[:, 0] * XI[:, 2], XI[:, 0] * XI[:, 1] * XI[:, 2]]))
FACES = np.array([[0, 3, 2, 1], [4, 5, 6, 7], [0, 1, 5, 4], [1, 2, 6, 5], [2, 3, 7, 6],
                  [3, 0, 4, 7]], dtype=np.int64)   # outward normals for positive volume

# material parameter columns (model.py fills them)
M_RHO, M_C10, M_C20, M_C30, M_K0, M_MU0, M_LAM0, M_BETA, M_ALPHA, M_Q1, M_Q2, M_CD, M_SUMG, \
    M_HG = range(14)
N_MATPAR = 14

# per-chunk energy partial columns of the hex kernel
HP_EL, HP_WPRONY, HP_VD, HP_DAMP, HP_AE, HP_BULK = range(6)
N_HP = 6


def _shape(xi, eta, zeta):
    N = 0.125 * (1 + XI[:, 0] * xi) * (1 + XI[:, 1] * eta) * (1 + XI[:, 2] * zeta)
    dN = np.empty((8, 3))
    dN[:, 0] = 0.125 * XI[:, 0] * (1 + XI[:, 1] * eta) * (1 + XI[:, 2] * zeta)
    dN[:, 1] = 0.125 * XI[:, 1] * (1 + XI[:, 0] * xi) * (1 + XI[:, 2] * zeta)
    dN[:, 2] = 0.125 * XI[:, 2] * (1 + XI[:, 0] * xi) * (1 + XI[:, 1] * eta)
    return N, dN


def reference_data(X, conn):
    """Reference-configuration data for hexes (vectorised numpy).

    Returns dict: dN (E,8,3) centroid gradients, V0 (E,) one-point volume, hX (E,4,3),
    vol (E,) exact volume, mass_w (E,8) = int N_a dV (row-sum lumping weights),
    lchar (E,) = vol / largest face area, gradsq (E,) = sum_a |dN_a|^2.
    """
    Xe = X[conn]                                  # (E,8,3)
    _, dN0 = _shape(0.0, 0.0, 0.0)
    J0 = np.einsum("eai,aj->eij", Xe, dN0)        # dX_i/dxi_j
    detJ = np.linalg.det(J0)
    if np.any(detJ <= 0):
        bad = int(np.argmin(detJ))
        raise ValueError(f"hex element {bad} has non-positive volume (check VTK node order)")
    Jinv = np.linalg.inv(J0)                      # dxi_j/dX_i -> Jinv[j,i]
    dN = np.einsum("aj,eji->eai", dN0, Jinv)
    V0 = 8.0 * detJ
    hX = np.einsum("ka,eai->eki", HG, Xe)
    g = 1.0 / math.sqrt(3.0)
    vol = np.zeros(len(conn))
    mass_w = np.zeros((len(conn), 8))
    for s in XI:
        N, dNg = _shape(*(g * s))
        Jg = np.einsum("eai,aj->eij", Xe, dNg)
        dj = np.linalg.det(Jg)
        vol += dj
        mass_w += dj[:, None] * N[None, :]
    fa = np.zeros((len(conn), 6))
    for k, f in enumerate(FACES):
        d1 = Xe[:, f[2]] - Xe[:, f[0]]
        d2 = Xe[:, f[3]] - Xe[:, f[1]]
        fa[:, k] = 0.5 * np.linalg.norm(np.cross(d1, d2), axis=1)
    lchar = vol / fa.max(axis=1)
    gradsq = np.einsum("eai,eai->e", dN, dN)
    return {"dN": np.ascontiguousarray(dN), "V0": V0, "hX": np.ascontiguousarray(hX), "vol": vol,
                "mass_w": mass_w, "lchar": lchar, "gradsq": gradsq}


@njit(**JIT)
def char_length_current(x, conn, e):
    """Volume / largest face area of element e on coordinates x (for the current-config dt)."""
    amax = 0.0
    for k in range(6):
        p0 = conn[e, FACES[k, 0]]
        p1 = conn[e, FACES[k, 1]]
        p2 = conn[e, FACES[k, 2]]
        p3 = conn[e, FACES[k, 3]]
        d1x = x[p2, 0] - x[p0, 0]
        d1y = x[p2, 1] - x[p0, 1]
        d1z = x[p2, 2] - x[p0, 2]
        d2x = x[p3, 0] - x[p1, 0]
        d2y = x[p3, 1] - x[p1, 1]
        d2z = x[p3, 2] - x[p1, 2]
        cx = d1y * d2z - d1z * d2y
        cy = d1z * d2x - d1x * d2z
        cz = d1x * d2y - d1y * d2x
        a = 0.5 * math.sqrt(cx * cx + cy * cy + cz * cz)
        amax = max(amax, a)
    # volume by the one-point rule on the current coordinates (adequate for a time step)
    j11 = 0.0
    j12 = 0.0
    j13 = 0.0
    j21 = 0.0
    j22 = 0.0
    j23 = 0.0
    j31 = 0.0
    j32 = 0.0
    j33 = 0.0
    for a in range(8):
        n = conn[e, a]
        s0 = 0.125 * XI[a, 0]
        s1 = 0.125 * XI[a, 1]
        s2 = 0.125 * XI[a, 2]
        j11 += x[n, 0] * s0
        j12 += x[n, 0] * s1
        j13 += x[n, 0] * s2
        j21 += x[n, 1] * s0
        j22 += x[n, 1] * s1
        j23 += x[n, 1] * s2
        j31 += x[n, 2] * s0
        j32 += x[n, 2] * s1
        j33 += x[n, 2] * s2
    det = det9((j11, j12, j13, j21, j22, j23, j31, j32, j33))
    return 8.0 * det / amax


@njit(parallel=True, **JIT)
def char_lengths_current(x, conn, out):
    """Current characteristic length of every element (parallel)."""
    for e in prange(conn.shape[0]):
        out[e] = char_length_current(x, conn, e)


@njit(parallel=True, **JIT_FAST)
def hex_forces(x, v, conn, dN, V0, L0, hX, khg, H, S0old, chunk_lo, chunk_hi, chunk_mat,
               matp, prony_g, prony_tau, dt_prev, slots, partial, minJ, minJ_e, update_history):
    """Internal forces of all hexes at x^n (rates from v^{n-1/2}) into ``slots``.

    ``L0`` = V0^(1/3), precomputed: the bulk-viscosity length would otherwise cost a cube
    root per compressing element and step.

    slots[8e+a] = -f_int_a (force on the node).  Per chunk (fixed element ranges, so the
    result is independent of the thread count) ``partial[c]`` receives: elastic stored
    energy (state), Prony-branch work increment (trapezoid), Prony dissipation increment
    (rate sum_i H_i:H_i / (2 g_i mu0 tau_i), PHYSICS §1.2), damping work (beta + bulk
    viscosity, rectangle rule on Edot^{n-1/2}), hourglass energy (state), bulk-viscosity
    part.  H and S0old are advanced (PHYSICS §1.2 exact recursion) when update_history.
    """
    nch = chunk_lo.shape[0]
    nt = H.shape[1]
    for c in prange(nch):
        m = chunk_mat[c]
        rho = matp[m, M_RHO]
        C10 = matp[m, M_C10]
        C20 = matp[m, M_C20]
        C30 = matp[m, M_C30]
        K0 = matp[m, M_K0]
        mu0 = matp[m, M_MU0]
        lam0 = matp[m, M_LAM0]
        beta = matp[m, M_BETA]
        q1 = matp[m, M_Q1]
        q2 = matp[m, M_Q2]
        cd = matp[m, M_CD]
        fel = 1.0 - matp[m, M_SUMG]
        pa = np.empty(max(nt, 1))
        pb = np.empty(max(nt, 1))
        pdis = np.empty(max(nt, 1))
        nact = 0
        for i in range(nt):
            g = prony_g[m, i]
            if g > 0.0:
                nact = i + 1
                a_, b_ = prony_coeffs(dt_prev, g, prony_tau[m, i])
                pa[i] = a_
                pb[i] = b_
                pdis[i] = 1.0 / (2.0 * g * mu0 * prony_tau[m, i])
            else:
                pa[i] = 0.0
                pb[i] = 0.0
                pdis[i] = 0.0
        e_el = 0.0
        w_pr = 0.0
        vd = 0.0
        w_d = 0.0
        ae = 0.0
        w_bv = 0.0
        jmin = 1e300
        jmin_e = -1
        for e in range(chunk_lo[c], chunk_hi[c]):
            F0 = 0.0
            F1 = 0.0
            F2 = 0.0
            F3 = 0.0
            F4 = 0.0
            F5 = 0.0
            F6 = 0.0
            F7 = 0.0
            F8 = 0.0
            D0 = 0.0
            D1 = 0.0
            D2 = 0.0
            D3 = 0.0
            D4 = 0.0
            D5 = 0.0
            D6 = 0.0
            D7 = 0.0
            D8 = 0.0
            h00 = 0.0
            h01 = 0.0
            h02 = 0.0
            h10 = 0.0
            h11 = 0.0
            h12 = 0.0
            h20 = 0.0
            h21 = 0.0
            h22 = 0.0
            h30 = 0.0
            h31 = 0.0
            h32 = 0.0
            for a in range(8):
                n = conn[e, a]
                gx = dN[e, a, 0]
                gy = dN[e, a, 1]
                gz = dN[e, a, 2]
                x0 = x[n, 0]
                x1 = x[n, 1]
                x2 = x[n, 2]
                v0 = v[n, 0]
                v1 = v[n, 1]
                v2 = v[n, 2]
                F0 += x0 * gx
                F1 += x0 * gy
                F2 += x0 * gz
                F3 += x1 * gx
                F4 += x1 * gy
                F5 += x1 * gz
                F6 += x2 * gx
                F7 += x2 * gy
                F8 += x2 * gz
                D0 += v0 * gx
                D1 += v0 * gy
                D2 += v0 * gz
                D3 += v1 * gx
                D4 += v1 * gy
                D5 += v1 * gz
                D6 += v2 * gx
                D7 += v2 * gy
                D8 += v2 * gz
                s = HG[0, a]
                h00 += s * x0
                h01 += s * x1
                h02 += s * x2
                s = HG[1, a]
                h10 += s * x0
                h11 += s * x1
                h12 += s * x2
                s = HG[2, a]
                h20 += s * x0
                h21 += s * x1
                h22 += s * x2
                s = HG[3, a]
                h30 += s * x0
                h31 += s * x1
                h32 += s * x2
            F = (F0, F1, F2, F3, F4, F5, F6, F7, F8)
            Fd = (D0, D1, D2, D3, D4, D5, D6, D7, D8)
            vol0 = V0[e]
            J = det9(F)
            if J < jmin:
                jmin = J
                jmin_e = e
            C = ftf(F)
            Svol, Sdev, Udev, Uvol, Ci, cj = yeoh_pk2_full(C, J, C10, C20, C30, K0)
            e_el += vol0 * (Uvol + fel * Udev)
            # Prony branches (PHYSICS §1.2): H_i <- a_i H_i + b_i (S0dev^n - S0dev^{n-1})
            dS0 = Sdev[0] - S0old[e, 0]
            dS1 = Sdev[1] - S0old[e, 1]
            dS2 = Sdev[2] - S0old[e, 2]
            dS3 = Sdev[3] - S0old[e, 3]
            dS4 = Sdev[4] - S0old[e, 4]
            dS5 = Sdev[5] - S0old[e, 5]
            ho0 = 0.0
            ho1 = 0.0
            ho2 = 0.0
            ho3 = 0.0
            ho4 = 0.0
            ho5 = 0.0
            hn0 = 0.0
            hn1 = 0.0
            hn2 = 0.0
            hn3 = 0.0
            hn4 = 0.0
            hn5 = 0.0
            dis = 0.0
            for i in range(nact):
                ai = pa[i]
                bi = pb[i]
                o0 = H[e, i, 0]
                o1 = H[e, i, 1]
                o2 = H[e, i, 2]
                o3 = H[e, i, 3]
                o4 = H[e, i, 4]
                o5 = H[e, i, 5]
                n0 = ai * o0 + bi * dS0
                n1 = ai * o1 + bi * dS1
                n2 = ai * o2 + bi * dS2
                n3 = ai * o3 + bi * dS3
                n4 = ai * o4 + bi * dS4
                n5 = ai * o5 + bi * dS5
                ho0 += o0
                ho1 += o1
                ho2 += o2
                ho3 += o3
                ho4 += o4
                ho5 += o5
                hn0 += n0
                hn1 += n1
                hn2 += n2
                hn3 += n3
                hn4 += n4
                hn5 += n5
                m0 = 0.5 * (o0 + n0)
                m1 = 0.5 * (o1 + n1)
                m2 = 0.5 * (o2 + n2)
                m3 = 0.5 * (o3 + n3)
                m4 = 0.5 * (o4 + n4)
                m5 = 0.5 * (o5 + n5)
                dis += pdis[i] * (m0 * m0 + m1 * m1 + m2 * m2
                                  + 2.0 * (m3 * m3 + m4 * m4 + m5 * m5))
                if update_history:
                    H[e, i, 0] = n0
                    H[e, i, 1] = n1
                    H[e, i, 2] = n2
                    H[e, i, 3] = n3
                    H[e, i, 4] = n4
                    H[e, i, 5] = n5
            if update_history:
                S0old[e, 0] = Sdev[0]
                S0old[e, 1] = Sdev[1]
                S0old[e, 2] = Sdev[2]
                S0old[e, 3] = Sdev[3]
                S0old[e, 4] = Sdev[4]
                S0old[e, 5] = Sdev[5]
            # objective Green-strain rate over the last step: (C^n - C^{n-1}) / (2 dt), with
            # F^{n-1} = F - dt Fd; sym(F^T Fd) alone would see O(w^2 dt) strain in a rigid spin
            G1 = sym_atb(F, Fd)
            G2 = sym_atb(Fd, Fd)
            hd = 0.5 * dt_prev
            Ed = (G1[0] - hd * G2[0], G1[1] - hd * G2[1], G1[2] - hd * G2[2],
                  G1[3] - hd * G2[3], G1[4] - hd * G2[4], G1[5] - hd * G2[5])
            if nact > 0:
                vd += vol0 * dt_prev * dis
                # branch stress power, trapezoid on the exact (objective) strain increment
                w_pr += 0.5 * vol0 * dt_prev * ddot6((ho0 + hn0, ho1 + hn1, ho2 + hn2,
                                                      ho3 + hn3, ho4 + hn4, ho5 + hn5), Ed)
            # damping stress: Rayleigh beta (P 5-6) + bulk viscosity (compression only)
            Sd = beta_damping_stress(Ed, beta, lam0, mu0)
            rate_v = 0.0
            qJ = 0.0
            if q1 > 0.0 or q2 > 0.0:
                rate_v = ddot6(Ci, Ed)          # tr(D) = C^-1 : Edot = Jdot / J
                if rate_v < 0.0:
                    L = L0[e] * cj              # current (V0 J)^(1/3); L0 = V0^(1/3)
                    q = bulk_viscosity_pressure(rate_v, rho / J, L, cd, q1, q2)
                    qJ = q * J
                    Sd = (Sd[0] - qJ * Ci[0], Sd[1] - qJ * Ci[1], Sd[2] - qJ * Ci[2],
                          Sd[3] - qJ * Ci[3], Sd[4] - qJ * Ci[4], Sd[5] - qJ * Ci[5])
                    w_bv += -vol0 * qJ * rate_v * dt_prev
            w_d += vol0 * ddot6(Sd, Ed) * dt_prev
            S = (Svol[0] + fel * Sdev[0] + hn0 + Sd[0], Svol[1] + fel * Sdev[1] + hn1 + Sd[1],
                 Svol[2] + fel * Sdev[2] + hn2 + Sd[2], Svol[3] + fel * Sdev[3] + hn3 + Sd[3],
                 Svol[4] + fel * Sdev[4] + hn4 + Sd[4], Svol[5] + fel * Sdev[5] + hn5 + Sd[5])
            P = f_times_sym(F, S)
            # hourglass q_alpha = (h_alpha.x - F hX_alpha)/8, Q = k q
            k = khg[e]
            q00 = 0.0
            q01 = 0.0
            q02 = 0.0
            q10 = 0.0
            q11 = 0.0
            q12 = 0.0
            q20 = 0.0
            q21 = 0.0
            q22 = 0.0
            q30 = 0.0
            q31 = 0.0
            q32 = 0.0
            T = (vol0 * P[0], vol0 * P[1], vol0 * P[2], vol0 * P[3], vol0 * P[4], vol0 * P[5],
                 vol0 * P[6], vol0 * P[7], vol0 * P[8])
            if k > 0.0:
                X0 = hX[e, 0, 0]
                X1 = hX[e, 0, 1]
                X2 = hX[e, 0, 2]
                q00 = 0.125 * (h00 - (F0 * X0 + F1 * X1 + F2 * X2))
                q01 = 0.125 * (h01 - (F3 * X0 + F4 * X1 + F5 * X2))
                q02 = 0.125 * (h02 - (F6 * X0 + F7 * X1 + F8 * X2))
                Y0 = hX[e, 1, 0]
                Y1 = hX[e, 1, 1]
                Y2 = hX[e, 1, 2]
                q10 = 0.125 * (h10 - (F0 * Y0 + F1 * Y1 + F2 * Y2))
                q11 = 0.125 * (h11 - (F3 * Y0 + F4 * Y1 + F5 * Y2))
                q12 = 0.125 * (h12 - (F6 * Y0 + F7 * Y1 + F8 * Y2))
                Z0 = hX[e, 2, 0]
                Z1 = hX[e, 2, 1]
                Z2 = hX[e, 2, 2]
                q20 = 0.125 * (h20 - (F0 * Z0 + F1 * Z1 + F2 * Z2))
                q21 = 0.125 * (h21 - (F3 * Z0 + F4 * Z1 + F5 * Z2))
                q22 = 0.125 * (h22 - (F6 * Z0 + F7 * Z1 + F8 * Z2))
                W0 = hX[e, 3, 0]
                W1 = hX[e, 3, 1]
                W2 = hX[e, 3, 2]
                q30 = 0.125 * (h30 - (F0 * W0 + F1 * W1 + F2 * W2))
                q31 = 0.125 * (h31 - (F3 * W0 + F4 * W1 + F5 * W2))
                q32 = 0.125 * (h32 - (F6 * W0 + F7 * W1 + F8 * W2))
                ae += 0.5 * k * (q00 * q00 + q01 * q01 + q02 * q02 + q10 * q10 + q11 * q11
                                 + q12 * q12 + q20 * q20 + q21 * q21 + q22 * q22 + q30 * q30
                                 + q31 * q31 + q32 * q32)
                q00 *= k
                q01 *= k
                q02 *= k
                q10 *= k
                q11 *= k
                q12 *= k
                q20 *= k
                q21 *= k
                q22 *= k
                q30 *= k
                q31 *= k
                q32 *= k
                # T -= (1/8) sum_alpha Q_alpha (x) hX_alpha
                T = (T[0] - 0.125 * (q00 * X0 + q10 * Y0 + q20 * Z0 + q30 * W0),
                     T[1] - 0.125 * (q00 * X1 + q10 * Y1 + q20 * Z1 + q30 * W1),
                     T[2] - 0.125 * (q00 * X2 + q10 * Y2 + q20 * Z2 + q30 * W2),
                     T[3] - 0.125 * (q01 * X0 + q11 * Y0 + q21 * Z0 + q31 * W0),
                     T[4] - 0.125 * (q01 * X1 + q11 * Y1 + q21 * Z1 + q31 * W1),
                     T[5] - 0.125 * (q01 * X2 + q11 * Y2 + q21 * Z2 + q31 * W2),
                     T[6] - 0.125 * (q02 * X0 + q12 * Y0 + q22 * Z0 + q32 * W0),
                     T[7] - 0.125 * (q02 * X1 + q12 * Y1 + q22 * Z1 + q32 * W1),
                     T[8] - 0.125 * (q02 * X2 + q12 * Y2 + q22 * Z2 + q32 * W2))
            base = 8 * e
            for a in range(8):
                gx = dN[e, a, 0]
                gy = dN[e, a, 1]
                gz = dN[e, a, 2]
                s0 = 0.125 * HG[0, a]
                s1 = 0.125 * HG[1, a]
                s2 = 0.125 * HG[2, a]
                s3 = 0.125 * HG[3, a]
                slots[base + a, 0] = -(T[0] * gx + T[1] * gy + T[2] * gz
                                       + s0 * q00 + s1 * q10 + s2 * q20 + s3 * q30)
                slots[base + a, 1] = -(T[3] * gx + T[4] * gy + T[5] * gz
                                       + s0 * q01 + s1 * q11 + s2 * q21 + s3 * q31)
                slots[base + a, 2] = -(T[6] * gx + T[7] * gy + T[8] * gz
                                       + s0 * q02 + s1 * q12 + s2 * q22 + s3 * q32)
        partial[c, HP_EL] = e_el
        partial[c, HP_WPRONY] = w_pr
        partial[c, HP_VD] = vd
        partial[c, HP_DAMP] = w_d
        partial[c, HP_AE] = ae
        partial[c, HP_BULK] = w_bv
        minJ[c] = jmin
        minJ_e[c] = jmin_e


@njit(**JIT)
def element_pk2(x, conn, dN, H, e, C10, C20, C30, K0, sumg, nt):
    """Elastic + Prony PK2 stress (6-tuple) and F (9-tuple) of element e (post-processing)."""
    F0 = 0.0
    F1 = 0.0
    F2 = 0.0
    F3 = 0.0
    F4 = 0.0
    F5 = 0.0
    F6 = 0.0
    F7 = 0.0
    F8 = 0.0
    for a in range(8):
        n = conn[e, a]
        F0 += x[n, 0] * dN[e, a, 0]
        F1 += x[n, 0] * dN[e, a, 1]
        F2 += x[n, 0] * dN[e, a, 2]
        F3 += x[n, 1] * dN[e, a, 0]
        F4 += x[n, 1] * dN[e, a, 1]
        F5 += x[n, 1] * dN[e, a, 2]
        F6 += x[n, 2] * dN[e, a, 0]
        F7 += x[n, 2] * dN[e, a, 1]
        F8 += x[n, 2] * dN[e, a, 2]
    F = (F0, F1, F2, F3, F4, F5, F6, F7, F8)
    J = det9(F)
    Svol, Sdev, _, _ = yeoh_pk2(ftf(F), J, C10, C20, C30, K0)
    fel = 1.0 - sumg
    S = [Svol[k] + fel * Sdev[k] for k in range(6)]
    for i in range(nt):
        for k in range(6):
            S[k] += H[e, i, k]
    return (S[0], S[1], S[2], S[3], S[4], S[5]), F
