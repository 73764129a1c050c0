"""Rubber constitutive kernels on scalars/tuples (PHYSICS §1.1-1.3; paper P 1, P 2, P 5-6).

Symmetric tensors are 6-tuples in the order (11, 22, 33, 12, 23, 13); general 3x3
tensors are 9-tuples, row major (F[i*3+j] = dx_i/dX_j).  Tuples stay in registers in
numba, so the element kernel allocates nothing.  ``*_np`` wrappers take/return 3x3
numpy arrays for tests and post-processing.
"""

import math
import os

import numba
import numpy as np
from numba import njit

# LLVM's SLP (straight-line) vectoriser packs the kernels' independent 3-, 6- and 9-wide
# tuple arithmetic into SIMD registers: the hex kernel runs 15-25 % faster (A/B on
# 50 000 hexes, 1 thread, `tirerr bench` with NUMBA_SLP_VECTORIZE=0 / unset).  numba leaves
# it off by default (compile time).  It is read at every compilation, so setting it here, where every solver module gets its JIT
# options, covers all of them; an explicit NUMBA_SLP_VECTORIZE in the environment wins.
if "NUMBA_SLP_VECTORIZE" not in os.environ:
    numba.config.SLP_VECTORIZE = 1

JIT = {"cache": True, "fastmath": False, "nogil": True}
# The element kernels' options (hexes, membranes, pressure and the constitutive functions
# inlined into them): the same as JIT, strict IEEE arithmetic, no fast-math flag at all
# (issue 38, docs/reference/reproducibility.md).  numba links a copy of every callee into each
# caller's module and optimises it again there, and which copy a call reaches depends on what
# the process compiled or loaded before it: with 'contract' or 'reassoc' the copies computed
# differently, so a run that compiled its kernels and one that loaded them from numba's cache
# parted from the first step (CRR 2.7e-3 apart on the quick-start, 1e-13 J in the first
# energies).  Strict arithmetic gives every copy the same bits.  It costs the hex kernel
# about 10 % and the step 8-9 % (box bench, 1 thread, eight interleaved rounds on the shared
# 2-core host; reproducibility.md).  A separate name, so the element kernels keep one switch.
JIT_FAST = dict(JIT)


@njit(**JIT_FAST)
def ddot6(a, b):
    """A:B for symmetric tensors stored as 6-tuples."""
    return (a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
            + 2.0 * (a[3] * b[3] + a[4] * b[4] + a[5] * b[5]))


@njit(**JIT_FAST)
def det9(F):
    return (F[0] * (F[4] * F[8] - F[5] * F[7])
            - F[1] * (F[3] * F[8] - F[5] * F[6])
            + F[2] * (F[3] * F[7] - F[4] * F[6]))


@njit(**JIT_FAST)
def ftf(F):
    """C = F^T F as a 6-tuple."""
    c11 = F[0] * F[0] + F[3] * F[3] + F[6] * F[6]
    c22 = F[1] * F[1] + F[4] * F[4] + F[7] * F[7]
    c33 = F[2] * F[2] + F[5] * F[5] + F[8] * F[8]
    c12 = F[0] * F[1] + F[3] * F[4] + F[6] * F[7]
    c23 = F[1] * F[2] + F[4] * F[5] + F[7] * F[8]
    c13 = F[0] * F[2] + F[3] * F[5] + F[6] * F[8]
    return (c11, c22, c33, c12, c23, c13)


@njit(**JIT_FAST)
def sym_atb(A, B):
    """sym(A^T B) for 9-tuples A, B (e.g. Edot = sym(F^T Fdot))."""
    e11 = A[0] * B[0] + A[3] * B[3] + A[6] * B[6]
    e22 = A[1] * B[1] + A[4] * B[4] + A[7] * B[7]
    e33 = A[2] * B[2] + A[5] * B[5] + A[8] * B[8]
    e12 = 0.5 * (A[0] * B[1] + A[3] * B[4] + A[6] * B[7] + B[0] * A[1] + B[3] * A[4] + B[6] * A[7])
    e23 = 0.5 * (A[1] * B[2] + A[4] * B[5] + A[7] * B[8] + B[1] * A[2] + B[4] * A[5] + B[7] * A[8])
    e13 = 0.5 * (A[0] * B[2] + A[3] * B[5] + A[6] * B[8] + B[0] * A[2] + B[3] * A[5] + B[6] * A[8])
    return (e11, e22, e33, e12, e23, e13)


@njit(**JIT_FAST)
def inv_sym(C, detC):
    """Inverse of a symmetric tensor (6-tuple) given its determinant."""
    r = 1.0 / detC
    i11 = (C[1] * C[2] - C[4] * C[4]) * r
    i22 = (C[0] * C[2] - C[5] * C[5]) * r
    i33 = (C[0] * C[1] - C[3] * C[3]) * r
    i12 = (C[5] * C[4] - C[3] * C[2]) * r
    i23 = (C[3] * C[5] - C[0] * C[4]) * r
    i13 = (C[3] * C[4] - C[1] * C[5]) * r
    return (i11, i22, i33, i12, i23, i13)


@njit(**JIT_FAST)
def f_times_sym(F, S):
    """P = F S (9-tuple) for F a 9-tuple and S a symmetric 6-tuple."""
    s11, s22, s33, s12, s23, s13 = S
    return (F[0] * s11 + F[1] * s12 + F[2] * s13,
            F[0] * s12 + F[1] * s22 + F[2] * s23,
            F[0] * s13 + F[1] * s23 + F[2] * s33,
            F[3] * s11 + F[4] * s12 + F[5] * s13,
            F[3] * s12 + F[4] * s22 + F[5] * s23,
            F[3] * s13 + F[4] * s23 + F[5] * s33,
            F[6] * s11 + F[7] * s12 + F[8] * s13,
            F[6] * s12 + F[7] * s22 + F[8] * s23,
            F[6] * s13 + F[7] * s23 + F[8] * s33)


@njit(**JIT_FAST)
def inv_cbrt(J):
    """J^(-1/3).  Rubber is nearly incompressible, so J is close to 1: a Taylor seed and three
    division-free Newton steps y <- y (4 - J y^3) / 3 reach full precision for |J - 1| < 0.1
    (seed error < 2e-4, squared at each step), cheaper than the libm cube root and a divide;
    elsewhere the library cube root."""
    d = J - 1.0
    if abs(d) < 0.1:
        y = 1.0 - d * (1.0 / 3.0) + d * d * (2.0 / 9.0)
        y = y * (4.0 - J * y * y * y) * (1.0 / 3.0)
        y = y * (4.0 - J * y * y * y) * (1.0 / 3.0)
        return y * (4.0 - J * y * y * y) * (1.0 / 3.0)
    return 1.0 / np.cbrt(J)


# inline="always": numba inlines it into the element kernel at the IR level.  Left to LLVM it stays
# a call in the element loop (too big for its inliner), which returns the 6-tuples through memory
# and spills every live register around it: the hex kernel ran ~8 % slower.
@njit(inline="always", **JIT_FAST)
def yeoh_pk2_full(C, J, C10, C20, C30, K0):
    """Compressible Yeoh (P 1): 2nd Piola-Kirchhoff split S0 = S_vol + S_dev.

    U = C10 (I1b-3) + C20 (I1b-3)^2 + C30 (I1b-3)^3 + (1/D1)(J-1)^2, K0 = 2/D1.
    S_dev = 2 U' J^(-2/3) (I - tr(C)/3 C^-1)  (the pull-back of tau_dev = 2U' dev(Bbar)),
    S_vol = J p C^-1, p = K0 (J - 1).
    Returns (S_vol, S_dev, U_dev, U_vol, C^-1, J^(1/3)); energies per reference volume.
    """
    Ci = inv_sym(C, J * J)
    I1 = C[0] + C[1] + C[2]
    r = inv_cbrt(J)
    jm23 = r * r
    cj = J * jm23
    d = jm23 * I1 - 3.0
    Up = C10 + 2.0 * C20 * d + 3.0 * C30 * d * d
    f = 2.0 * Up * jm23
    t = I1 / 3.0
    Sdev = (f * (1.0 - t * Ci[0]), f * (1.0 - t * Ci[1]), f * (1.0 - t * Ci[2]),
            -f * t * Ci[3], -f * t * Ci[4], -f * t * Ci[5])
    Jp = J * K0 * (J - 1.0)
    Svol = (Jp * Ci[0], Jp * Ci[1], Jp * Ci[2], Jp * Ci[3], Jp * Ci[4], Jp * Ci[5])
    Udev = d * (C10 + d * (C20 + d * C30))
    Uvol = 0.5 * K0 * (J - 1.0) ** 2
    return Svol, Sdev, Udev, Uvol, Ci, cj


@njit(**JIT_FAST)
def yeoh_pk2(C, J, C10, C20, C30, K0):
    """(S_vol, S_dev, U_dev, U_vol) of ``yeoh_pk2_full``."""
    Svol, Sdev, Udev, Uvol, _, _ = yeoh_pk2_full(C, J, C10, C20, C30, K0)
    return Svol, Sdev, Udev, Uvol


@njit(**JIT_FAST)
def prony_coeffs(dt, g, tau):
    """a_i = exp(-dt/tau_i), b_i = g_i (1 - a_i) tau_i / dt (b_i -> g_i as dt -> 0)."""
    if dt <= 0.0:
        return 1.0, g
    x = dt / tau
    a = math.exp(-x)
    if x < 1e-8:
        b = g * (1.0 - 0.5 * x)
    else:
        b = -g * math.expm1(-x) / x
    return a, b


@njit(**JIT_FAST)
def prony_step_coeffs(g, tau, dt, pa, pb):
    """prony_coeffs of every term with g_i > 0 into pa, pb (zero for the others); returns the
    number of terms up to the last active one."""
    nact = 0
    for i in range(g.shape[0]):
        pa[i] = 0.0
        pb[i] = 0.0
        if g[i] > 0.0:
            nact = i + 1
            pa[i], pb[i] = prony_coeffs(dt, g[i], tau[i])
    return nact


@njit(**JIT_FAST)
def beta_damping_stress(Ed, beta, lam0, mu0):
    """S_d = beta (lam0 tr(Edot) I + 2 mu0 Edot) (PHYSICS §1.3), Edot the Green-strain rate."""
    tr = lam0 * (Ed[0] + Ed[1] + Ed[2])
    m2 = 2.0 * mu0
    return (beta * (tr + m2 * Ed[0]), beta * (tr + m2 * Ed[1]), beta * (tr + m2 * Ed[2]),
            beta * m2 * Ed[3], beta * m2 * Ed[4], beta * m2 * Ed[5])


@njit(**JIT_FAST)
def bulk_viscosity_pressure(rate_v, rho, L, c, q1, q2):
    """LS-DYNA bulk viscosity q = rho L (q2 L evol_dot^2 - q1 c evol_dot) in compression only.
    Without a branch (evol_dot clipped at 0): the sign of the volume rate changes from element
    to element, and a mispredicted branch costs more than the few multiplications.  With the
    reference density rho0 it returns J q, the factor of C^-1 in the PK2 stress."""
    r = min(rate_v, 0.0)
    return rho * L * (q2 * L * r * r - q1 * c * r)


# ----------------------------------------------------------------------------- numpy wrappers
def _t9(F):
    F = np.asarray(F, dtype=float)
    return tuple(float(v) for v in F.reshape(9))


def _m6(s):
    return np.array([[s[0], s[3], s[5]], [s[3], s[1], s[4]], [s[5], s[4], s[2]]])


def yeoh_pk2_np(F, C10, C20, C30, D1):
    """Elastic Yeoh PK2 stress (3x3) and energy density for a deformation gradient F."""
    Ft = _t9(F)
    C = ftf(Ft)
    J = det9(Ft)
    Svol, Sdev, Udev, Uvol = yeoh_pk2(C, J, C10, C20, C30, 2.0 / D1)
    return _m6(Svol) + _m6(Sdev), Udev + Uvol


def yeoh_cauchy_np(F, C10, C20, C30, D1):
    """Cauchy stress sigma = J^-1 F S F^T of the compressible Yeoh model."""
    F = np.asarray(F, dtype=float)
    S, _ = yeoh_pk2_np(F, C10, C20, C30, D1)
    return F @ S @ F.T / np.linalg.det(F)
