"""Verification of the road-edge contact pass (contact_edges.py): one hexahedron on a ridge
narrower than its edge, resting and sliding.

Registered in verify_common.CASES (verify.py imports this module at its end).
"""

from __future__ import annotations

import numpy as np

from .meshes import box_mesh, select
from .model import Model, Road
from .verify_common import _row, case, rubber

A_M, B_M, H_M = 0.04, 0.02, 0.01      # the element: 40 mm along x, 20 mm across, 10 mm high
RIDGE_W_M, RIDGE_H_M = 0.008, 0.002   # 8 mm wide (a fifth of the element), 2 mm high
SPACING_M = 0.001


def _ridge_road(x_mid_m: float, ramp_m: float = 0.0) -> Road:
    """Flat road with a ridge RIDGE_W_M wide on top at x_mid_m, sides of ramp_m run (0: one
    road sample)."""
    x = -0.2 + SPACING_M * np.arange(601)
    r = np.abs(x - x_mid_m) - 0.5 * RIDGE_W_M
    z = RIDGE_H_M * np.clip(1.0 - r / max(ramp_m, SPACING_M), 0.0, 1.0)
    return Road(-0.2, SPACING_M, z)


def _hex_on_ridge(edges: bool, x_mid_m: float, z0_m: float, alpha: float = 0.0, vx: float = 0.0,
                  ramp_m: float = 0.0, damping_ratio: float = 0.2, mu: float = 0.0):
    """The element above the road, its bottom at z0_m; with vx its nodes are one rigid block
    driven along x at vx (free to rise, no rotation)."""
    X, conn = box_mesh(1, 1, 1, A_M, B_M, H_M)
    X = X.copy()
    X[:, 2] += z0_m
    m = Model(X)
    m.add_hexes(conn, m.add_material(rubber(alpha=alpha)))
    bottom = select(X, 2, float(X[:, 2].min()))
    # the tyre's contact settings (contact.penalty_scale 1, damping_ratio 0.2)
    m.set_road(_ridge_road(x_mid_m, ramp_m), bottom, mu=mu, damping_ratio=damping_ratio, penalty_scale=1.0,
               edge_angle_deg=20.0 if edges else None)
    m.set_gravity((0, 0, -9.81))
    if vx:
        m.add_rigid_body(np.arange(len(X)), X.mean(axis=0), 0.1, np.eye(3) * 1e-4,
                         {"x": ("velocity", vx), "y": "fixed", "z": "free", "rx": "fixed",
                          "ry": "fixed", "rz": "fixed"})
    m.add_history_nodes(bottom)
    m.set_dt(None)
    return m, bottom


@case("contact_narrow_ridge")
def case_contact_narrow_ridge():
    """A rubber hexahedron 40 mm long on a ridge 8 mm wide and 2 mm high under its middle, its
    nodes 16 mm beyond the ridge on either side. (1) At rest under gravity (mass damping):
    the road carries the weight and the bottom face rests on the ridge, its nodes at the ridge
    height less the penalty compression W / (2 k_face) (two edge lines across the face).
    (2) The element's nodes as one rigid block (free to rise, no rotation) driven
    frictionless at 0.05 m/s over the ridge, here with 45-degree sides: while the whole ridge
    is between the rear and the front nodes the block rides on it (the ridge's largest
    penetration into the bottom face under 10 % of its height). Beside it, node-to-surface
    contact only: the element sinks through the ridge it cannot see. (3) The same drive with
    friction mu = 0.5: while the block rides on the ridge's two top corners alone (its bottom
    face level, the flat road out of reach), the corners slide on the face, so the road's
    force on it is Coulomb's, Fx = -mu Fz (the mean over that window within 2 %)."""
    out = {}
    for edges in (True, False):
        m, bottom = _hex_on_ridge(edges, x_mid_m=0.5 * A_M, z0_m=RIDGE_H_M + 1e-4, alpha=300.0)
        h = m.run(int(0.08 / m.dt), history_every=20)
        W = m.total_mass() * 9.81
        Fz = float(h["contact_fz"][-1])
        z_nodes = float(np.mean([m.positions[i, 2] for i in bottom]))
        kface = float(np.mean(m._contact_kn))
        out[edges] = (Fz, W, z_nodes, RIDGE_H_M - W / (2.0 * kface))
    Fz, W, z, z_ref = out[True]
    e_static = max(abs(Fz - W) / W, abs(z - z_ref) / RIDGE_H_M)
    # sliding: a rigid block driven over a ridge with 45-degree sides; how deep the ridge gets
    # into its bottom face while the ridge is between the nodes
    pen = {}
    vx, ramp = 0.05, RIDGE_H_M      # 45-degree sides, the corners on road samples
    for edges in (True, False):
        m, bottom = _hex_on_ridge(edges, x_mid_m=A_M + 0.01 + 0.5 * RIDGE_W_M + ramp, z0_m=0.0,
                                  vx=vx, ramp_m=ramp, damping_ratio=1.0)
        x_mid = A_M + 0.01 + 0.5 * RIDGE_W_M + ramp
        h = m.run(int((0.01 + A_M + RIDGE_W_M + 2 * ramp) / vx / m.dt), history_every=10)
        lo = float(m.X[bottom, 0].min()) + h["rb0_x"] - h["rb0_x"][0]
        hi = lo + A_M
        between = (lo < x_mid - 0.5 * RIDGE_W_M - ramp) & (hi > x_mid + 0.5 * RIDGE_W_M + ramp)
        zb = float(m.X[bottom, 2].min()) + h["rb0_z"] - h["rb0_z"][0]
        pen[edges] = float(np.max(RIDGE_H_M - zb[between])) if between.any() else float("nan")
    e_slide = pen[True] / RIDGE_H_M
    # sliding with friction: Fx / Fz on the ridge's top corners alone
    mu = 0.5
    m, bottom = _hex_on_ridge(True, x_mid_m=x_mid, z0_m=0.0, vx=vx, ramp_m=ramp, damping_ratio=1.0, mu=mu)
    h = m.run(int((0.01 + A_M + RIDGE_W_M + 2 * ramp) / vx / m.dt), history_every=10)
    lo = float(m.X[bottom, 0].min()) + h["rb0_x"] - h["rb0_x"][0]
    zb = float(m.X[bottom, 2].min()) + h["rb0_z"] - h["rb0_z"][0]
    riding = ((lo < x_mid - 0.5 * RIDGE_W_M - ramp) & (lo + A_M > x_mid + 0.5 * RIDGE_W_M + ramp)
              & (zb > 0.9 * RIDGE_H_M))
    ratio = float(np.mean(h["contact_fx"][riding]) / np.mean(h["contact_fz"][riding])) if riding.sum() > 10 \
        else float("nan")
    e_fric = abs(ratio + mu) / mu
    # one figure for the table: the worst of the three checks, each over its own tolerance
    parts = (e_static / 0.02, e_slide / 0.10, e_fric / 0.02)
    # a check whose window came out empty (NaN) fails the case: max() would drop it
    err = max(parts) if all(np.isfinite(parts)) else float("inf")
    return _row("contact_narrow_ridge", "rest: Fz = W, face at ridge - W/2k; slide: on the ridge, Fx = -mu Fz",
                f"Fz/W = {Fz / W:.4f}, nodes at {z * 1e3:.3f} mm (ref {z_ref * 1e3:.3f}); sliding "
                f"penetration {pen[True] * 1e3:.3f} mm",
                f"ridge {RIDGE_H_M * 1e3:.1f} mm high, {RIDGE_W_M * 1e3:.0f} mm wide", err, 1.0,
                note=(f"error = worst of rest error / 2 % ({100 * e_static:.2f} %) and sliding "
                      f"penetration / 10 % ({100 * e_slide:.1f} %) and, with mu = {mu:g}, "
                      f"|Fx/Fz + mu| / mu / 2 % (Fx/Fz = {ratio:.4f}, {100 * e_fric:.2f} %); node contact "
                      f"only: at rest nodes at {out[False][2] * 1e3:.3f} mm, sliding penetration "
                      f"{pen[False] * 1e3:.2f} mm"))


# ------------------------------------------------------------------ a road that varies across
SLOPE_TAN = 0.3  # a cross-slope of 16.7 degrees: z = tan(theta) y


def _block_on_cross_slope(mu: float):
    """The 20 mm rubber block of contact_static_weight, sheared so that its bottom lies on
    the road z = SLOPE_TAN y (a height field, contact_surface.py), at rest under gravity."""
    a, hh = 0.02, 0.01
    X, conn = box_mesh(2, 2, 1, a, a, hh)
    X = X.copy()
    X[:, 1] -= 0.5 * a
    X[:, 2] += SLOPE_TAN * X[:, 1] + 1e-6
    m = Model(X)
    m.add_hexes(conn, m.add_material(rubber()))
    bottom = np.flatnonzero(np.isclose(X[:, 2], SLOPE_TAN * X[:, 1] + 1e-6))
    x = -1.0 + 0.001 * np.arange(2001)
    y = -0.2 + 0.005 * np.arange(81)
    zs = np.broadcast_to(SLOPE_TAN * y, (x.size, y.size))
    road = Road(-1.0, 0.001, np.zeros(x.size), surface=zs, y0=-0.2, dy=0.005)
    m.set_road(road, bottom, mu=mu)
    m.set_gravity((0, 0, -9.81))
    m.add_history_nodes(np.arange(len(X)))
    m.set_dt(None)
    return m, X


@case("contact_cross_slope")
def case_contact_cross_slope():
    """The rubber block on a road that slopes across the direction of travel (a height field
    z = 0.3 y; the profile contact cannot represent it). With mu = 0.1 < tan(theta) it slides
    down the slope with a = g (sin(theta) - mu cos(theta)) (a point mass on an incline; fit of
    the block's mean velocity along the slope); with mu = 0.5 > tan(theta) it stays (its
    travel over the same time under 1 % of the sliding block's). The contact normal comes
    from the surface's lateral gradient, so a wrong gradient or a friction force outside the
    tangent plane moves the figure."""
    th = np.arctan(SLOPE_TAN)
    s_dir = np.array([0.0, -np.cos(th), -np.sin(th)])  # down the slope
    travel = {}
    fit = {}
    for mu in (0.1, 0.5):
        m, X = _block_on_cross_slope(mu)
        n = int(0.08 / m.dt)
        h = m.run(n, history_every=20)
        t = h["time_s"]
        nodes = range(len(X))
        v_s = np.mean([h[f"node{i}_vy"] * s_dir[1] + h[f"node{i}_vz"] * s_dir[2] for i in nodes], axis=0)
        u_s = np.mean([h[f"node{i}_uy"] * s_dir[1] + h[f"node{i}_uz"] * s_dir[2] for i in nodes], axis=0)
        sel = t > 0.01
        fit[mu] = float(np.polyfit(t[sel], v_s[sel], 1)[0])
        travel[mu] = float(u_s[-1])
    ref = 9.81 * (np.sin(th) - 0.1 * np.cos(th))
    err = abs(fit[0.1] - ref) / ref
    stuck = abs(travel[0.5]) < 0.01 * abs(travel[0.1])
    return _row("contact_cross_slope", "a = g (sin th - mu cos th), mu = 0.1; mu = 0.5 stays",
                f"{fit[0.1]:.4f} m/s^2; mu = 0.5 travels {travel[0.5] * 1e6:.2f} um "
                f"(mu = 0.1: {travel[0.1] * 1e3:.2f} mm)", f"{ref:.4f} m/s^2", err, 0.02,
                ok=err <= 0.02 and stuck)
