"""Verification cases of the explicit solver (issue 4).  Each case returns a row dict:

    case, reference (what it is compared against), computed, reference_value, error,
    tolerance, status ("PASS"/"FAIL"), note

``run_cases(names=None)`` runs the registry, ``format_table(rows)`` prints it.  References
are analytic or an independent calculation (scipy root finding, hereditary integral,
beam theory, Richardson extrapolation); tolerances are stated per case.
"""

from __future__ import annotations

import math
import time

import numpy as np

from .meshes import boundary_faces, box_mesh, select
from .model import Amplitude, Model, Road
from .verify_common import CASES, _cantilever, _row, _zero_crossings, case, rubber


def yeoh_dU(I1b, mat):
    d = I1b - 3.0
    return mat.C10 + 2 * mat.C20 * d + 3 * mat.C30 * d * d


def yeoh_cauchy_principal(lams, mat):
    """Closed-form Cauchy principal stresses of the compressible Yeoh model (PHYSICS §1.1)
    for principal stretches lams: sigma_i = (2U'/J)(Bbar_i - I1bar/3) + K0 (J-1)."""
    l = np.asarray(lams, float)
    J = l.prod()
    Bb = J ** (-2 / 3) * l ** 2
    I1b = Bb.sum()
    return 2 * yeoh_dU(I1b, mat) / J * (Bb - I1b / 3) + mat.K0 * (J - 1)


def sin2_velocity(total_disp, T, n=400):
    """Velocity amplitude table v(t)/v_peak = sin^2(pi t/T) (0 after T), and v_peak giving
    ``total_disp``: the motion starts and ends with zero velocity and acceleration."""
    t = np.linspace(0, T, n)
    a = np.sin(np.pi * t / T) ** 2
    t = np.append(t, [T * 1.0001, T * 1e6])
    a = np.append(a, [0.0, 0.0])
    return Amplitude.table(t, a), 2.0 * total_disp / T


def unit_cube(L=0.01):
    return box_mesh(1, 1, 1, L, L, L)


# ------------------------------------------------------------------------------- case 1
def _homogeneous_stretch(kind, lam, mat):
    L = 0.01
    X, conn = unit_cube(L)
    # mass damping of the free lateral motion (velocity -> 0 at the end, no bias)
    mat.alpha = 0.5 * mat.c_dilatational / L
    m = Model(X)
    mid = m.add_material(mat)
    m.add_hexes(conn, mid)
    x0, y0, z0 = select(X, 0, 0), select(X, 1, 0), select(X, 2, 0)
    xl, yl = select(X, 0, L), select(X, 1, L)
    m.fix(x0, "x")
    m.fix(y0, "y")
    m.fix(z0, "z")
    dt = m.stable_dt()["dt"]
    T = 3000 * dt
    amp, vp = sin2_velocity((lam - 1) * L, T)
    g = m.prescribe_velocity(xl, "x", vp, amp)
    if kind == "equibiaxial":
        m.prescribe_velocity(yl, "y", vp, amp)
    m.set_dt(dt)
    m.run(4500, history_every=4500, chunk=100, dt_auto=True)
    h = m.history
    P11 = h[f"bc{g}_fx"][-1] / (L * L)
    lat = m.positions[select(X, 2, L)[0], 2] / L
    return P11, lat


def _closed_uniaxial(lam, mat, kind):
    from scipy.optimize import brentq
    if kind == "uniaxial":
        f = lambda l2: yeoh_cauchy_principal([lam, l2, l2], mat)[1]
        l2 = brentq(f, 0.3, 1.2)
        lams = [lam, l2, l2]
    else:
        f = lambda l3: yeoh_cauchy_principal([lam, lam, l3], mat)[2]
        l3 = brentq(f, 0.1, 1.2)
        lams = [lam, lam, l3]
    sig = yeoh_cauchy_principal(lams, mat)
    J = np.prod(lams)
    return J * sig[0] / lam, lams[2]


@case("homogeneous_yeoh")
def case_homogeneous():
    """One element in uniaxial, equibiaxial tension (lateral faces free, quasi-static,
    dynamic run) and simple shear vs the closed-form compressible Yeoh stress, with the
    free lateral stretch solved independently by scipy brentq."""
    worst = 0.0
    parts = []
    lam = 1.5
    for kind in ("uniaxial", "equibiaxial"):
        mat = rubber()
        P, lat = _homogeneous_stretch(kind, lam, mat)
        Pr, latr = _closed_uniaxial(lam, mat, kind)
        e = max(abs(P - Pr) / abs(Pr), abs(lat - latr) / latr)
        worst = max(worst, e)
        parts.append(f"{kind}: P11 {P/1e6:.5f} vs {Pr/1e6:.5f} MPa, lateral {lat:.5f} vs {latr:.5f}")
    # simple shear, fully prescribed: reaction on the top face = sigma_12 A0
    mat = rubber()
    L = 0.01
    X, conn = unit_cube(L)
    m = Model(X)
    m.add_hexes(conn, m.add_material(mat))
    top = select(X, 1, L)
    m.fix(np.arange(8), "yz")
    m.fix(select(X, 1, 0), "x")
    gam = 0.8
    dt = m.stable_dt()["dt"]
    n = 400
    amp, vp = sin2_velocity(gam * L, n * dt)
    g = m.prescribe_velocity(top, "x", vp, amp)
    m.set_dt(dt)
    m.run(n + 10, history_every=n + 10)
    s12 = m.history[f"bc{g}_fx"][-1] / (L * L)
    ref = 2 * yeoh_dU(3 + gam ** 2, mat) * gam
    e = abs(s12 - ref) / ref
    worst = max(worst, e)
    parts.append(f"shear: s12 {s12/1e6:.5f} vs {ref/1e6:.5f} MPa")
    return _row("homogeneous_yeoh", "closed-form compressible Yeoh (scipy lateral stretch)",
                "; ".join(parts), "see computed", worst, 1e-4)


# ------------------------------------------------------------------------------- case 2
@case("prony_step_relaxation")
def case_prony():
    """Simple shear gamma = 0.01 applied over 4 steps and held: sigma_12(t) vs the exact
    hereditary integral of the Prony series for that linear ramp,
    sigma/sigma_0 = (1-sum g) + sum g_i (tau_i/t_r)(1-exp(-t_r/tau_i)) exp(-(t-t_r)/tau_i),
    which is g_R(t - t_r/2) to O((t_r/tau)^2)."""
    L = 0.01
    X, conn = unit_cube(L)
    m = Model(X)
    dt_probe = Model(X)
    dt_probe.add_hexes(conn, dt_probe.add_material(rubber()))
    dt = dt_probe.stable_dt()["dt"]
    g_i = np.array([0.3, 0.2])
    tau = np.array([50.0, 500.0]) * dt
    mat = rubber(prony_g=tuple(g_i), prony_tau=tuple(tau), bulk_q1=0.0, bulk_q2=0.0)
    m.add_hexes(conn, m.add_material(mat))
    m.fix(np.arange(8), "yz")
    m.fix(select(X, 1, 0), "x")
    gam = 0.01
    nr = 4
    tr = nr * dt
    amp = Amplitude.table([0, tr, tr * 1.01, 1e9], [1, 1, 0, 0])
    g = m.prescribe_velocity(select(X, 1, L), "x", gam * L / tr, amp)
    m.set_dt(dt)
    h = m.run(1500, history_every=5)
    t = h["time_s"]
    s = h[f"bc{g}_fx"] / (L * L)
    sel = t > tr + 0.5 * dt
    s0 = 2 * yeoh_dU(3 + gam ** 2, mat) * gam
    tt = t[sel]
    ratio_ref = (1 - g_i.sum()) + sum(gi * (ti / tr) * (1 - math.exp(-tr / ti))
                                      * np.exp(-(tt - tr) / ti) for gi, ti in zip(g_i, tau))
    err = np.max(np.abs(s[sel] / s0 - ratio_ref))
    gR = 1 - sum(gi * (1 - np.exp(-(tt - tr / 2) / ti)) for gi, ti in zip(g_i, tau))
    err_gR = np.max(np.abs(s[sel] / s0 - gR))
    return _row("prony_step_relaxation", "exact hereditary integral of the ramp (P 2)",
                f"sigma/sigma0 at t=3 tau1: {np.interp(tr + 3*tau[0], tt, s[sel]/s0):.5f}",
                f"{np.interp(tr + 3*tau[0], tt, ratio_ref):.5f}", err, 1e-3,
                note=f"max |ratio - g_R(t - t_r/2)| = {err_gR:.2e}")


# ------------------------------------------------------------------------------- case 3
def _bar(n, L, mat, lateral_fixed=True, A=None):
    h = L / n
    X, conn = box_mesh(n, 1, 1, L, h, h)
    m = Model(X)
    m.add_hexes(conn, m.add_material(mat))
    if lateral_fixed:
        m.fix(np.arange(len(X)), "yz")
    return m, X


@case("p_wave_speed")
def case_p_wave():
    """Smooth velocity step at the end of a laterally constrained bar (1-D strain); the
    half-amplitude front passes x_p at x_p / c_d + t_r/2, c_d = sqrt((K0 + 4 mu0/3)/rho)."""
    mat = rubber(bulk_q1=0.0, bulk_q2=0.0)
    n, L = 200, 1.0
    m, X = _bar(n, L, mat)
    c = mat.c_dilatational
    h = L / n
    tr = 10 * h / c
    v0 = 1e-3
    m.prescribe_velocity(select(X, 0, 0), "x", v0, Amplitude.smooth_ramp(tr))
    ip = select(X, 0, 0.5 * L)
    ip = ip[np.argmin(X[ip, 1] + X[ip, 2])]
    m.add_history_nodes([ip])
    m.set_dt(None)
    nsteps = int((0.75 * L / c + tr) / m.dt)
    hh = m.run(nsteps, history_every=1)
    vt = hh[f"node{ip}_vx"]
    t = hh["time_s"] + 0.5 * m.dt            # velocities are at half steps
    k = int(np.argmax(vt >= 0.5 * v0))
    ta = t[k - 1] + (0.5 * v0 - vt[k - 1]) / (vt[k] - vt[k - 1]) * (t[k] - t[k - 1])
    cm = 0.5 * L / (ta - tr / 2)
    return _row("p_wave_speed", "c_d = sqrt((K0+4mu0/3)/rho)", f"{cm:.3f} m/s", f"{c:.3f} m/s",
                abs(cm - c) / c, 1e-2)


# ------------------------------------------------------------------------------- case 4/5
def _bar_vibration(alpha=0.0, beta=0.0, n_steps=10000):
    mat = rubber(bulk_q1=0.0, bulk_q2=0.0, alpha=alpha, beta=beta)
    n, L = 50, 0.5
    m, X = _bar(n, L, mat)
    m.fix(select(X, 0, 0), "x")
    v0 = 0.01
    vel = np.zeros((len(X), 3))
    vel[:, 0] = v0 * np.sin(0.5 * np.pi * X[:, 0] / L)
    m.set_initial_velocity(vel)
    tip = select(X, 0, L)[0]
    m.add_history_nodes([tip])
    m.set_dt(None)
    h = m.run(n_steps, history_every=1)
    return m, mat, L, h, tip


@case("bar_vibration_undamped")
def case_bar_vibration():
    """Fixed-free laterally constrained bar released in its first mode: frequency vs
    c_d/(4L) and the energy balance over 10 000 steps (drift < 0.5 % of the largest energy)."""
    _m, mat, L, h, tip = _bar_vibration()
    u = h[f"node{tip}_ux"]
    zc = _zero_crossings(h["time_s"], u - u.mean())
    f = 1.0 / np.mean(np.diff(zc))
    fr = mat.c_dilatational / (4 * L)
    big = max(np.max(np.abs(h["kinetic_j"])), np.max(np.abs(h["internal_j"])))
    drift = np.max(np.abs(h["balance_error_j"])) / big
    ok = abs(f - fr) / fr <= 2e-3 and drift < 5e-3
    return _row("bar_vibration_undamped", "f = c_d/(4L); energy drift < 0.5 %",
                f"f = {f:.4f} Hz, drift {drift:.2e}", f"{fr:.4f} Hz", abs(f - fr) / fr, 2e-3,
                ok=ok, note=f"energy drift {drift:.2e} (tol 5e-3), {len(h['time_s'])} steps")


@case("rayleigh_damping")
def case_rayleigh():
    """Damped free vibration of the same bar with alpha and beta: logarithmic decrement vs
    zeta = alpha/(2 omega) + beta omega/2 (PHYSICS §1.3, P 5-6), within 5 %."""
    mat0 = rubber()
    L = 0.5
    w = 2 * math.pi * mat0.c_dilatational / (4 * L)
    alpha = 2 * w * 0.01
    beta = 2 * 0.01 / w
    _m, _mat, L, h, tip = _bar_vibration(alpha, beta, n_steps=6000)
    t = h["time_s"]
    u = h[f"node{tip}_ux"]
    # peaks of u
    k = np.flatnonzero((u[1:-1] > u[:-2]) & (u[1:-1] >= u[2:]) & (u[1:-1] > 0)) + 1
    k = k[: min(len(k), 8)]
    # parabolic refinement of the peak values
    pk = []
    tp = []
    for i in k:
        y0, y1, y2 = u[i - 1], u[i], u[i + 1]
        den = y0 - 2 * y1 + y2
        d = 0.5 * (y0 - y2) / den if den != 0 else 0.0
        pk.append(y1 - 0.25 * (y0 - y2) * d)
        tp.append(t[i] + d * (t[1] - t[0]))
    pk = np.array(pk)
    delta = np.mean(np.log(pk[:-1] / pk[1:]))
    zeta = delta / math.sqrt(4 * math.pi ** 2 + delta ** 2)
    wd = 2 * math.pi / np.mean(np.diff(tp))
    wn = wd / math.sqrt(1 - zeta ** 2)
    zr = alpha / (2 * wn) + beta * wn / 2
    return _row("rayleigh_damping", "zeta = alpha/(2w) + beta w/2", f"zeta = {zeta:.5f}",
                f"{zr:.5f}", abs(zeta - zr) / zr, 0.05, note=f"{len(pk)} peaks")


# ------------------------------------------------------------------------------- case 6
def _spin_model(omega_vec, n_steps):
    L = 0.01
    X, conn = box_mesh(2, 2, 2, L, L, L)
    mat = rubber(prony_g=(0.2, 0.1), prony_tau=(2e-4, 2e-3), beta=2e-7, hourglass=0.5)
    m = Model(X)
    m.add_hexes(conn, m.add_material(mat))
    F0 = np.array([[1.2, 0.1, 0.0], [0.05, 0.9, 0.02], [0.0, -0.03, 0.95]])
    x0 = X @ F0.T
    x0[:, 2] += 0.02 * X[:, 0] * X[:, 1] / L     # bilinear field: excites hourglass modes
    m.set_initial_positions(x0)
    dofs = {"x": "fixed", "y": "fixed", "z": "fixed", "rx": ("velocity", omega_vec[0]),
                "ry": ("velocity", omega_vec[1]), "rz": ("velocity", omega_vec[2])}
    m.add_rigid_body(np.arange(len(X)), x0.mean(0), 0.0, None, dofs)
    m.set_dt(None)
    h = m.run(n_steps, history_every=50)
    return m, h


def _invariants(s):
    tr = np.einsum("eii->e", s)
    tr2 = np.einsum("eij,eji->e", s, s)
    return np.stack([tr, 0.5 * (tr ** 2 - tr2), np.linalg.det(s)], 1)


@case("spinning_prestressed_block")
def case_spin():
    """Pre-stressed block (homogeneous F0 + a bilinear field that loads the hourglass
    modes; Yeoh + Prony + beta) spun through 10 revolutions about a skew axis, against the
    same block held still: invariants of the Cauchy stress, internal and hourglass energy
    must agree to 1e-6 (objectivity of the TL element, the Prony history and the hourglass)."""
    n = 10000
    ref, href = _spin_model(np.zeros(3), n)
    dt = ref.dt
    axis = np.array([1.0, 2.0, 3.0]) / math.sqrt(14.0)
    w = 10 * 2 * math.pi / (n * dt)
    spin, hs = _spin_model(w * axis, n)
    Ir = _invariants(ref.element_stress())
    Is = _invariants(spin.element_stress())
    smax = np.max(np.abs(ref.element_stress()))
    scale = np.array([smax, smax ** 2, smax ** 3])
    e_inv = np.max(np.abs(Is - Ir) / scale)
    e_ie = np.max(np.abs(hs["internal_j"] - href["internal_j"])) / np.max(np.abs(href["internal_j"]))
    e_ae = np.max(np.abs(hs["artificial_j"] - href["artificial_j"])) / np.max(href["artificial_j"])
    revs = spin.history["rb_angle_x"][-1] * 0 + np.linalg.norm(
        [spin.history[f"rb_angle_{c}"][-1] for c in "xyz"]) / (2 * math.pi)
    err = max(e_inv, e_ie, e_ae)
    return _row("spinning_prestressed_block", "same block held still (objectivity)",
                f"{revs:.2f} rev, max rel diff invariants {e_inv:.1e}, IE {e_ie:.1e}, AE {e_ae:.1e}",
                "0", err, 1e-6)


# ------------------------------------------------------------------------------- case 7
def _membrane_pull(angle_deg=None, direction=None, lam=1.02, cf=1.0):
    L = 0.01
    X = np.array([[0, 0, 0], [L, 0, 0], [L, L, 0], [0, L, 0]], float)
    m = Model(X)
    k = 200e9 * 0.1e-6 / 1e-3
    m.add_membranes([[0, 1, 2, 3]], 200e9, 0.1e-6, 1e-3, 1.0, direction=direction,
                    angle_deg=angle_deg, compression_factor=cf)
    m.fix([0, 3], "xyz")
    m.fix([1, 2], "yz")
    n = 200
    m.set_dt(None)
    amp = Amplitude.table([0, n * m.dt, n * m.dt * 1.001, 1e9], [1, 1, 0, 0])
    g = m.prescribe_velocity([1, 2], "x", (lam - 1) * L / (n * m.dt), amp)
    m.run(n + 5, history_every=n + 5)
    lam_c = m.positions[1, 0] / L
    return m.history[f"bc{g}_fx"][-1], k, L, lam_c


@case("membrane_strip")
def case_membrane():
    """Membrane pulled along x (F = diag(lam,1,1)) with cords at 0 and 45 deg (angle and
    direction-vector inputs) and in compression with a softening factor: force vs
    F_x = w lam (E_c A_c/s) cos^4(theta) (lam^2-1)/2 (fibre Green strain rotated)."""
    rows = []
    worst = 0.0
    for ang, dirv, lam, cf in ((0.0, None, 1.02, 1.0), (45.0, None, 1.02, 1.0),
                               (None, (1.0, 1.0, 0.0), 1.02, 1.0), (0.0, None, 0.98, 0.1)):
        F, k, L, lam_c = _membrane_pull(ang, dirv, lam, cf)
        th = math.radians(45.0 if ang is None else ang)
        eps = 0.5 * (lam_c ** 2 - 1) * math.cos(th) ** 2
        ref = L * lam_c * k * (cf if eps < 0 else 1.0) * eps * math.cos(th) ** 2
        e = abs(F - ref) / abs(ref)
        worst = max(worst, e)
        rows.append(f"{'dir' if ang is None else ang}deg lam {lam_c:.4f}: {F:.3f} vs {ref:.3f} N")
    return _row("membrane_strip", "w lam (EcAc/s) cos^4 th (lam^2-1)/2", "; ".join(rows),
                "see computed", worst, 1e-6)


# ------------------------------------------------------------------------------- case 8
@case("hourglass_bending")
def case_hourglass():
    """Cantilever (L/h = 10, one element across the width) with 1, 2, 4, 8 cube elements
    through the thickness (hourglass kappa = 0.1): tip deflection vs Timoshenko beam theory.
    With one element through the thickness all bending is carried by the hourglass
    stiffness (AE >> IE, deflection off by kappa); the error must fall monotonically, the
    finest mesh be within 2 % of beam theory with artificial energy < 5 % of internal."""
    nts = (1, 2, 4, 8)
    res = [_cantilever(nt) for nt in nts]
    d = np.array([r[0] for r in res])
    ref = res[0][1]
    errs = np.abs(d - ref) / ref
    p = math.log(abs(d[2] - d[1]) / abs(d[3] - d[2])) / math.log(2)
    ae = res[-1][2]
    ok = bool(np.all(np.diff(errs) < 0)) and errs[-1] < 0.02 and ae < 0.05
    return _row("hourglass_bending", "Timoshenko PL^3/3EI + PL/(kGA)",
                "delta/ref = " + ", ".join(f"{x/ref:.4f}" for x in d)
                + " (nt=1,2,4,8); observed order " + f"{p:.2f}; AE/IE = "
                + ", ".join(f"{r[2]:.3g}" for r in res), f"{ref*1e3:.5f} mm", errs[-1], 0.02,
                ok=ok, note=f"AE/IE finest {ae:.4f} (tol 0.05); errors must decrease")


# ------------------------------------------------------------------------------- case 9
def _bonded_block(n):
    a, hh = 0.01, 0.005                       # 1/8 model of a 20 x 20 x 10 mm block
    X, conn = box_mesh(n, n, max(n // 2, 1), a, a, hh)
    mat = rubber()
    m = Model(X)
    m.add_hexes(conn, m.add_material(mat))
    m.fix(select(X, 0, 0), "x")
    m.fix(select(X, 1, 0), "y")
    m.fix(select(X, 2, 0), "z")
    top = select(X, 2, hh)
    m.fix(top, "xy")
    T = 0.012
    amp, vp = sin2_velocity(-0.1 * hh, T)
    g = m.prescribe_velocity(top, "z", vp, amp)
    mat.alpha = 2 * 0.5 * (math.pi / 2) * math.sqrt(mat.mu0 / mat.density) / hh * 2
    m.set_dt(None)
    nsteps = int(1.25 * T / m.dt)
    m.run(nsteps, history_every=max(nsteps // 20, 1))
    return -4 * m.history[f"bc{g}_fz"][-1]          # full block force [N]


@case("bonded_block_compression")
def case_bonded_block():
    """Bonded 20x20x10 mm rubber block compressed 10 % quasi-statically (1/8 model, slow
    sin^2 velocity ramp, mass damping): reaction force on meshes n = 2, 4, 8, 16 elements
    per half width; converged when the change between the two finest meshes is < 1 %;
    observed order p from the three finest and the Richardson extrapolation reported."""
    ns = (2, 4, 8, 16)
    F = np.array([_bonded_block(n) for n in ns])
    p = math.log(abs(F[2] - F[1]) / abs(F[3] - F[2])) / math.log(2)
    ch = abs(F[3] - F[2]) / abs(F[3])
    Fex = F[3] + (F[3] - F[2]) / (2 ** p - 1) if p > 0 else F[3]
    return _row("bonded_block_compression", "mesh convergence (Richardson)",
                "F = " + ", ".join(f"{f:.2f}" for f in F) + f" N (n=2,4,8,16); order {p:.2f}",
                f"extrapolated {Fex:.2f} N", ch, 0.01,
                note="error = relative change between the two finest meshes")


# ------------------------------------------------------------------------------- case 10
def _dt_run(factor, n_steps=2000, seed=0, mat=None, perturb=0.0):
    L = 0.01
    X, conn = box_mesh(6, 6, 6, L, L, L)
    if perturb:
        rng = np.random.default_rng(seed + 1)
        inner = np.all((X > 1e-9) & (X < L - 1e-9), axis=1)
        X = X.copy()
        X[inner] += perturb * (L / 6) * rng.uniform(-1, 1, (inner.sum(), 3))
    m = Model(X)
    m.add_hexes(conn, m.add_material(mat or rubber(bulk_q1=0.0, bulk_q2=0.0)))
    rng = np.random.default_rng(seed)
    m.set_initial_velocity(1e-3 * rng.standard_normal((len(X), 3)))
    est = m.stable_dt()
    m.set_dt(factor * est["dt"])
    try:
        h = m.run(n_steps, history_every=10, energy_tol=0.0)
    except Exception:  # noqa: BLE001 (any failure = unstable)
        return False, est, None
    ke = h["kinetic_j"]
    ok = np.all(np.isfinite(ke)) and np.max(np.abs(ke)) < 10 * max(abs(ke[0]), 1e-30)
    return bool(ok), est, h


@case("stable_time_step")
def case_dt():
    """(a) 20 000 steps at the estimated step on a distorted mesh with default rubber
    (bulk viscosity, beta damping) stay bounded; (b) on a uniform 6^3 cube mesh the true
    limit found by bisection is within [1, 1.3] x the estimate (safety 0.9 included)."""
    ok_long, _est_long, _h = _dt_run(1.0, 20000, mat=rubber(beta=1e-7), perturb=0.3)
    lo, hi = 1.0, 2.0
    ok_lo = _dt_run(lo)[0]
    for _ in range(8):
        mid = 0.5 * (lo + hi)
        if _dt_run(mid)[0]:
            lo = mid
        else:
            hi = mid
    ratio = 0.5 * (lo + hi)
    ok = ok_long and ok_lo and 1.0 <= ratio <= 1.3
    return _row("stable_time_step", "bisection of the true limit on a uniform mesh",
                f"true/estimate = {ratio:.3f}; long run bounded: {ok_long}", "[1, 1.3]",
                max(0.0, ratio - 1.3, 1.0 - ratio), 0.0, ok=ok)


# ------------------------------------------------------------------------------- contact
def _block_on_road(vx=0.0, mu=0.0, n_steps=None, road=None, alpha=None):
    a, hh = 0.02, 0.01
    X, conn = box_mesh(2, 2, 1, a, a, hh)
    mat = rubber()
    m = Model(X)
    m.add_hexes(conn, m.add_material(mat))
    bottom = select(X, 2, 0.0)
    road = road or Road(-1.0, 0.001, np.zeros(3001))
    m.set_road(road, bottom, mu=mu)
    m.set_gravity((0, 0, -9.81))
    if vx:
        m.set_initial_velocity((vx, 0, 0))
    if alpha is not None:
        mat.alpha = alpha
    m.add_history_nodes(select(X, 2, hh))
    m.set_dt(None)
    return m, X


@case("contact_static_weight")
def case_contact_static():
    """Rubber block resting on the flat road under gravity (mass damping): contact force =
    weight."""
    m, _X = _block_on_road(alpha=2000.0)
    n = int(0.05 / m.dt)
    h = m.run(n, history_every=10)
    W = m.total_mass() * 9.81
    Fz = h["contact_fz"][-1]
    return _row("contact_static_weight", "weight m g", f"{Fz:.6f} N", f"{W:.6f} N",
                abs(Fz - W) / W, 1e-3)


@case("contact_friction_sliding")
def case_contact_sliding():
    """Block sliding on the flat road with mu = 0.3: deceleration = mu g (fit of the mean
    velocity while sliding) and the energy balance incl. friction dissipation."""
    mu = 0.3
    m, X = _block_on_road(vx=0.5, mu=mu)
    n = int(0.12 / m.dt)
    h = m.run(n, history_every=20)
    t = h["time_s"]
    top = select(X, 2, 0.01)
    vmean = np.mean([h[f"node{i}_vx"] for i in top], axis=0)
    sel = (t > 0.02) & (vmean > 0.05)
    a = np.polyfit(t[sel], vmean[sel], 1)[0]
    ref = -mu * 9.81
    big = max(np.max(np.abs(h["kinetic_j"])), np.max(h["friction_j"]))
    drift = np.max(np.abs(h["balance_error_j"])) / big
    err = abs(a - ref) / abs(ref)
    return _row("contact_friction_sliding", "a = -mu g", f"{a:.4f} m/s^2", f"{ref:.4f} m/s^2",
                err, 0.02, ok=err <= 0.02 and drift < 0.01,
                note=f"energy balance error {drift:.2e} of max energy (tol 1e-2)")


# ------------------------------------------------------------------------------- pressure
@case("pressure_energy_balance")
def case_pressure():
    """Rubber slab (bottom bonded) under a follower pressure ramped by a smooth step on its
    top face, then held: energy balance error < 1 % of the largest energy, and the final
    pressure work split into stored + dissipated energy."""
    L, H = 0.02, 0.005
    X, conn = box_mesh(4, 4, 2, L, L, H)
    mat = rubber(beta=1e-6)
    m = Model(X)
    m.add_hexes(conn, m.add_material(mat))
    m.fix(select(X, 2, 0), "xyz")
    faces = boundary_faces(X, conn, 2, H, outward=True)
    m.add_pressure(faces, 1e5, Amplitude.smooth_ramp(0.004))
    m.set_dt(None)
    h = m.run(int(0.008 / m.dt), history_every=10)
    big = max(np.max(np.abs(h[k])) for k in ("kinetic_j", "internal_j", "external_work_j"))
    err = np.max(np.abs(h["balance_error_j"])) / big
    return _row("pressure_energy_balance", "E_total constant", f"max |dE|/E_max = {err:.2e}",
                "0", err, 1e-2, note=f"W_pressure {h['w_pressure_j'][-1]:.4e} J, IE "
                f"{h['internal_j'][-1]:.4e} J, damping {h['damping_j'][-1]:.3e} J")


# ------------------------------------------------------------------------------- runner
def run_cases(names=None):
    """Run the named cases (default all) and return their rows (with wall time)."""
    names = list(CASES) if names is None else list(names)
    rows = []
    for n in names:
        if n not in CASES:
            raise KeyError(f"unknown case {n!r}; known: {', '.join(CASES)}")
        t0 = time.perf_counter()
        try:
            r = CASES[n]()
        except Exception as exc:  # noqa: BLE001 (a crashing case is a failing case)
            r = _row(n, "-", f"error: {type(exc).__name__}: {exc}", "-", math.inf, 0.0, ok=False)
        r["wall_s"] = time.perf_counter() - t0
        rows.append(r)
    return rows


def format_table(rows):
    lines = []
    for r in rows:
        lines.append(f"{r['status']:4s}  {r['case']:28s} err {r['error']:.3g} (tol {r['tolerance']:.3g})"
                     f"  [{r.get('wall_s', 0):.1f} s]")
        lines.append(f"      ref: {r['reference']} = {r['reference_value']}")
        lines.append(f"      got: {r['computed']}")
        if r.get("note"):
            lines.append(f"      note: {r['note']}")
    n_fail = sum(r["status"] != "PASS" for r in rows)
    lines.append(f"{len(rows) - n_fail}/{len(rows)} PASS")
    return "\n".join(lines)


# the cases in their own modules register themselves in CASES
from . import verify_bending, verify_contact, verify_rig  # noqa: E402,F401

if __name__ == "__main__":
    import sys
    print(format_table(run_cases(sys.argv[1:] or None)))
