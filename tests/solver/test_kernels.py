"""Unit tests of the solver kernels against independent calculations."""

import math

import numba
import numpy as np
import pytest

from tirerr_cli.solver import Amplitude, Material, Model, Road, SolverBlowUp
from tirerr_cli.solver.constitutive import det9, ftf, yeoh_pk2
from tirerr_cli.solver.contact import signed_distance
from tirerr_cli.solver.loads import _face_force, face_forces_np
from tirerr_cli.solver.meshes import box_mesh, select

MAT = {"density": 1100.0, "C10": 0.5e6, "C20": -0.02e6, "C30": 0.003e6, "bulk_to_shear": 20.0}


def _energy(C, p):
    J = math.sqrt(np.linalg.det(C))
    d = J ** (-2 / 3) * np.trace(C) - 3
    return p["C10"] * d + p["C20"] * d ** 2 + p["C30"] * d ** 3 + 0.5 * p["K0"] * (J - 1) ** 2


def test_yeoh_stress_is_twice_energy_derivative():
    """S = 2 dU/dC by central finite differences of the energy (independent of the
    closed form used by the kernel)."""
    p = {"C10": 0.5e6, "C20": -0.02e6, "C30": 0.003e6, "K0": 20e6}
    F = np.array([[1.3, 0.2, -0.1], [0.05, 0.9, 0.15], [0.0, -0.1, 1.1]])
    C = F.T @ F
    Svol, Sdev, Ud, Uv = yeoh_pk2(ftf(tuple(F.ravel())), det9(tuple(F.ravel())),
                                  p["C10"], p["C20"], p["C30"], p["K0"])
    S = np.array(Svol) + np.array(Sdev)
    Sm = np.array([[S[0], S[3], S[5]], [S[3], S[1], S[4]], [S[5], S[4], S[2]]])
    h = 1e-6
    Sfd = np.zeros((3, 3))
    for i in range(3):
        for j in range(3):
            dC = np.zeros((3, 3))
            dC[i, j] += h / 2
            dC[j, i] += h / 2
            Sfd[i, j] = 2 * (_energy(C + dC, p) - _energy(C - dC, p)) / (2 * h)
    assert np.allclose(Sm, Sfd, rtol=1e-6, atol=1e-3 * np.abs(Sfd).max() * 1e-3)
    assert math.isclose(Ud + Uv, _energy(C, p), rel_tol=1e-12)


def _one_hex_model(**mat):
    X, conn = box_mesh(1, 1, 1, 0.01, 0.02, 0.015)
    X = X + 0.001 * np.random.default_rng(3).standard_normal(X.shape)   # distorted
    m = Model(X)
    m.add_hexes(conn, m.add_material(Material(**{**MAT, "hourglass": 0.3, **mat})))
    return m, X


def test_hourglass_and_stress_vanish_for_rigid_motion_and_hourglass_orthogonality():
    """Internal forces are zero after an arbitrary rigid motion of a distorted element, and
    the hourglass energy is zero for any homogeneous deformation x = A X + c."""
    _m, X = _one_hex_model()
    th = 1.1
    R = np.array([[math.cos(th), 0, math.sin(th)], [0, 1, 0], [-math.sin(th), 0, math.cos(th)]])
    A = np.array([[1.2, 0.3, 0.0], [-0.1, 0.8, 0.2], [0.1, 0.0, 1.1]])
    for T, expect_zero_force in ((R, True), (A, False)):
        mm, _ = _one_hex_model()
        mm.set_initial_positions(X @ T.T + np.array([0.3, -0.2, 0.1]))
        mm.set_dt(1e-9)
        h = mm.run(1, history_every=1, energy_tol=0)
        assert abs(h["artificial_j"][0]) < 1e-20
        if expect_zero_force:
            assert np.max(np.abs(mm._ST.fn)) < 1e-6
            assert abs(h["internal_j"][0]) < 1e-12


def test_hex_nodal_forces_are_the_gradient_of_the_energy():
    """The kernel's nodal forces (its butterfly gather and scatter through J0^-1) equal minus
    the gradient of V0 U(F) + 1/2 k sum_alpha |q_alpha|^2 by central differences, where F and
    q_alpha are formed here from the per-node gradients dN_a and the hourglass vectors
    gamma_alpha,a (the textbook form), on a distorted element in a non-homogeneous state;
    the kernel's own energy partials equal that energy.  No rates, no Prony terms."""
    from tirerr_cli.solver.hex8 import HG, HP_AE, HP_EL, N_HP, hex_forces
    m, X = _one_hex_model()
    m.set_dt(1e-9)
    MA = m._arrays_for_estimate()
    ref, k = m._href, float(m._khg[0])
    dN, hX, V0 = ref["dN"][0], ref["hX"][0], ref["V0"][0]
    gamma = (HG - hX @ dN.T) / 8.0                                   # (4, 8)
    p = {"C10": MAT["C10"], "C20": MAT["C20"], "C30": MAT["C30"], "K0": 2 * MAT["C10"] * MAT["bulk_to_shear"]}

    def energy(x):
        xe = x[MA.conn[0]]                                            # element node order
        F = xe.T @ dN                                                 # sum_a x_a (x) dN_a
        q = gamma @ xe
        return V0 * _energy(F.T @ F, p) + 0.5 * k * np.sum(q * q)

    def kernel(x):
        slots, hp = np.zeros((8, 3)), np.zeros((len(MA.h_lo), N_HP))
        H, S0 = np.zeros((1, max(MA.prony_g.shape[1], 1), 6)), np.zeros((1, 6))
        mj, mje = np.zeros(len(MA.h_lo)), np.zeros(len(MA.h_lo), np.int64)
        hex_forces(x, np.zeros_like(x), MA.conn, MA.Bj, MA.V0, MA.L0, MA.hB, MA.khg, H, S0,
                   MA.h_lo, MA.h_hi, MA.h_mat, MA.matp, MA.prony_g, MA.prony_tau, 0.0, slots,
                   hp, mj, mje, False)
        return slots, hp[0, HP_EL] + hp[0, HP_AE]

    x = X + 0.0006 * np.random.default_rng(7).standard_normal(X.shape)  # strains ~ 5 %
    slots, e_kernel = kernel(x)
    h = 1e-8
    grad = np.zeros_like(x)
    for a in range(8):
        for i in range(3):
            d = np.zeros_like(x)
            d[a, i] = h
            grad[a, i] = (energy(x + d) - energy(x - d)) / (2 * h)
    assert np.abs(gamma @ x[MA.conn[0]]).max() > 1e-4               # hourglass modes excited
    slots = slots[np.argsort(MA.conn[0])]                             # slot a is local node a
    assert np.allclose(slots, -grad, rtol=0, atol=1e-6 * np.abs(grad).max())
    assert e_kernel == pytest.approx(energy(x), rel=1e-12)


def _v6(A):
    return np.array([A[0, 0], A[1, 1], A[2, 2], A[0, 1], A[1, 2], A[0, 2]])


def _m3(a):
    return np.array([[a[0], a[3], a[5]], [a[3], a[1], a[4]], [a[5], a[4], a[2]]])


def test_hex_kernel_with_rates_matches_a_numpy_reference():
    """One distorted, moving element with Prony history, beta damping and bulk viscosity: slots,
    the advanced history and every energy partial equal a plain numpy evaluation of the same
    formulas (PHYSICS §1.2-1.3: exact Prony recursion, Edot = (C^n - C^{n-1}) / (2 dt) with
    F^{n-1} = F - dt Fdot, LS-DYNA bulk viscosity in compression), written from dN and the
    hourglass vectors gamma, not from the kernel's butterfly and tuple algebra."""
    from tirerr_cli.solver.hex8 import (
        HG,
        HP_AE,
        HP_BULK,
        HP_DAMP,
        HP_EL,
        HP_VD,
        HP_WPRONY,
        M_CD,
        M_K0,
        M_LAM0,
        M_MU0,
        M_Q1,
        M_Q2,
        M_RHO,
        N_HP,
        hex_forces,
    )
    g, tau = (0.3, 0.15), (2e-5, 3e-4)
    m, X = _one_hex_model(prony_g=g, prony_tau=tau, beta=2e-4)
    m.set_dt(1e-9)
    MA = m._arrays_for_estimate()
    ref, k = m._href, float(m._khg[0])
    dN, hX, V0 = ref["dN"][0], ref["hX"][0], ref["V0"][0]
    mp = MA.matp[0]
    rng = np.random.default_rng(11)
    x = X + 0.0004 * rng.standard_normal(X.shape)
    dt = 2e-6
    H0 = 3e4 * rng.standard_normal((1, 2, 6))
    S0 = 5e4 * rng.standard_normal((1, 6))
    out = {}
    for name, v in (("compressing", -40.0 * (X - X.mean(0))), ("expanding", 40.0 * (X - X.mean(0)))):
        v = v + 0.5 * rng.standard_normal(X.shape)
        slots, hp = np.zeros((8, 3)), np.zeros((len(MA.h_lo), N_HP))
        H, S0k = H0.copy(), S0.copy()
        mj, mje = np.zeros(len(MA.h_lo)), np.zeros(len(MA.h_lo), np.int64)
        hex_forces(x, v, MA.conn, MA.Bj, MA.V0, MA.L0, MA.hB, MA.khg, H, S0k, MA.h_lo, MA.h_hi,
                   MA.h_mat, MA.matp, MA.prony_g, MA.prony_tau, dt, slots, hp, mj, mje, True)
        # ---- numpy reference
        xe, ve = x[MA.conn[0]], v[MA.conn[0]]
        F, Fd = xe.T @ dN, ve.T @ dN
        J = np.linalg.det(F)
        C = F.T @ F
        Ci = np.linalg.inv(C)
        I1 = np.trace(C)
        d = J ** (-2 / 3) * I1 - 3
        Up = MAT["C10"] + 2 * MAT["C20"] * d + 3 * MAT["C30"] * d * d
        Sdev = 2 * Up * J ** (-2 / 3) * (np.eye(3) - I1 / 3 * Ci)
        K0 = mp[M_K0]
        Svol = J * K0 * (J - 1) * Ci
        Fo = F - dt * Fd
        Ed = (C - Fo.T @ Fo) / (2 * dt)
        mu0 = mp[M_MU0]
        Hn, w_pr, vd = [], 0.0, 0.0
        for i in range(2):
            a = math.exp(-dt / tau[i])
            b = g[i] * (1 - a) * tau[i] / dt
            Ho = _m3(H0[0, i])
            Hi = a * Ho + b * (Sdev - _m3(S0[0]))
            Hn.append(Hi)
            w_pr += 0.5 * V0 * dt * np.sum((Ho + Hi) * Ed)
            Hm = 0.5 * (Ho + Hi)
            vd += V0 * dt * np.sum(Hm * Hm) / (2 * g[i] * mu0 * tau[i])
        Sd = 2e-4 * (mp[M_LAM0] * np.trace(Ed) * np.eye(3) + 2 * mu0 * Ed)
        rate = np.sum(Ci * Ed)
        w_bv = 0.0
        if rate < 0:
            L = (V0 * J) ** (1 / 3)
            q = mp[M_RHO] / J * L * (mp[M_Q2] * L * rate ** 2 - mp[M_Q1] * mp[M_CD] * rate)
            Sd = Sd - q * J * Ci
            w_bv = -V0 * q * J * rate * dt
        S = Svol + (1 - sum(g)) * Sdev + sum(Hn) + Sd
        gamma = (HG - hX @ dN.T) / 8.0
        qh = gamma @ xe
        f = V0 * dN @ (F @ S).T + k * gamma.T @ qh          # f_a = V0 P dN_a + sum gamma Q
        assert np.allclose(slots, -f, rtol=0, atol=1e-9 * np.abs(f).max())
        for i in range(2):
            assert np.allclose(H[0, i], _v6(Hn[i]), rtol=1e-11, atol=1e-9 * np.abs(Hn[i]).max())
        assert np.allclose(S0k[0], _v6(Sdev), rtol=1e-11, atol=1e-6)
        U = MAT["C10"] * d + MAT["C20"] * d ** 2 + MAT["C30"] * d ** 3
        expect = {HP_EL: V0 * (0.5 * K0 * (J - 1) ** 2 + (1 - sum(g)) * U), HP_WPRONY: w_pr,
                  HP_VD: vd, HP_DAMP: V0 * np.sum(Sd * Ed) * dt, HP_AE: 0.5 * k * np.sum(qh * qh),
                  HP_BULK: w_bv}
        for col, val in expect.items():
            assert hp[0, col] == pytest.approx(val, rel=1e-9, abs=1e-12 * abs(expect[HP_EL])), (name, col)
        out[name] = (rate, hp[0, HP_BULK])
    assert out["compressing"][0] < 0 < out["expanding"][0]   # both branches of the viscosity
    assert out["compressing"][1] > 0 and out["expanding"][1] == 0.0


def test_pressure_closed_form_matches_gauss():
    X = np.array([[0, 0, 0], [1.0, 0.1, 0.05], [1.2, 1.1, 0.3], [-0.1, 0.9, -0.1]])
    f = np.array(_face_force(X, 0, np.array([[0, 1, 2, 3]]), 2.5, X, X, X, 0.0)).reshape(4, 3)
    assert np.allclose(f, face_forces_np(X, [0, 1, 2, 3], 2.5), rtol=1e-12, atol=1e-14)


def test_signed_distance_cleat_face_pushes_horizontally():
    dx = 0.001
    z = np.zeros(61)
    z[30:56] = 0.02                       # 25 mm wide, 20 mm high cleat, steep faces
    x0 = 0.0
    # point just inside the rising face, half way up
    d, nx, nz = signed_distance(0.0298, 0.01, x0, dx, z, 8)
    assert d < 0 and nx < -0.9 and abs(nz) < 0.2
    # far above: positive, vertical normal
    d, nx, nz = signed_distance(0.045, 0.03, x0, dx, z, 8)
    assert math.isclose(d, 0.01, rel_tol=1e-12) and math.isclose(nz, 1.0)
    # inside the top surface: vertical push
    d, nx, nz = signed_distance(0.045, 0.019, x0, dx, z, 8)
    assert math.isclose(d, -0.001, rel_tol=1e-9) and nz > 0.999


def _small_dynamic_model(hourglass_form="stiffness", n=(4, 3, 2)):
    X, conn = box_mesh(*n, 0.04, 0.03, 0.02)
    m = Model(X)
    m.add_hexes(conn, m.add_material(Material(**MAT, prony_g=(0.2, 0.1), prony_tau=(1e-4, 1e-3),
                                              beta=1e-7, alpha=5.0, hourglass_form=hourglass_form)))
    m.set_road(Road(-0.1, 0.002, 0.002 * np.sin(np.arange(200) * 0.3)), select(X, 2, 0.0),
               mu=0.8)
    m.set_gravity((0, 0, -9.81))
    m.set_initial_velocity((0.5, 0.0, -0.2), omega=(0, 3.0, 0), center=(0.02, 0.015, 0.01))
    m.add_pressure([[4 + 5 * 3 + 0, 4, 9, 4 + 5 * 3 + 5]], 0.0)
    m.set_dt(None)
    return m


@pytest.mark.parametrize("form", ["stiffness", "physical"])
def test_bit_identical_for_any_thread_count(form):
    """(16 x 6 x 4 = 384 hexes: three element chunks, so the threads share the hex kernel,
    with the physical hourglass in it for that form)"""
    if numba.config.NUMBA_NUM_THREADS < 2:
        pytest.skip("needs 2 threads")
    out = []
    for nt in (1, 2):
        m = _small_dynamic_model(form, (16, 6, 4))
        h = m.run(300, history_every=50, threads=nt)
        out.append((m.positions.copy(), m.velocities.copy(), h["total_j"].copy(),
                    h["contact_fz"].copy()))
    for a, b in zip(*out):
        assert np.array_equal(a, b)


def test_checkpoint_resume_is_bit_for_bit():
    a = _small_dynamic_model()
    a.run(400, history_every=100)
    b = _small_dynamic_model()
    b.run(200, history_every=100)
    st = {k: v.copy() for k, v in b.get_state().items()}
    c = _small_dynamic_model()
    c.set_state(st)
    c.run(200, history_every=100)
    assert np.array_equal(a.positions, c.positions)
    assert np.array_equal(a._ST.H, c._ST.H)
    assert np.array_equal(a._ST.ut, c._ST.ut)
    assert np.array_equal(a.history["total_j"][-1:], c.history["total_j"][-1:])


def test_blow_up_guard_names_step():
    X, conn = box_mesh(3, 3, 3, 0.03, 0.03, 0.03)
    m = Model(X)
    m.add_hexes(conn, m.add_material(Material(**MAT, bulk_q1=0.0, bulk_q2=0.0)))
    m.set_initial_velocity(1e-3 * np.random.default_rng(0).standard_normal((len(X), 3)))
    m.set_dt(3.0 * m.stable_dt()["dt"])
    with pytest.raises(SolverBlowUp) as ei:
        m.run(5000, history_every=100)
    assert ei.value.step is not None and ei.value.step < 5000
    assert "step" in str(ei.value) and "node" in str(ei.value)


def test_mass_scaling_reaches_target_and_reports():
    X, conn = box_mesh(4, 4, 2, 0.04, 0.04, 0.01)
    m = Model(X)
    m.add_hexes(conn, m.add_material(Material(**MAT)))
    m.add_membranes(np.array([[0, 1, 6, 5], [1, 2, 7, 6]]) + 2 * 25, 200e9, 0.2e-6, 1e-3, 1.5,
                    angle_deg=30.0)
    est0 = m.stable_dt()
    target = 3.0 * est0["dt"]
    rep = m.mass_scale(target)
    assert rep["added_mass_kg"] > 0 and rep["added_fraction"] > 0
    assert set(rep["by_group"]) >= {"material 0", "membrane nodes"}
    est1 = m.stable_dt()
    assert est1["dt"] >= 0.97 * target
    assert m.dt == target


def test_mass_scaling_by_the_global_mode_reaches_the_target_with_less_mass():
    """Stiff cords on a few nodes of a rubber block: the nodal estimate adds mass to every node
    a cord touches as if each were alone; the global method adds mass only where the highest
    modes live until the assembled mesh's own estimate meets the target (checked by the
    independent stable_dt, from a fresh start vector), and a later model takes the same scaling
    without computing it. (Here the cord modes spread over the patch, so the saving is 26 %; on
    the paper tyre, whose highest modes sit on a few crown nodes, 0.9 % against 78 % of its mass
    for 6 us: docs/performance/tried.md.)"""
    def build():
        X, conn = box_mesh(4, 4, 2, 0.04, 0.04, 0.01)
        m = Model(X)
        m.add_hexes(conn, m.add_material(Material(**MAT)))
        m.add_membranes(np.array([[0, 1, 6, 5], [1, 2, 7, 6], [5, 6, 11, 10]]) + 2 * 25, 200e9,
                        0.2e-6, 1e-3, 1.5, angle_deg=30.0)
        return m

    target = 1.6 * build().stable_dt()["dt"]
    nodal = build()
    rep_n = nodal.mass_scale(target)
    glob = build()
    rep_g = glob.mass_scale(target, method="global")
    assert rep_g["method"] == "global"
    assert rep_g["by_group"]["nodes of the highest modes"] > 0
    assert 0 < rep_g["added_mass_kg"] < rep_n["added_mass_kg"]
    assert glob.stable_dt()["dt"] >= 0.99 * target
    assert glob.dt == target
    again = build()
    again.set_mass_scaling(glob._hex_density_scale, glob._nodal_added_mass, target)
    np.testing.assert_array_equal(again.nodal_mass, glob.nodal_mass)
    with pytest.raises(ValueError, match="nodal or global"):
        build().mass_scale(target, method="modal")


def test_global_mass_scaling_finds_every_cluster_of_fast_modes():
    """Two cord patches far apart, one stiffer: once the first patch's mode has its mass, the
    other patch's mode is the highest, though the last mode vector hardly holds it; the method
    must still meet the target on the whole mesh (stable_dt from a fresh start decides)."""
    X, conn = box_mesh(12, 4, 2, 0.12, 0.04, 0.01)
    top = 2 * 13 * 5
    def patch(i0):
        return np.array([[i0, i0 + 1, i0 + 14, i0 + 13], [i0 + 1, i0 + 2, i0 + 15, i0 + 14]]) + top

    for e_b in (150e9, 185e9):
        m = Model(X)
        m.add_hexes(conn, m.add_material(Material(**MAT)))
        m.add_membranes(patch(0), 200e9, 0.2e-6, 1e-3, 1.5, angle_deg=30.0)
        m.add_membranes(patch(9), e_b, 0.2e-6, 1e-3, 1.5, angle_deg=30.0)
        target = 1.5 * m.stable_dt()["dt"]
        m.mass_scale(target, method="global")
        assert m.stable_dt()["dt"] >= 0.99 * target, e_b
        added = m._nodal_added_mass
        assert added[np.unique(patch(0))].sum() > 0 and added[np.unique(patch(9))].sum() > 0


def test_smooth_ramp_amplitude():
    a = Amplitude.smooth_ramp(2.0, t_start=1.0)
    assert a(0.5) == 0.0 and a(3.5) == 1.0 and math.isclose(a(2.0), 0.5)


def test_inv_cbrt_matches_the_library_cube_root():
    """J^(-1/3) by the Newton path near J = 1 and the library path elsewhere, against numpy's
    cube root (an independent implementation) to a few ulp, on both sides of the switch."""
    from tirerr_cli.solver.constitutive import inv_cbrt

    J = np.concatenate([np.linspace(0.85, 1.15, 30001), np.geomspace(1e-3, 1e3, 301), [0.9, 1.1]])
    got = np.array([inv_cbrt(float(j)) for j in J])
    assert np.max(np.abs(got * np.cbrt(J) - 1.0)) < 2e-15


@pytest.mark.parametrize("form", ["stiffness", "physical"])
def test_inverted_element_stops_the_run(form):
    """An element turned inside out (its far top edge pushed through its bottom face) stops the run
    with 'inverted element' and names it, whichever hourglass form (the guard once sat in the
    physical form's reduction only)."""
    X, conn = box_mesh(2, 1, 1, 0.02, 0.01, 0.01)
    m = Model(X)
    m.add_hexes(conn, m.add_material(Material(**MAT, hourglass_form=form)))
    x = X.copy()
    far_top = (X[:, 0] > 0.015) & (X[:, 2] > 0.005)          # in the second element only
    x[far_top, 2] = -0.02                                    # its centroid Jacobian < 0
    m.set_initial_positions(x)
    m.set_dt(1e-8)
    with pytest.raises(SolverBlowUp) as ei:
        m.run(3, history_every=1, energy_tol=1e9)
    assert ei.value.kind == "inverted element" and ei.value.element == 1
