"""A user-supplied cross-section (`tyre.mesh.section_file`), e.g. meshed from a photograph of a
cut tyre as in the paper's Fig. 1a. It goes through the same revolve, checks and mass as the
generated one.

Native format, JSON (``.json``) — lengths in mm, node indices 0-based::

    {
      "nodes": [[r, y], ...],            # r: distance from the axle, y: along the axle (mm)
      "quads": [[n0, n1, n2, n3], ...],  # all counter-clockwise in the (y, r) plane (y right,
                                         #  r up) -- or all clockwise: a consistent order is fixed
      "components": ["tread", ...],      # one per quad: a rubber of materials.rubbers, or "bead"
      "cords": {"carcass": [[n0, n1, n2, ...], ...],   # per layer: chains of element edges
                "belt_1": [[...]], ...},
      "inner_surface": [[n0, n1, ...], ...],  # chains along the air-cavity surface (pressure)
      "tread_surface": [[n0, n1, ...], ...],  # chains along the tread (road contact)
      "bead_nodes": [n, ...]                  # nodes on the rim-contact faces (tied to the rim)
    }

or the same as NumPy ``.npz``: ``nodes`` (N,2), ``quads`` (Q,4), ``component`` (Q,) int with
``component_names`` (C,) str, ``cords_<layer>`` (K,2) edges, ``inner_edges`` (F,2),
``tread_edges`` (T,2), ``bead_nodes`` (B,).

Other formats (``.msh``, ``.vtk``, ``.vtu``, ...) are read with meshio when it is installed
(optional): points (x, y) are (axial y, radial r) in mm; quad cells are tagged by cell sets
named after components, line cells by cell sets named after cord layers and
``inner_surface``, ``tread_surface``, ``rim_contact`` (the bead nodes are its nodes).

Every problem raises ConfigError naming `tyre.mesh.section_file` and, for elements, the index.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from ..config import ConfigError
from .quality import quad_corner_jacobians
from .section import COMPONENTS, Section

KEY = "tyre.mesh.section_file"


def _err(msg: str) -> ConfigError:
    return ConfigError(f"{KEY}: {msg}")


def _chains_to_edges(chains, what: str) -> np.ndarray:
    edges = []
    for c in chains:
        c = list(c)
        if len(c) < 2:
            raise _err(f"{what}: a chain needs at least 2 nodes, got {c}")
        edges += [(c[i], c[i + 1]) for i in range(len(c) - 1)]
    return np.asarray(edges, int).reshape(-1, 2)


def _read_json(path: Path) -> dict:
    try:
        d = json.loads(path.read_text())
    except (OSError, ValueError) as exc:
        raise _err(f"cannot read {path} as JSON ({exc})")
    for k in ("nodes", "quads", "components", "inner_surface", "tread_surface", "bead_nodes"):
        if k not in d:
            raise _err(f"{path.name} lacks the key '{k}'")
    try:
        return dict(
            nodes=np.asarray(d["nodes"], float),
            quads=np.asarray(d["quads"], int),
            component_per_quad=[str(c) for c in d["components"]],
            cords={k: _chains_to_edges(v, f"cords.{k}") for k, v in d.get("cords", {}).items()},
            inner_edges=_chains_to_edges(d["inner_surface"], "inner_surface"),
            tread_edges=_chains_to_edges(d["tread_surface"], "tread_surface"),
            bead_nodes=np.asarray(d["bead_nodes"], int).ravel(),
        )
    except (TypeError, ValueError) as exc:
        raise _err(f"{path.name}: malformed arrays ({exc})")


def _read_npz(path: Path) -> dict:
    try:
        z = np.load(path, allow_pickle=False)
        names = [str(s) for s in z["component_names"]]
        comp = z["component"].astype(int)
        if comp.min() < 0 or comp.max() >= len(names):
            raise _err(f"{path.name}: component index out of range of component_names")
        return dict(
            nodes=z["nodes"].astype(float),
            quads=z["quads"].astype(int),
            component_per_quad=[names[c] for c in comp],
            cords={k[len("cords_"):]: z[k].astype(int).reshape(-1, 2) for k in z.files if k.startswith("cords_")},
            inner_edges=z["inner_edges"].astype(int).reshape(-1, 2),
            tread_edges=z["tread_edges"].astype(int).reshape(-1, 2),
            bead_nodes=z["bead_nodes"].astype(int).ravel(),
        )
    except KeyError as exc:
        raise _err(f"{path.name} lacks the array {exc}")
    except (OSError, ValueError) as exc:
        raise _err(f"cannot read {path} as .npz ({exc})")


def _read_meshio(path: Path) -> dict:
    try:
        import meshio  # optional dependency
    except ImportError:
        raise _err(
            f"reading '{path.suffix}' files needs the optional package meshio (pip install meshio); "
            "or use the native .json/.npz format"
        )
    try:
        m = meshio.read(path)
    except Exception as exc:  # noqa: BLE001 -- meshio raises many types for a bad file
        raise _err(f"meshio cannot read {path} ({exc})")
    pts = np.asarray(m.points, float)
    nodes = np.stack([pts[:, 1], pts[:, 0]], axis=1)  # (x, y) = (axial, radial) -> (r, y)
    blocks = {}
    for i, cb in enumerate(m.cells):
        blocks.setdefault(cb.type, []).append(i)
    if "quad" not in blocks:
        raise _err(f"{path.name} has no quad cells")
    sets = m.cell_sets_dict if hasattr(m, "cell_sets_dict") else {}
    quads = np.asarray(m.cells_dict["quad"], int)
    comp = [None] * len(quads)
    lines = np.asarray(m.cells_dict.get("line", np.zeros((0, 2))), int)
    cords, named = {}, {}
    for name, by_type in sets.items():
        if "quad" in by_type:
            for q in by_type["quad"]:
                comp[q] = name
        if "line" in by_type:
            named[name] = lines[by_type["line"]]
    missing = [i for i, c in enumerate(comp) if c is None]
    if missing:
        raise _err(f"{path.name}: quad {missing[0]} is in no cell set naming its component")
    for k in ("inner_surface", "tread_surface", "rim_contact"):
        if k not in named:
            raise _err(f"{path.name}: no line cell set '{k}'")
    for name, e in named.items():
        if name not in ("inner_surface", "tread_surface", "rim_contact"):
            cords[name] = e
    return dict(
        nodes=nodes,
        quads=quads,
        component_per_quad=comp,
        cords=cords,
        inner_edges=named["inner_surface"],
        tread_edges=named["tread_surface"],
        bead_nodes=np.unique(named["rim_contact"]),
    )


def _edge_owner(quads: np.ndarray, edges: np.ndarray, what: str, boundary: bool) -> np.ndarray:
    """Quad owning each edge; the edge must be an element edge (and a boundary one if asked)."""
    qe = np.stack([quads, np.roll(quads, -1, axis=1)], axis=2).reshape(-1, 2)
    key_q = np.sort(qe, axis=1)
    nmax = int(quads.max()) + 1
    code_q = key_q[:, 0] * nmax + key_q[:, 1]
    order = np.argsort(code_q, kind="stable")
    sorted_codes = code_q[order]
    ke = np.sort(edges, axis=1)
    code_e = ke[:, 0] * nmax + ke[:, 1]
    pos = np.searchsorted(sorted_codes, code_e)
    ok = (pos < len(sorted_codes)) & (sorted_codes[np.minimum(pos, len(sorted_codes) - 1)] == code_e)
    if not ok.all():
        k = int(np.flatnonzero(~ok)[0])
        raise _err(f"{what}: edge {k} {edges[k].tolist()} is not an edge of any quad")
    if boundary:
        counts = np.bincount(np.searchsorted(sorted_codes, sorted_codes), minlength=len(sorted_codes))
        shared = counts[pos] > 1
        if shared.any():
            k = int(np.flatnonzero(shared)[0])
            raise _err(f"{what}: edge {k} {edges[k].tolist()} is inside the section, not on its surface")
    return order[pos] // 4


def read_section(path: str | Path, rim_diameter_mm: float) -> Section:
    """Read and check a user section; returns a Section ready for revolve()."""
    path = Path(path)
    if not path.is_file():
        raise _err(f"file not found: {path}")
    suf = path.suffix.lower()
    d = _read_json(path) if suf == ".json" else _read_npz(path) if suf == ".npz" else _read_meshio(path)
    nodes, quads = d["nodes"], d["quads"]
    if nodes.ndim != 2 or nodes.shape[1] != 2 or len(nodes) < 4:
        raise _err(f"nodes must be a list of [r, y] pairs (mm), got shape {nodes.shape}")
    if not np.isfinite(nodes).all():
        raise _err("nodes contain non-finite coordinates")
    if (nodes[:, 0] <= 0).any():
        k = int(np.flatnonzero(nodes[:, 0] <= 0)[0])
        raise _err(f"node {k} has r = {nodes[k, 0]} mm: r is the distance from the axle and must be > 0")
    if quads.ndim != 2 or quads.shape[1] != 4 or len(quads) == 0:
        raise _err(f"quads must be a list of 4 node indices each, got shape {quads.shape}")
    if quads.min() < 0 or quads.max() >= len(nodes):
        k = int(np.flatnonzero((quads < 0).any(1) | (quads >= len(nodes)).any(1))[0])
        raise _err(f"element {k} refers to a node outside 0..{len(nodes) - 1}")
    if len(d["component_per_quad"]) != len(quads):
        raise _err(f"components has {len(d['component_per_quad'])} entries for {len(quads)} quads")
    unused = np.setdiff1d(np.arange(len(nodes)), quads)
    if len(unused):
        raise _err(f"node {int(unused[0])} belongs to no quad (it would carry no mass); remove it")
    yr = nodes[:, ::-1]  # (y, r): counter-clockwise is positive
    jac = quad_corner_jacobians(yr, quads)
    pos = (jac > 0).all(axis=1)
    if not pos.any() and (jac < 0).all():
        quads = quads[:, ::-1]  # all clockwise: a consistent order, reverse it
        jac = quad_corner_jacobians(yr, quads)
        pos = (jac > 0).all(axis=1)
    if not pos.all():
        k = int(np.flatnonzero(~pos)[0])
        c = int(np.argmin(jac[k]))
        raise _err(
            f"element {k} is inverted or self-intersecting (corner Jacobian {jac[k, c]:.3g} mm^2 <= 0 at its "
            f"node {int(quads[k, c])}); all quads must run counter-clockwise in the (y, r) plane "
            f"({int((~pos).sum())} bad element(s))"
        )
    names = list(COMPONENTS) + sorted(set(d["component_per_quad"]) - set(COMPONENTS))
    comp = np.array([names.index(c) for c in d["component_per_quad"]], int)
    for what, e in [("inner_surface", d["inner_edges"]), ("tread_surface", d["tread_edges"])] + [
        (f"cords.{k}", v) for k, v in d["cords"].items()
    ]:
        if len(e) == 0:
            raise _err(f"{what} is empty")
        if e.min() < 0 or e.max() >= len(nodes):
            raise _err(f"{what} refers to a node outside 0..{len(nodes) - 1}")
    if len(d["bead_nodes"]) == 0:
        raise _err("bead_nodes is empty: the rim needs nodes to hold")
    if d["bead_nodes"].min() < 0 or d["bead_nodes"].max() >= len(nodes):
        raise _err(f"bead_nodes refers to a node outside 0..{len(nodes) - 1}")
    inner_owner = _edge_owner(quads, d["inner_edges"], "inner_surface", True)
    tread_owner = _edge_owner(quads, d["tread_edges"], "tread_surface", True)
    for k, v in d["cords"].items():
        _edge_owner(quads, v, f"cords.{k}", False)
    info = dict(
        outer_diameter_mm=2.0 * float(nodes[:, 0].max()),
        section_width_mm=float(nodes[:, 1].max() - nodes[:, 1].min()),
        source=str(path),
    )
    return Section(
        nodes_mm=nodes,
        quads=quads,
        component=comp,
        names=tuple(names),
        cords=d["cords"],
        inner_edges=d["inner_edges"],
        inner_owner=inner_owner,
        tread_edges=d["tread_edges"],
        tread_owner=tread_owner,
        bead_nodes=np.unique(d["bead_nodes"]),
        tread_nodes=np.unique(d["tread_edges"]),
        rim_diameter_mm=rim_diameter_mm,
        info=info,
    )


def write_json(section: Section, path: str | Path) -> Path:
    """Write a Section in the native JSON format (edges as 2-node chains)."""
    d = {
        "nodes": section.nodes_mm.round(6).tolist(),
        "quads": section.quads.tolist(),
        "components": [section.names[c] for c in section.component],
        "cords": {k: v.tolist() for k, v in section.cords.items()},
        "inner_surface": section.inner_edges.tolist(),
        "tread_surface": section.tread_edges.tolist(),
        "bead_nodes": section.bead_nodes.tolist(),
    }
    Path(path).write_text(json.dumps(d))
    return Path(path)
