"""Element quality (PHYSICS §2-3): corner Jacobians, aspect ratios, smallest edge.

The smallest edge sets the explicit time step (PHYSICS §3: dt ~ L_e / c_d); with rubber's
dilatational wave speed of order 180 m/s a 1 mm edge costs ~5 us steps, so it is reported
with the estimate `min_edge / 180 m/s`.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

#: rough dilatational wave speed of tyre rubber for the time-step estimate (m/s)
RUBBER_WAVE_SPEED_M_S = 180.0

# VTK_HEXAHEDRON corners in the reference cube, and each corner's neighbours along xi, eta, zeta
_SIGNS = np.array(
    [[-1, -1, -1], [1, -1, -1], [1, 1, -1], [-1, 1, -1], [-1, -1, 1], [1, -1, 1], [1, 1, 1], [-1, 1, 1]], float
)
_NEIGH = np.array([[1, 3, 4], [0, 2, 5], [3, 1, 6], [2, 0, 7], [5, 7, 0], [4, 6, 1], [7, 5, 2], [6, 4, 3]])
_HEX_EDGES = np.array([[0, 1], [1, 2], [2, 3], [3, 0], [4, 5], [5, 6], [6, 7], [7, 4], [0, 4], [1, 5], [2, 6], [3, 7]])


def quad_corner_jacobians(xy: np.ndarray, quads: np.ndarray) -> np.ndarray:
    """(Q, 4) cross products of the two edges at each corner (twice the corner triangle area);
    positive everywhere for a valid counter-clockwise quad."""
    X = xy[quads]
    e1 = np.roll(X, -1, axis=1) - X
    e2 = np.roll(X, 1, axis=1) - X
    return e1[..., 0] * e2[..., 1] - e1[..., 1] * e2[..., 0]


def quad_edges(xy: np.ndarray, quads: np.ndarray) -> np.ndarray:
    X = xy[quads]
    return np.linalg.norm(np.roll(X, -1, axis=1) - X, axis=2)


def quad_areas(xy: np.ndarray, quads: np.ndarray) -> np.ndarray:
    """Signed areas by the shoelace formula (exact for straight-edged quads)."""
    X = xy[quads]
    x, y = X[..., 0], X[..., 1]
    return 0.5 * np.sum(x * np.roll(y, -1, axis=1) - np.roll(x, -1, axis=1) * y, axis=1)


def hex_corner_jacobians(nodes: np.ndarray, hexes: np.ndarray, scaled: bool = False) -> np.ndarray:
    """(E, 8) determinant of the trilinear map's Jacobian at the 8 corners (up to the factor
    1/8): det[dx/dxi, dx/deta, dx/dzeta] from the edges to each corner's neighbours. With
    `scaled`, divided by the three edge lengths (1 for a cube, <= 1 otherwise)."""
    X = nodes[hexes]  # (E, 8, 3)
    out = np.empty(hexes.shape, float)
    for c in range(8):  # 8 corners, vectorised over elements
        e = [(X[:, _NEIGH[c, a]] - X[:, c]) * (-_SIGNS[c, a]) for a in range(3)]
        d = np.einsum("ij,ij->i", np.cross(e[0], e[1]), e[2])
        if scaled:
            d = d / (np.linalg.norm(e[0], axis=1) * np.linalg.norm(e[1], axis=1) * np.linalg.norm(e[2], axis=1))
        out[:, c] = d
    return out


def hex_volumes(nodes: np.ndarray, hexes: np.ndarray) -> np.ndarray:
    """Volumes by 2x2x2 Gauss quadrature of det J (exact for trilinear hexahedra)."""
    X = nodes[hexes]
    g = 1.0 / np.sqrt(3.0)
    vol = np.zeros(len(hexes))
    for gp in _gauss_points(g):
        dN = _dshape(np.array(gp))  # (8, 3)
        J = np.einsum("eai,aj->eij", X, dN)
        vol += np.linalg.det(J)
    return vol


def _gauss_points(g):
    return [(a, b, c) for a in (-g, g) for b in (-g, g) for c in (-g, g)]


def _dshape(xi: np.ndarray) -> np.ndarray:
    """Derivatives of the 8 trilinear shape functions at xi (reference cube [-1, 1]^3)."""
    s = _SIGNS
    f = 1.0 + s * xi  # (8, 3)
    d = np.empty((8, 3))
    d[:, 0] = s[:, 0] * f[:, 1] * f[:, 2] / 8.0
    d[:, 1] = s[:, 1] * f[:, 0] * f[:, 2] / 8.0
    d[:, 2] = s[:, 2] * f[:, 0] * f[:, 1] / 8.0
    return d


def hex_edge_lengths(nodes: np.ndarray, hexes: np.ndarray) -> np.ndarray:
    X = nodes[hexes]
    return np.linalg.norm(X[:, _HEX_EDGES[:, 1]] - X[:, _HEX_EDGES[:, 0]], axis=2)


@dataclass
class Quality:
    min_corner_jacobian: float  # smallest scaled corner Jacobian (1 = cube)
    n_inverted: int
    first_inverted: int  # element index, -1 if none
    max_aspect_ratio: float
    min_edge_m: float
    max_edge_m: float
    dt_estimate_s: float  # min_edge / 180 m/s

    def as_rows(self) -> list[list]:
        return [
            ["smallest scaled corner Jacobian (1 = cube)", self.min_corner_jacobian],
            ["inverted elements", self.n_inverted],
            ["largest aspect ratio (longest / shortest edge)", self.max_aspect_ratio],
            ["smallest edge (mm)", self.min_edge_m * 1e3],
            ["longest edge (mm)", self.max_edge_m * 1e3],
            ["time step estimate min edge / 180 m/s (us)", self.dt_estimate_s * 1e6],
        ]


def hex_quality(nodes_m: np.ndarray, hexes: np.ndarray) -> Quality:
    jac = hex_corner_jacobians(nodes_m, hexes, scaled=True)
    bad = np.flatnonzero(jac.min(axis=1) <= 0)
    L = hex_edge_lengths(nodes_m, hexes)
    lmin = float(L.min())
    return Quality(
        min_corner_jacobian=float(jac.min()),
        n_inverted=len(bad),
        first_inverted=int(bad[0]) if len(bad) else -1,
        max_aspect_ratio=float((L.max(axis=1) / L.min(axis=1)).max()),
        min_edge_m=lmin,
        max_edge_m=float(L.max()),
        dt_estimate_s=lmin / RUBBER_WAVE_SPEED_M_S,
    )
