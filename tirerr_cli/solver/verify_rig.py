"""Verification of the rig: a rigid body's reaction and free spin, the quarter car, and a
rubber ring rolling on its hub under a quarter car (the integration of rig, contact and
rubber).

Registered in verify_common.CASES (verify.py imports this module at its end).
"""

from __future__ import annotations

import math

import numpy as np

from .meshes import box_mesh, select
from .model import Amplitude, Model, Road
from .verify_common import _row, _zero_crossings, case, rubber


# ------------------------------------------------------------------------------- rigid body
@case("rigid_body_reaction")
def case_rigid_reaction():
    """Rigid plate (own mass 0.5 kg) carrying the bottom nodes of a rubber block, x velocity
    prescribed as a linear ramp (constant acceleration a): mean reaction = (m_plate +
    m_block) a; plus a free rigid body with a full inertia tensor spinning freely:
    angular momentum R I0 R^T w conserved."""
    a_acc = 20.0
    a, hh = 0.02, 0.01
    X, conn = box_mesh(2, 2, 2, a, a, hh)
    mat = rubber(beta=2e-5)      # stiffness damping: damps the block, not its rigid motion
    m = Model(X)
    m.add_hexes(conn, m.add_material(mat))
    bottom = select(X, 2, 0.0)
    T = 0.02
    m.add_rigid_body(bottom, (0.01, 0.01, 0.0), 0.5, np.eye(3) * 1e-4,
                     {"x": ("velocity", a_acc * 1e3 * T, Amplitude.ramp(1e3 * T)), "y": "fixed",
                          "z": "fixed", "rx": "fixed", "ry": "fixed", "rz": "fixed"})
    m.set_dt(None)
    h = m.run(int(T / m.dt), history_every=1)
    t = h["time_s"]
    sel = t > 0.5 * T
    R = np.mean(h["rb_fx"][sel])
    Mt = m.total_mass()
    ref = Mt * a_acc
    e1 = abs(R - ref) / ref
    # free spin of an asymmetric body (own inertia only, one massless dummy node)
    ms = Model(np.zeros((1, 3)))
    I0 = np.array([[2.0, 0.3, 0.1], [0.3, 3.0, -0.2], [0.1, -0.2, 4.0]])
    w0 = np.array([1.0, 2.0, 0.5])
    ms.add_rigid_body([], (0, 0, 0), 1.0, I0, {}, omega=w0)
    ms.set_dt(1e-4)
    ms.run(20000, history_every=1000)
    Rm = ms._ST.rb_R[0]
    w = ms._ST.rb_w[0]
    L0 = I0 @ w0
    L1 = Rm @ I0 @ Rm.T @ w
    e2 = np.linalg.norm(L1 - L0) / np.linalg.norm(L0)
    ok = e1 < 0.01 and e2 < 1e-3
    return _row("rigid_body_reaction", "R = M a; |L - L0|/|L0|",
                f"R = {R:.4f} N vs M a = {ref:.4f} N; spin |dL|/|L| = {e2:.2e} after 20000 steps "
                f"(w dt = {np.linalg.norm(w0)*1e-4:.1e})", f"{ref:.4f} N", max(e1, e2 * 10),
                0.01, ok=ok, note="tolerances: reaction 1 %, angular momentum 1e-3")


@case("quarter_car")
def case_quarter_car():
    """Chassis (300 kg) on a spring (2e5 N/m) above a fixed rigid body, released with the
    spring unstretched: undamped frequency vs sqrt(k/m)/2pi and energy balance, damped
    (zeta 0.3) static deflection vs m g / k, suspension force vs m g and rig reaction
    Fz = suspension force + the body's own weight."""
    out = []
    errs = []
    for c_ratio in (0.0, 0.3):
        m = Model(np.zeros((1, 3)))
        b = m.add_rigid_body([], (0, 0, 0), 10.0, np.eye(3),
                             {k: "fixed" for k in ("x", "y", "z", "rx", "ry", "rz")})
        M, k = 300.0, 2e5
        c = c_ratio * 2 * math.sqrt(k * M)
        m.add_quarter_car(b, M, k, c, height=0.5)
        m.set_gravity((0, 0, -9.81))
        m.set_dt(1e-4)
        h = m.run(30000 if c_ratio else 10000, history_every=1)
        z = h["chassis_z"] - 0.5
        if c_ratio == 0.0:
            zc = _zero_crossings(h["time_s"], z - np.mean(z))
            f = 1 / np.mean(np.diff(zc))
            fr = math.sqrt(k / M) / (2 * math.pi)
            errs.append(abs(f - fr) / fr)
            out.append(f"f {f:.4f} vs {fr:.4f} Hz")
            big = np.max(np.abs(h["kinetic_j"])) + np.max(np.abs(h["susp_spring_j"]))
            drift = np.max(np.abs(h["balance_error_j"])) / big
            errs.append(drift)
        else:
            d = -z[-1]
            dr = M * 9.81 / k
            errs.append(abs(d - dr) / dr)
            errs.append(abs(h["susp_force"][-1] - M * 9.81) / (M * 9.81))
            # the rig carries the suspension force plus the body's own weight (10 kg)
            errs.append(abs(h["rb_fz"][-1] - h["susp_force"][-1] - 10.0 * 9.81) / (M * 9.81))
            out.append(f"deflection {d*1e3:.4f} vs {dr*1e3:.4f} mm, Fsusp {h['susp_force'][-1]:.2f} N,"
                       f" rig Fz {h['rb_fz'][-1]:.2f} N")
    return _row("quarter_car", "sqrt(k/m); m g / k", "; ".join(out), "see computed", max(errs),
                1e-3)


# ------------------------------------------------------------------------------- integration
def ring_mesh(n_theta=48, n_r=2, n_w=2, r_in=0.07, r_out=0.1, width=0.04):
    """Annulus of hexes about the y axis (x forward, z up), VTK order, positive volume."""
    th = np.linspace(0, 2 * np.pi, n_theta, endpoint=False)
    r = np.linspace(r_in, r_out, n_r + 1)
    y = np.linspace(-width / 2, width / 2, n_w + 1)
    T, Rr, Y = np.meshgrid(th, r, y, indexing="ij")
    nodes = np.stack([Rr.ravel() * np.cos(T.ravel()), Y.ravel(), Rr.ravel() * np.sin(T.ravel())], 1)
    nid = lambda i, j, k: ((i % n_theta) * (n_r + 1) + j) * (n_w + 1) + k
    conn = []
    for i in range(n_theta):
        for j in range(n_r):
            for k in range(n_w):
                conn.append([nid(i, j, k), nid(i + 1, j, k), nid(i + 1, j + 1, k), nid(i, j + 1, k),
                             nid(i, j, k + 1), nid(i + 1, j, k + 1), nid(i + 1, j + 1, k + 1),
                             nid(i, j + 1, k + 1)])
    conn = np.array(conn, dtype=np.int64)
    from .hex8 import reference_data
    try:
        reference_data(nodes, conn[:1])
    except ValueError:
        conn = conn[:, [0, 3, 2, 1, 4, 7, 6, 5]]
    return nodes, conn


@case("rolling_ring")
def case_rolling_ring():
    """Integration: a solid rubber ring on a rigid hub (rigid body: x velocity prescribed,
    z and spin free) with a quarter car on top, rolling on the flat road with friction
    mu = 1 under gravity.  Checks: energy balance < 1 % of the largest energy, free-rolling
    spin omega R_out / v within [0.97, 1.05] (rolling radius just under R_out), mean
    vertical contact force = total weight within 3 % over the last third."""
    X, conn = ring_mesh()
    r_out, v = 0.1, 1.0
    mat = rubber(C10=1.0e6, beta=2e-6)
    m = Model(X)
    m.add_hexes(conn, m.add_material(mat))
    rr = np.hypot(X[:, 0], X[:, 2])
    hub = np.flatnonzero(np.abs(rr - 0.07) < 1e-9)
    tread = np.flatnonzero(np.abs(rr - r_out) < 1e-9)
    b = m.add_rigid_body(hub, (0, 0, 0), 1.0, np.diag([1e-3, 2e-3, 1e-3]),
                         {"x": ("velocity", v), "y": "fixed", "z": "free", "rx": "fixed", "ry": "free",
                              "rz": "fixed"})
    mc, k = 5.0, 2e4
    m.add_quarter_car(b, mc, k, 2 * 0.7 * math.sqrt(k * mc), height=0.3)
    m.set_gravity((0, 0, -9.81))
    m.set_road(Road(-0.5, 0.002, np.full(1001, -r_out)), tread, mu=1.0)
    m.set_initial_velocity((v, 0, 0), omega=(0, v / r_out, 0), center=(0, 0, 0))
    m.set_dt(None)
    T = 0.45
    h = m.run(int(T / m.dt), history_every=10)
    t = h["time_s"]
    big = max(np.max(np.abs(h[c])) for c in ("kinetic_j", "internal_j", "external_work_j"))
    err = np.max(np.abs(h["balance_error_j"])) / big
    late = t > 2 * T / 3
    ratio = np.mean(h["rb_omega_y"][late]) * r_out / v
    W = (m.total_mass() + mc) * 9.81
    fz = np.mean(h["contact_fz"][late])
    ok = err < 0.01 and 0.97 <= ratio <= 1.05 and abs(fz - W) / W < 0.03
    return _row("rolling_ring", "energy balance; omega R/v; Fz = weight",
                f"balance {err:.2e}, omega R/v {ratio:.4f}, Fz {fz:.2f} N vs W {W:.2f} N, "
                f"mean Fx {np.mean(h['rb_fx'][late]):.3f} N", "1 % ; [0.97,1.05] ; 3 %",
                err, 0.01, ok=ok, note=f"{len(t)*10} steps, dt {m.dt:.2e} s")
