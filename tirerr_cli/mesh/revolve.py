"""Revolve a cross-section about the axle into hexahedra and cord membranes (PHYSICS §2;
the paper's Fig. 1b).

Axes (CONTRACT mesh.h5): origin at the axle centre, y along the axle, x forward, z up.
Sector k spans the angle theta in [theta_k, theta_k+1] (equal sectors: theta_k = 2 pi k / n;
mesh/sectors.py refines one arc); a section point (r, y) at angle theta is
(x, y, z) = (r sin theta, y, -r cos theta), so theta = 0 is the bottom (the contact patch) and
theta grows towards +x. Node id = k * N_section + p (section node p in sector plane k).

Hexahedra are in VTK_HEXAHEDRON order, nodes 0-3 in plane k and 4-7 in plane k+1, ordered so
the volume is positive. The trilinear hexahedron spanned by a straight-edged quad in two
planes is exactly the revolved solid with chords for arcs: its volume is
sin(dtheta)/dtheta times the revolved (Pappus) volume, an O(1/n^2) deficit (tested).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .section import Section
from .sectors import equal_angles


@dataclass
class Mesh3D:
    nodes_m: np.ndarray  # (N, 3)
    hex: np.ndarray  # (E, 8)
    hex_component: np.ndarray  # (E,)
    names: tuple[str, ...]
    membranes: dict[str, np.ndarray]  # layer -> (M, 4)
    directions: dict[str, np.ndarray] = field(default_factory=dict)  # layer -> (M, 3) unit cords
    bead_nodes: np.ndarray = None
    inner_faces: np.ndarray = None  # (F, 4), right-hand normal into the tyre material
    tread_nodes: np.ndarray = None
    tread_faces: np.ndarray = None  # (F, 4), right-hand normal out of the material (to the road)
    n_sectors: int = 0
    n_section_nodes: int = 0
    theta_rad: np.ndarray = None  # (n_sectors,) angle of each sector plane, increasing in [0, 2 pi)


def sector_points(section: Section, theta_rad: np.ndarray) -> np.ndarray:
    r = section.nodes_mm[:, 0] * 1e-3
    y = section.nodes_mm[:, 1] * 1e-3
    th = np.asarray(theta_rad, dtype=float)
    x = np.sin(th)[:, None] * r[None, :]
    z = -np.cos(th)[:, None] * r[None, :]
    return np.stack([x, np.broadcast_to(y, x.shape), z], axis=2).reshape(-1, 3)


def _ring(ids: np.ndarray, n: int, n2: int) -> tuple[np.ndarray, np.ndarray]:
    """Global ids of section nodes `ids` in sector planes k and k+1 (periodic), (n, ...) each."""
    k = np.arange(n)[:, None]
    return (k * n2 + ids[None, :]), (((k + 1) % n) * n2 + ids[None, :])


def _revolve_edges(edges: np.ndarray, n: int, n2: int) -> np.ndarray:
    """Edge (p, q) -> quad [p_k, q_k, q_k+1, p_k+1] for every sector, sector-major."""
    a0, a1 = _ring(edges[:, 0], n, n2)
    b0, b1 = _ring(edges[:, 1], n, n2)
    return np.stack([a0, b0, b1, a1], axis=2).reshape(-1, 4)


def _face_normals(nodes: np.ndarray, faces: np.ndarray) -> np.ndarray:
    X = nodes[faces]
    return np.cross(X[:, 2] - X[:, 0], X[:, 3] - X[:, 1])  # diagonals: robust for warped quads


def orient_faces(nodes: np.ndarray, faces: np.ndarray, owner_centroid: np.ndarray, into: bool) -> np.ndarray:
    """Reorder faces so the right-hand normal points into (`into`) or out of the owning element."""
    nrm = _face_normals(nodes, faces)
    towards = owner_centroid - nodes[faces].mean(axis=1)
    flip = np.einsum("ij,ij->i", nrm, towards) < 0
    if not into:
        flip = ~flip
    faces = faces.copy()
    faces[flip] = faces[flip][:, ::-1]
    return faces


def cord_directions(nodes: np.ndarray, quads: np.ndarray, angle_deg: float) -> np.ndarray:
    """Unit cord direction of each membrane in its reference tangent plane, at `angle_deg` from
    the circumferential direction e_theta towards the meridional direction e_m. e_m is the
    along-section direction oriented to +y (so a belt cord keeps its direction across the
    crown centre; for the 90 deg carcass the sign is immaterial). Quads as made by
    _revolve_edges: [p_k, q_k, q_k+1, p_k+1]."""
    X = nodes[quads]
    e_th = (X[:, 3] - X[:, 0]) + (X[:, 2] - X[:, 1])
    e_m = (X[:, 1] - X[:, 0]) + (X[:, 2] - X[:, 3])
    e_th /= np.linalg.norm(e_th, axis=1, keepdims=True)
    e_m = e_m - np.einsum("ij,ij->i", e_m, e_th)[:, None] * e_th
    e_m /= np.linalg.norm(e_m, axis=1, keepdims=True)
    e_m *= np.where(e_m[:, 1] < 0, -1.0, 1.0)[:, None]
    a = np.deg2rad(angle_deg)
    d = np.cos(a) * e_th + np.sin(a) * e_m
    return d / np.linalg.norm(d, axis=1, keepdims=True)


def revolve(section: Section, n: int, angles_deg: dict[str, float] | None = None,
            theta_rad: np.ndarray | None = None) -> Mesh3D:
    """The 3D mesh: `n` equal sectors, or the sector planes at `theta_rad` (increasing in
    [0, 2 pi), mesh/sectors.py); cord directions from `angles_deg` (layer -> angle from the
    circumferential direction; layers without an angle get no direction array)."""
    theta = equal_angles(n) if theta_rad is None else np.asarray(theta_rad, dtype=float)
    if len(theta) < 3 or np.any(np.diff(theta) <= 0) or theta[0] < 0 or theta[-1] >= 2.0 * np.pi:
        raise ValueError("sector angles must increase strictly within [0, 2 pi), at least 3 of them")
    n = len(theta)
    n2 = len(section.nodes_mm)
    nodes = sector_points(section, theta)
    q = section.quads
    c0, c1 = _ring(q.ravel(), n, n2)
    c0 = c0.reshape(n, len(q), 4)
    c1 = c1.reshape(n, len(q), 4)
    hexes = np.concatenate([c0, c1], axis=2).reshape(-1, 8)
    # Orientation: CCW quads in (y, r) with theta growing give a negative volume in this
    # order (derivation in the module doc's frame); checked numerically on the first element.
    X = nodes[hexes[0]]
    if np.dot(np.cross(X[1] - X[0], X[3] - X[0]), X[4] - X[0]) < 0:
        hexes = hexes[:, [0, 3, 2, 1, 4, 7, 6, 5]]
    comp = np.tile(section.component, n)
    centroids = None

    def owner_centroids(owner):
        nonlocal centroids
        if centroids is None:
            centroids = nodes[hexes].mean(axis=1)
        k = np.arange(n)[:, None]
        return centroids[(k * len(q) + owner[None, :]).ravel()]

    membranes, directions = {}, {}
    for layer, e in section.cords.items():
        if len(e) == 0:
            continue
        m = _revolve_edges(e, n, n2)
        membranes[layer] = m
        if angles_deg and layer in angles_deg:
            directions[layer] = cord_directions(nodes, m, angles_deg[layer])
    inner = orient_faces(nodes, _revolve_edges(section.inner_edges, n, n2), owner_centroids(section.inner_owner), True)
    tread = orient_faces(nodes, _revolve_edges(section.tread_edges, n, n2), owner_centroids(section.tread_owner), False)
    k = np.arange(n)[:, None] * n2
    return Mesh3D(
        nodes_m=nodes,
        hex=hexes,
        hex_component=comp,
        names=tuple(section.names),
        membranes=membranes,
        directions=directions,
        bead_nodes=(k + section.bead_nodes[None, :]).ravel(),
        inner_faces=inner,
        tread_nodes=(k + section.tread_nodes[None, :]).ravel(),
        tread_faces=tread,
        n_sectors=n,
        n_section_nodes=n2,
        theta_rad=theta,
    )
