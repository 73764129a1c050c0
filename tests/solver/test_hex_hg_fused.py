"""The step's hex kernel with the physical hourglass in its element loop (hex8.hex_hg_forces)
against the two kernels it replaces, run one after the other on the same state: hex_forces (the
element without the physical hourglass) and hourglass_forces (the physical hourglass as a
kernel of its own, itself held to its numpy reference in test_hourglass.py). Distorted
elements, two chunks of two materials (one with the physical form, one with the stiffness
form's kappa), Prony terms, velocities, over a history of steps: the same forces, histories
and energy partials to rounding (1e-12 of each array's largest entry: the two kernels add the
hourglass forces and energies in different orders, so not bit for bit)."""

import numpy as np

from tirerr_cli.solver import hex8
from tirerr_cli.solver.hex8 import (
    M_K0,
    M_LAM0,
    M_MU0,
    M_SUMG,
    N_HP,
    N_MATPAR,
    XI,
    hex_forces,
    hex_hg_forces,
)
from tirerr_cli.solver.hourglass import N_HGC, N_HGP, element_factors, hourglass_forces


def _mesh(rng, n_el=6):
    X, conn = [], []
    for e in range(n_el):
        x = XI * np.array([0.02, 0.006, 0.003]) * (1 + 0.5 * rng.random(3))
        x = x + 0.0008 * rng.standard_normal(x.shape) + np.array([0.05 * e, 0, 0])
        conn.append(np.arange(8) + 8 * e)
        X.append(x)
    return np.concatenate(X), np.array(conn)


def _materials():
    mu = np.array([0.8e6, 1.5e6])
    matp = np.zeros((2, N_MATPAR))
    matp[:, hex8.M_RHO] = 1100.0
    matp[:, hex8.M_C10] = 0.5 * mu
    matp[:, hex8.M_C20] = -0.05e6
    matp[:, hex8.M_C30] = 0.01e6
    matp[:, M_MU0] = mu
    matp[:, M_K0] = 20.0 * mu
    matp[:, M_LAM0] = 20.0 * mu - 2.0 * mu / 3.0
    matp[:, hex8.M_BETA] = 1e-6
    matp[:, hex8.M_Q1] = 0.06
    matp[:, hex8.M_Q2] = 1.2
    matp[:, hex8.M_CD] = 50.0
    pg = np.array([[0.2, 0.15, 0.1], [0.25, 0.1, 0.0]])
    pt = np.array([[3e-5, 1e-3, 0.05], [1e-4, 2e-3, 1.0]])
    matp[:, M_SUMG] = pg.sum(1)
    return matp, pg, pt


def test_fused_kernel_is_the_two_kernels_it_replaces():
    rng = np.random.default_rng(7)
    X, conn = _mesh(rng)
    E = len(conn)
    ref = hex8.reference_data(X, conn)
    matp, pg, pt = _materials()
    nt = pg.shape[1]
    lo, hi, mat = np.array([0, 3]), np.array([3, E]), np.array([0, 1])
    hg_on = np.array([1, 0])
    khg = np.where(np.arange(E) >= 3, 0.25 * 1e3, 0.0)    # the stiffness form on material 1 only
    L = element_factors(X, conn, ref["V0"])
    L0 = np.cbrt(ref["V0"])
    a = {"H": np.zeros((E, nt, 6)), "S0": np.zeros((E, 6)), "z": np.zeros((E, N_HGC)),
         "Hz": np.zeros((E, nt, N_HGC))}
    b = {k: v.copy() for k, v in a.items()}
    dt = 4e-6
    for n in range(60):
        ph = 0.3 * n
        x = X.copy()
        x[:, 0] *= 1.01 + 0.02 * np.sin(ph)   # deformed from the first step: no noise-only state
        x[:, 0] += 0.2 * np.sin(0.7 * ph) * X[:, 2]
        x[:, 2] += 0.002 * np.sin(1.3 * ph) * np.tile(XI[:, 0] * XI[:, 1], E)
        x[:, 1] += 0.001 * np.cos(0.9 * ph) * np.tile(XI[:, 1] * XI[:, 2], E)
        x = np.ascontiguousarray(x)
        v = np.ascontiguousarray(0.01 * rng.standard_normal(x.shape))
        sa, sb = np.zeros((8 * E, 3)), np.zeros((8 * E, 3))
        hpa, hpb = np.zeros((2, N_HP)), np.zeros((2, N_HP))
        gpa, gpb = np.zeros((2, N_HGP)), np.zeros((2, N_HGP))
        ja, jb = np.zeros(2), np.zeros(2)
        jea, jeb = np.zeros(2, np.int64), np.zeros(2, np.int64)
        hex_hg_forces(x, v, conn, ref["Bj"], ref["V0"], L0, ref["hB"], khg, a["H"], a["S0"], lo, hi, mat,
                      matp, pg, pt, dt, sa, hpa, ja, jea, True, L, a["z"], a["Hz"], hg_on, gpa)
        hex_forces(x, v, conn, ref["Bj"], ref["V0"], L0, ref["hB"], khg, b["H"], b["S0"], lo, hi, mat,
                   matp, pg, pt, dt, sb, hpb, jb, jeb, True)
        hourglass_forces(x, conn, ref["hB"], L, b["z"], b["Hz"], lo, hi, mat, hg_on, matp,
                         pg, pt, dt, sb, gpb, True)
        scale = np.abs(sb).max()
        assert scale > 0
        assert np.abs(sa - sb).max() <= 1e-12 * scale, (n, np.abs(sa - sb).max() / scale)
        # the energy partials to 1e-12 of the largest: the two kernels sum in different orders,
        # so a sum that cancels far below the energies (the Prony work of this small history,
        # 1e-21 J beside 5e-9 J stored) keeps only its leading digits
        for pa_, pb_ in ((hpa, hpb), (gpa, gpb)):
            np.testing.assert_allclose(pa_, pb_, rtol=0, atol=1e-12 * np.abs(pb_).max())
        np.testing.assert_array_equal(ja, jb)
        for k in a:   # (to rounding: the two loops add in different orders)
            np.testing.assert_allclose(a[k], b[k], rtol=0, atol=1e-12 * np.abs(b[k]).max())
    # the physical hourglass was at work: its energy and branch loss are not zero, and the
    # stiffness-form material's chunk reports none
    assert gpa[0].min() > 0 and np.all(gpa[1] == 0)
    assert np.abs(a["Hz"][:3]).max() > 0 and np.all(a["Hz"][3:] == 0)
