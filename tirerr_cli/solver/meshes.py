"""Structured hexahedral box meshes for verification and benchmarks (VTK_HEXAHEDRON order)."""

import numpy as np


def box_mesh(nx, ny, nz, lx=1.0, ly=1.0, lz=1.0, origin=(0.0, 0.0, 0.0)):
    """Nodes (N,3) and hexes (E,8) of a box [0,lx]x[0,ly]x[0,lz] + origin.

    Node (i,j,k) has index i + (nx+1) (j + (ny+1) k); elements are numbered x fastest.
    """
    xs = np.linspace(0.0, lx, nx + 1) + origin[0]
    ys = np.linspace(0.0, ly, ny + 1) + origin[1]
    zs = np.linspace(0.0, lz, nz + 1) + origin[2]
    Z, Y, X = np.meshgrid(zs, ys, xs, indexing="ij")
    nodes = np.stack([X.ravel(), Y.ravel(), Z.ravel()], axis=1)

    def nid(i, j, k):
        return i + (nx + 1) * (j + (ny + 1) * k)

    k, j, i = np.meshgrid(np.arange(nz), np.arange(ny), np.arange(nx), indexing="ij")
    i, j, k = i.ravel(), j.ravel(), k.ravel()
    conn = np.stack([nid(i, j, k), nid(i + 1, j, k), nid(i + 1, j + 1, k), nid(i, j + 1, k),
                     nid(i, j, k + 1), nid(i + 1, j, k + 1), nid(i + 1, j + 1, k + 1),
                     nid(i, j + 1, k + 1)], axis=1)
    return nodes, conn.astype(np.int64)


def select(nodes, axis, value, tol=1e-9):
    """Indices of the nodes with coordinate ``axis`` equal to ``value``."""
    return np.flatnonzero(np.abs(nodes[:, axis] - value) < tol)


def boundary_faces(nodes, conn, axis, value, outward=True, tol=1e-9):
    """Quad faces of the hexes lying on the plane coordinate[axis] = value, ordered so the
    right-hand normal points out of the mesh (outward=True) or into it."""
    from .hex8 import FACES
    out = []
    for e in conn:
        for f in FACES:
            q = e[f]
            if np.all(np.abs(nodes[q, axis] - value) < tol):
                out.append(q if outward else q[::-1])
    return np.asarray(out, dtype=np.int64).reshape(-1, 4)
