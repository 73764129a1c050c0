"""Rigid bodies carrying slave nodes, and the quarter-car chassis (PHYSICS §3 "Rim", "Quarter car").

A body = own mass/inertia (centre of mass at its reference point) + the lumped masses of
its slave nodes.  Its 6 dofs live at the combined centre of mass (for a rim with
axisymmetric bead rings this is the axle); rotations are about the global axes.  Each
dof is free, fixed, or prescribed in velocity (times an amplitude).

Central difference, body level (dt_n = (dt_prev + dt)/2):
  translation  M (V^{n+1/2} - V^{n-1/2}) = dt_n (F + R)
  rotation     I^n (w^{n+1/2} - w^{n-1/2}) / dt_n + w^{n-1/2} x I^n w^{n-1/2} = T + T_R
with I^n = R^n I0 R^nT.  Free rows give the accelerations, constrained rows the
reactions (R, T_R) -- the force/moment the rig must apply (spindle Fx: the reaction
that keeps v constant; for travel in +x it is positive when it resists motion).
R^{n+1} = exp(dt [w^{n+1/2}]x) R^n (Rodrigues, exactly orthogonal), slave nodes
x_i = X_c + R d_i, their velocities (x^{n+1} - x^n)/dt so that the element work
increments see the true displacement.

Quarter car (P Fig. 10): chassis mass m above the body's z, spring k and dashpot c in
parallel; F_susp = f0 + k (L0 - (z_c - z_b)) - c (v_c - v_b) is the compression force (pushes
the chassis up, the body down: spindle Fz), L0 set from the initial gap and the preload, f0 a
constant part (k = 0, f0 = F: a dead load on the body, as in the static load step). The chassis
carries its weight W_c (m g unless more of the vehicle rests on it: PHYSICS §5.1).

Body 0's x reaction also feeds the running rolling-resistance integrals (PHYSICS §5.2):
sum |Rx| dUx and sum Rx dUx over every step, each reaction times the displacement of its own
step [t^{n-1/2}, t^{n+1/2}], reported at t^n like the other work terms.
"""

import math

import numpy as np
from numba import njit

from .constitutive import JIT
from .loads import amp_eval

# rb_out columns (values at t^n)
RO_X, RO_V, RO_ANG, RO_W, RO_R = 0, 3, 6, 9, 12
N_RO = 18
# qc_out columns
QO_Z, QO_V, QO_F = 0, 1, 2
N_QO = 3
# energy partial columns of the rigid/quarter-car update
(RP_KE, RP_DA, RP_WG, RP_WR, RP_SE, RP_SD, RP_DA_L, RP_WG_L, RP_WR_L, RP_SD_L, RP_RRA, RP_RRS,
 RP_RRA_L, RP_RRS_L) = range(14)
N_RP = 14


@njit(**JIT)
def rodrigues(wx, wy, wz, h):
    """exp(h [w]x) as a 9-tuple."""
    th = math.sqrt(wx * wx + wy * wy + wz * wz) * h
    if th < 1e-300:
        return (1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0)
    kx = wx * h / th
    ky = wy * h / th
    kz = wz * h / th
    s = math.sin(th)
    c1 = 1.0 - math.cos(th)
    return (1.0 - c1 * (ky * ky + kz * kz), -s * kz + c1 * kx * ky, s * ky + c1 * kx * kz,
            s * kz + c1 * kx * ky, 1.0 - c1 * (kx * kx + kz * kz), -s * kx + c1 * ky * kz,
            -s * ky + c1 * kx * kz, s * kx + c1 * ky * kz, 1.0 - c1 * (kx * kx + ky * ky))


@njit(**JIT)
def _solve3(A, b):
    det = (A[0, 0] * (A[1, 1] * A[2, 2] - A[1, 2] * A[2, 1])
           - A[0, 1] * (A[1, 0] * A[2, 2] - A[1, 2] * A[2, 0])
           + A[0, 2] * (A[1, 0] * A[2, 1] - A[1, 1] * A[2, 0]))
    out = np.empty(3)
    for k in range(3):
        M = A.copy()
        for r in range(3):
            M[r, k] = b[r]
        out[k] = (M[0, 0] * (M[1, 1] * M[2, 2] - M[1, 2] * M[2, 1])
                  - M[0, 1] * (M[1, 0] * M[2, 2] - M[1, 2] * M[2, 0])
                  + M[0, 2] * (M[1, 0] * M[2, 1] - M[1, 1] * M[2, 0])) / det
    return out


@njit(**JIT)
def rigid_update(x, v, fn, m, mphys, am, grav, rb_ptr, rb_nodes, rb_d, rb_mass, rb_mown,
                 rb_I0, rb_Iown, rb_dref, rb_code, rb_val, rb_amp, rb_xc, rb_vc, rb_R, rb_w,
                 rb_ang, rb_vref, rb_out, qc_body, qc_mass, qc_k, qc_c, qc_L0, qc_f0, qc_w,
                 qc_fixed, qc_z, qc_v, qc_out, akind, apar, aoff, atab_t, atab_a, t, dt, dt_prev,
                 partial):
    """Advance all rigid bodies, their slave nodes and the quarter cars by one step."""
    dtn = 0.5 * (dt + dt_prev) if dt_prev > 0.0 else dt   # start: v0 taken as v^{-1/2}
    th = t + 0.5 * dt
    ke = 0.0
    da = 0.0
    wg = 0.0
    wr = 0.0
    se = 0.0
    sd = 0.0
    dal = 0.0
    wgl = 0.0
    wrl = 0.0
    sdl = 0.0
    rra = 0.0
    rrs = 0.0
    rral = 0.0
    rrsl = 0.0
    nb = rb_mass.shape[0]
    nq = qc_mass.shape[0]
    gx = grav[0]
    gy = grav[1]
    gz = grav[2]
    fsusp = np.zeros(nq)
    for q in range(nq):
        b = qc_body[q]
        dz = qc_z[q] - rb_xc[b, 2]
        fsusp[q] = qc_f0[q] + qc_k[q] * (qc_L0[q] - dz) - qc_c[q] * (qc_v[q] - rb_vc[b, 2])
        se += qc_f0[q] * (qc_L0[q] - dz) + 0.5 * qc_k[q] * (qc_L0[q] - dz) ** 2
        qc_out[q, QO_Z] = qc_z[q]
        qc_out[q, QO_F] = fsusp[q]
    vb_old = np.zeros(max(nb, 1))
    for b in range(nb):
        xc0 = rb_xc[b, 0]
        xc1 = rb_xc[b, 1]
        xc2 = rb_xc[b, 2]
        F = np.zeros(3)
        T = np.zeros(3)
        for j in range(rb_ptr[b], rb_ptr[b + 1]):
            i = rb_nodes[j]
            f0 = fn[i, 0] + mphys[i] * gx - am[i] * v[i, 0]
            f1 = fn[i, 1] + mphys[i] * gy - am[i] * v[i, 1]
            f2 = fn[i, 2] + mphys[i] * gz - am[i] * v[i, 2]
            r0 = x[i, 0] - xc0
            r1 = x[i, 1] - xc1
            r2 = x[i, 2] - xc2
            F[0] += f0
            F[1] += f1
            F[2] += f2
            T[0] += r1 * f2 - r2 * f1
            T[1] += r2 * f0 - r0 * f2
            T[2] += r0 * f1 - r1 * f0
        Rm = rb_R[b]
        # own weight at the reference point
        dr = np.empty(3)
        for k in range(3):
            dr[k] = Rm[k, 0] * rb_dref[b, 0] + Rm[k, 1] * rb_dref[b, 1] + Rm[k, 2] * rb_dref[b, 2]
        mo = rb_mown[b]
        F[0] += mo * gx
        F[1] += mo * gy
        F[2] += mo * gz
        T[0] += mo * (dr[1] * gz - dr[2] * gy)
        T[1] += mo * (dr[2] * gx - dr[0] * gz)
        T[2] += mo * (dr[0] * gy - dr[1] * gx)
        for q in range(nq):
            if qc_body[q] == b:
                F[2] -= fsusp[q]
        M = rb_mass[b]
        vnew = np.empty(3)
        for k in range(3):
            code = rb_code[b, k]
            vo = rb_vc[b, k]
            if code == 0:
                vnew[k] = vo + dtn * F[k] / M
            else:
                vnew[k] = 0.0 if code == 1 else rb_val[b, k] * amp_eval(
                    akind, apar, aoff, atab_t, atab_a, rb_amp[b, k], th)
            Rk = M * (vnew[k] - vo) / dtn - F[k]
            if code == 0:
                Rk = 0.0
            rb_out[b, RO_R + k] = Rk
            wr += Rk * 0.5 * (dt_prev * vo + dt * vnew[k])
            wrl += Rk * 0.5 * dt * vnew[k]
            if b == 0 and k == 0:
                h = 0.5 * (dt_prev * vo + dt * vnew[k])
                hl = 0.5 * dt * vnew[k]
                rra += abs(Rk) * abs(h)
                rrs += Rk * h
                rral += abs(Rk) * abs(hl)
                rrsl += Rk * hl
        vb_old[b] = rb_vc[b, 2]
        # rotation: I^n = R I0 R^T
        I = Rm @ rb_I0[b] @ Rm.T
        w = rb_w[b].copy()
        Iw = I @ w
        gyro = np.array([w[1] * Iw[2] - w[2] * Iw[1], w[2] * Iw[0] - w[0] * Iw[2],
                         w[0] * Iw[1] - w[1] * Iw[0]])
        A = np.zeros((3, 3))
        rhs = np.zeros(3)
        wpre = np.zeros(3)
        for k in range(3):
            code = rb_code[b, 3 + k]
            if code == 0:
                for j in range(3):
                    A[k, j] = I[k, j]
                rhs[k] = T[k] - gyro[k]
            else:
                A[k, k] = 1.0
                wp = 0.0 if code == 1 else rb_val[b, 3 + k] * amp_eval(
                    akind, apar, aoff, atab_t, atab_a, rb_amp[b, 3 + k], th)
                wpre[k] = wp
                rhs[k] = (wp - w[k]) / dtn
        wdot = _solve3(A, rhs)
        TR = I @ wdot - (T - gyro)
        wnew = np.empty(3)
        for k in range(3):
            code = rb_code[b, 3 + k]
            wnew[k] = w[k] + dtn * wdot[k] if code == 0 else wpre[k]
            trk = 0.0 if code == 0 else TR[k]
            rb_out[b, RO_R + 3 + k] = trk
            wr += trk * 0.5 * (dt_prev * w[k] + dt * wnew[k])
            wrl += trk * 0.5 * dt * wnew[k]
        # own kinetic energy (translation of the reference point + rotation about it)
        Io = Rm @ rb_Iown[b] @ Rm.T
        ke += 0.5 * (w[0] * (Io[0, 0] * wnew[0] + Io[0, 1] * wnew[1] + Io[0, 2] * wnew[2])
                     + w[1] * (Io[1, 0] * wnew[0] + Io[1, 1] * wnew[1] + Io[1, 2] * wnew[2])
                     + w[2] * (Io[2, 0] * wnew[0] + Io[2, 1] * wnew[1] + Io[2, 2] * wnew[2]))
        Rinc = rodrigues(wnew[0], wnew[1], wnew[2], dt)
        Rn = np.empty((3, 3))
        for r in range(3):
            for k in range(3):
                Rn[r, k] = Rinc[3 * r] * Rm[0, k] + Rinc[3 * r + 1] * Rm[1, k] + Rinc[3 * r + 2] * Rm[2, k]
        for k in range(3):
            rb_out[b, RO_X + k] = rb_xc[b, k] + dr[k]
            rb_out[b, RO_ANG + k] = rb_ang[b, k]
            rb_out[b, RO_V + k] = 0.5 * (rb_vc[b, k] + vnew[k])
            rb_out[b, RO_W + k] = 0.5 * (w[k] + wnew[k])
            rb_xc[b, k] += dt * vnew[k]
            rb_vc[b, k] = vnew[k]
            rb_w[b, k] = wnew[k]
            rb_ang[b, k] += dt * wnew[k]
        for r in range(3):
            for k in range(3):
                rb_R[b, r, k] = Rn[r, k]
        # reference point of the own mass
        for k in range(3):
            xr_new = rb_xc[b, k] + Rn[k, 0] * rb_dref[b, 0] + Rn[k, 1] * rb_dref[b, 1] + Rn[k, 2] * rb_dref[b, 2]
            vr_new = (xr_new - (xc_old_k(xc0, xc1, xc2, k) + dr[k])) / dt
            ke += 0.5 * mo * rb_vref[b, k] * vr_new
            wg += mo * grav[k] * 0.5 * (dt_prev * rb_vref[b, k] + dt * vr_new)
            wgl += mo * grav[k] * 0.5 * dt * vr_new
            rb_vref[b, k] = vr_new
        # slave nodes follow rigidly
        for j in range(rb_ptr[b], rb_ptr[b + 1]):
            i = rb_nodes[j]
            for k in range(3):
                xn = rb_xc[b, k] + Rn[k, 0] * rb_d[j, 0] + Rn[k, 1] * rb_d[j, 1] + Rn[k, 2] * rb_d[j, 2]
                vo = v[i, k]
                vn = (xn - x[i, k]) / dt
                ke += 0.5 * m[i] * vo * vn
                h = 0.5 * (dt_prev * vo + dt * vn)
                hl = 0.5 * dt * vn
                wg += mphys[i] * grav[k] * h
                da += am[i] * vo * h
                wgl += mphys[i] * grav[k] * hl
                dal += am[i] * vo * hl
                x[i, k] = xn
                v[i, k] = vn
    for q in range(nq):
        b = qc_body[q]
        vo = qc_v[q]
        if qc_fixed[q]:
            vn = 0.0
        else:
            vn = vo + dtn * (fsusp[q] - qc_w[q]) / qc_mass[q]
        ke += 0.5 * qc_mass[q] * vo * vn
        wg -= qc_w[q] * 0.5 * (dt_prev * vo + dt * vn)
        wgl -= qc_w[q] * 0.5 * dt * vn
        dvo = vo - vb_old[b]
        dvn = vn - rb_vc[b, 2]
        sd += qc_c[q] * dvo * 0.5 * (dt_prev * dvo + dt * dvn)
        sdl += qc_c[q] * dvo * 0.5 * dt * dvn
        qc_out[q, QO_V] = 0.5 * (vo + vn)
        qc_v[q] = vn
        qc_z[q] += dt * vn
    partial[RP_KE] = ke
    partial[RP_DA] = da
    partial[RP_WG] = wg
    partial[RP_WR] = wr
    partial[RP_SE] = se
    partial[RP_SD] = sd
    partial[RP_DA_L] = dal
    partial[RP_WG_L] = wgl
    partial[RP_WR_L] = wrl
    partial[RP_SD_L] = sdl
    partial[RP_RRA] = rra
    partial[RP_RRS] = rrs
    partial[RP_RRA_L] = rral
    partial[RP_RRS_L] = rrsl


@njit(**JIT)
def xc_old_k(a, b, c, k):
    if k == 0:
        return a
    if k == 1:
        return b
    return c
