"""The rolling start: a steady-rolling velocity field on the statically loaded tyre
(PHYSICS §5.3; issue "a start that has settled before the measurement").

Superposing a rigid spin v/R on the loaded tyre turns the flattened footprint with the wheel,
so the road has to flatten the tread anew and the mismatch between the guessed radius and the
free-rolling one kicks the wheel's rotational mode (22-25 Hz, lightly damped). In steady
rolling the deformed shape is stationary in the axle frame and the material flows through it
(what ABAQUS/Standard's steady-state transport computes before an explicit rolling run): a
material point at reference angle Theta sits at chi(Theta + w t), so its velocity in the axle
frame is -w d(chi)/d(theta) (the wheel turns towards -theta when it rolls towards +x, see
mesh/revolve.py). On the revolved mesh, with the loaded positions x_k of one section node in
the sector planes k,

    T_k = (x_{k+1} - x_{k-1}) / (2 sin(d_theta))

is d(chi)/d(theta), exact (T = -e_y x x, so that -w T = w e_y x x) wherever the shape is a rigidly
turned circle, so away from the footprint the start is the rigid spin; in the footprint T follows the flattened tread.
On unequal sectors (a refined arc, mesh/sectors.py) with steps h- behind and h+ ahead the
three-point weights a x_{k-1} + b x_k + c x_{k+1} are the ones exact for 1, cos and sin:

    c = 1 / (sin h+ + sin h- * s+^2 / s-^2),  a = -c s+^2 / s-^2,  b = -a - c,  s+- = sin(h+- / 2)

which are the formula above when h- = h+.
Footprint nodes are at rest on the road in free rolling, v - w T_x = 0, which gives the
free-rolling radius R_e = T_x at the footprint centre (for a belted tyre it lies between the
loaded and the unloaded radius: the belt hardly stretches as it flattens) and w = v / R_e.
"""

from __future__ import annotations

import numpy as np


def sector_tangent(x: np.ndarray, n_sectors: int, n_section: int,
                   theta_rad: np.ndarray | None = None) -> np.ndarray:
    """d(chi)/d(theta) per node of a revolved mesh (node id = k * n_section + p), periodic in k;
    `theta_rad`: the sector planes' angles (None: equal sectors)."""
    if x.shape[0] != n_sectors * n_section:
        raise ValueError(f"{x.shape[0]} nodes is not {n_sectors} sectors x {n_section} section nodes")
    xs = x.reshape(n_sectors, n_section, 3)
    if theta_rad is None:
        dth = 2.0 * np.pi / n_sectors
        return ((np.roll(xs, -1, axis=0) - np.roll(xs, 1, axis=0)) / (2.0 * np.sin(dth))).reshape(-1, 3)
    th = np.asarray(theta_rad, dtype=float)
    if th.shape != (n_sectors,):
        raise ValueError(f"{th.size} sector angles for {n_sectors} sectors")
    h_ahead = np.mod(np.roll(th, -1) - th, 2.0 * np.pi)
    h_behind = np.mod(th - np.roll(th, 1), 2.0 * np.pi)
    r = (np.sin(0.5 * h_ahead) / np.sin(0.5 * h_behind)) ** 2
    c = 1.0 / (np.sin(h_ahead) + np.sin(h_behind) * r)
    a = -c * r
    b = -a - c
    t = a[:, None, None] * np.roll(xs, 1, axis=0) + b[:, None, None] * xs + c[:, None, None] * np.roll(xs, -1, axis=0)
    return t.reshape(-1, 3)


def revolved_tangent(x: np.ndarray, mesh_attrs: dict) -> np.ndarray | None:
    """sector_tangent on a mesh.h5's own sector layout (its sector count, section nodes and
    sector angles, unequal on a refined arc); None when the mesh is not a revolved one."""
    n_sec = int(mesh_attrs.get("circumferential_elements", 0))
    n_2d = int(mesh_attrs.get("section_nodes", 0))
    if n_sec <= 0 or n_2d <= 0 or n_sec * n_2d != x.shape[0]:
        return None
    return sector_tangent(x, n_sec, n_2d, mesh_attrs.get("sector_angles_rad"))


def free_rolling_radius(x: np.ndarray, tangent: np.ndarray, tread_nodes: np.ndarray,
                        road_z: np.ndarray, centre_x: float, touch_tol_m: float = 0.2e-3) -> float:
    """R_e = mean T_x of the touching tread nodes in the middle half of the footprint, or of those
    nearest its middle when none lies in it (NaN when none touch). `road_z`: road height under
    each tread node."""
    xt = x[tread_nodes]
    touch = xt[:, 2] <= road_z + touch_tol_m
    if not touch.any():
        return float("nan")
    dx = xt[touch, 0] - centre_x
    a, b = float(dx.min()), float(dx.max())
    off = np.abs(dx - 0.5 * (a + b))
    mid = off <= 0.25 * (b - a) + 1e-12
    if not mid.any():
        # two sector planes in the footprint, one each side of its middle (no plane on the
        # bottom): the nodes nearest the middle
        mid = off <= off.min() + 1e-9
    return float(np.mean(tangent[tread_nodes[touch][mid], 0]))


def steady_rolling_velocity(x: np.ndarray, v_static: np.ndarray, centre: np.ndarray, speed_m_s: float,
                            omega: float, tangent: np.ndarray, rigid_nodes: np.ndarray) -> np.ndarray:
    """Velocity of steady rolling at speed v (+x) and spin w (about +y): v e_x - w T for the
    deformable nodes, the rigid rotation v e_x + w e_y x (x - c) for the rim's nodes."""
    vel = v_static + np.array([speed_m_s, 0.0, 0.0]) - omega * tangent
    r = x[rigid_nodes] - centre
    rigid = np.stack([r[:, 2], np.zeros(len(r)), -r[:, 0]], axis=1)  # e_y x r
    vel[rigid_nodes] = v_static[rigid_nodes] + np.array([speed_m_s, 0.0, 0.0]) + omega * rigid
    return vel


def bottom_sector_angle(theta_rad: np.ndarray) -> float:
    """The sector angle at the contact patch (theta = 0): the mean of the two sectors that meet at
    the sector plane nearest the bottom."""
    th = np.asarray(theta_rad, dtype=float)
    k = int(np.argmin(np.minimum(th, 2.0 * np.pi - th)))
    ahead = np.mod(th[(k + 1) % len(th)] - th[k], 2.0 * np.pi)
    behind = np.mod(th[k] - th[k - 1], 2.0 * np.pi)
    return 0.5 * float(ahead + behind)
