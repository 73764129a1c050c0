"""Report section of build-mesh (PHYSICS §2): the cross-section coloured by component with the
cord layers drawn (as the paper's Fig. 1a), a cut-away 3D view (as Fig. 1b), and tables of
dimensions, components (elements, volume, mass), cord layers and mesh quality."""

from __future__ import annotations

from pathlib import Path

import h5py
import numpy as np

COLOURS = {"tread": "#555555", "sidewall": "#4c9a2a", "apex": "#f28e2b", "inner_liner": "#4e79a7", "bead": "#111111"}
CORD_COLOURS = {"carcass": "#d62728", "belt_1": "#9467bd", "belt_2": "#e377c2", "cap_ply": "#17becf"}
_FACES = np.array([[0, 3, 2, 1], [4, 5, 6, 7], [0, 1, 5, 4], [1, 2, 6, 5], [2, 3, 7, 6], [3, 0, 4, 7]])


def _colour(name, k):
    import matplotlib.pyplot as plt

    return COLOURS.get(name, plt.get_cmap("tab10")(k % 10))


def section_figure(f: h5py.File):
    import matplotlib.pyplot as plt
    from matplotlib.collections import LineCollection, PolyCollection
    from matplotlib.patches import Patch

    nodes = f["section/nodes_mm"][()]
    quads = f["section/quads"][()]
    comp = f["section/component"][()]
    names = [str(n) for n in f["section/component"].attrs["names"]]
    yr = nodes[:, ::-1]
    fig, ax = plt.subplots(figsize=(10, 6))
    ax.add_collection(PolyCollection(yr[quads], facecolors=[_colour(names[c], c) for c in comp],
                                     edgecolors="white", linewidths=0.4))
    handles = [Patch(color=_colour(n, k), label=n) for k, n in enumerate(names) if (comp == k).any()]
    for layer in f["section/cords"]:
        e = f[f"section/cords/{layer}"][()]
        col = CORD_COLOURS.get(layer, "red")
        ax.add_collection(LineCollection(yr[e], colors=col, linewidths=1.8))
        handles.append(plt.Line2D([], [], color=col, lw=1.8, label=f"{layer} (cord)"))
    b = f["section/bead_nodes"][()]
    t = f["section/tread_nodes"][()]
    ax.plot(yr[b, 0], yr[b, 1], "o", ms=3, mfc="none", mec="k")
    ax.plot(yr[t, 0], yr[t, 1], ".", ms=3, color="#d62728")
    handles += [plt.Line2D([], [], ls="", marker="o", mfc="none", mec="k", label="bead (rim) nodes"),
                plt.Line2D([], [], ls="", marker=".", color="#d62728", label="tread nodes")]
    rr = f.attrs["rim_diameter_m"] * 500
    ax.axhline(rr, color="0.6", lw=0.8, ls="--")
    ax.set_aspect("equal")
    ax.autoscale()
    ax.set_xlabel("y (mm, along the axle)")
    ax.set_ylabel("r (mm, from the axle)")
    ax.legend(handles=handles, loc="center", fontsize=8, ncol=2, frameon=False)
    ax.set_title(f"{f.attrs['size']}: {len(quads)} quadrilaterals (dashed: rim diameter)")
    return fig


def boundary_faces(hexes: np.ndarray, keep: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Faces of the kept hexahedra that belong to one kept hexahedron only, and their owners."""
    h = hexes[keep]
    faces = h[:, _FACES].reshape(-1, 4)
    owner = np.repeat(np.flatnonzero(keep), 6)
    key = np.sort(faces, axis=1)
    _, inv, cnt = np.unique(key, axis=0, return_inverse=True, return_counts=True)
    once = cnt[inv.ravel()] == 1
    return faces[once], owner[once]


def view3d_figure(f: h5py.File, fraction: float = 0.75):
    import matplotlib.pyplot as plt
    from mpl_toolkits.mplot3d.art3d import Poly3DCollection

    nodes = f["nodes_m"][()] * 1e3
    hexes = f["hex"][()]
    comp = f["hex_component"][()]
    names = [str(n) for n in f["hex_component"].attrs["names"]]
    n = int(f.attrs["circumferential_elements"])
    per = len(hexes) // n
    sector = np.arange(len(hexes)) // per
    # cut away a quarter of the circumference (by angle: a refined arc has unequal sectors)
    th = f["sector_angles_rad"][()] if "sector_angles_rad" in f else 2 * np.pi * np.arange(n) / n
    keep = th[sector] < max(th[1], fraction * 2 * np.pi)
    faces, owner = boundary_faces(hexes, keep)
    # back-face culling: matplotlib sorts polygons by depth only, so hidden faces would show
    # through; keep faces whose outward normal (away from the owning hexahedron) faces the camera
    elev, azim = np.deg2rad(20.0), np.deg2rad(-60.0)
    cam = np.array([np.cos(elev) * np.cos(azim), np.cos(elev) * np.sin(azim), np.sin(elev)])
    X = nodes[faces]
    nrm = np.cross(X[:, 2] - X[:, 0], X[:, 3] - X[:, 1])
    out = X.mean(axis=1) - nodes[hexes[owner]].mean(axis=1)
    nrm *= np.sign(np.einsum("ij,ij->i", nrm, out))[:, None]
    vis = nrm @ cam > 0
    faces, owner = faces[vis], owner[vis]
    fig = plt.figure(figsize=(8, 7))
    ax = fig.add_subplot(projection="3d")
    pc = Poly3DCollection(nodes[faces], facecolors=[_colour(names[c], c) for c in comp[owner]],
                          edgecolors=(1, 1, 1, 0.25), linewidths=0.15)
    ax.add_collection3d(pc)
    lim = np.abs(nodes).max()
    ax.set_xlim(-lim, lim)
    ax.set_ylim(-lim, lim)
    ax.set_zlim(-lim, lim)
    ax.set_box_aspect((1, 1, 1))
    ax.view_init(elev=20, azim=-60)
    ax.set_xlabel("x (mm)")
    ax.set_ylabel("y (mm, axle)")
    ax.set_zlabel("z (mm)")
    ax.set_title(f"{len(hexes)} hexahedra, {n} sectors ({int(round(fraction * 100))} % shown)")
    return fig


def section(cfg, run_dir: Path, fig_dir: Path):
    from ..report.html import Section, save_figure, table

    path = Path(run_dir) / "mesh.h5"
    if not path.is_file():
        return None
    with h5py.File(path, "r") as f:
        a = f.attrs
        names = [str(n) for n in f["hex_component"].attrs["names"]]
        comp = f["hex_component"][()]
        from .quality import hex_volumes

        vol = hex_volumes(f["nodes_m"][()], f["hex"][()])
        rho = f["component_density_kg_m3"][()]
        rows = []
        for k, nme in enumerate(names):
            sel = comp == k
            if sel.any():
                rows.append([nme, int(sel.sum()), float(vol[sel].sum() * 1e3), float(rho[k]), float(a[f"mass_{nme}_kg"])])
        lrows = []
        for layer in f["membranes"]:
            if layer.endswith("_direction"):
                continue
            d = f[f"membranes/{layer}"]
            lrows.append([layer, d.shape[0], float(d.attrs["angle_deg"]), float(d.attrs["areal_density_kg_m2"]),
                          float(a[f"mass_{layer}_kg"])])
        sec_attrs = dict(f["section"].attrs)
        dims = [
            ["outer diameter (mm)", float(a["outer_diameter_m"] * 1e3), sec_attrs.get("nominal_outer_diameter_mm", "")],
            ["section width (mm)", float(a["section_width_m"] * 1e3), sec_attrs.get("nominal_section_width_mm", "")],
            ["rim diameter (mm)", float(a["rim_diameter_m"] * 1e3), ""],
        ]
        if "rim_width_m" in a:
            dims.append(["measuring rim width (in)", float(a["rim_width_m"] / 0.0254), ""])
        qrows = [
            ["hexahedra", len(comp)], ["sectors", int(a["circumferential_elements"])
                                        if not a.get("refined_arc", False) else
                                        f"{int(a['circumferential_elements'])} ({int(a['base_circumferential_elements'])} "
                                        f"base, an arc of {a['refine_arc_length_m'] * 1e3:g} mm in "
                                        f"{a['refine_arc_element_m'] * 1e3:g} mm elements)"],
            ["section quadrilaterals", int(f["section/quads"].shape[0])],
            ["smallest scaled corner Jacobian (1 = cube)", float(a["min_scaled_jacobian"])],
            ["largest aspect ratio", float(a["max_aspect_ratio"])],
            ["smallest edge (mm)", float(a["min_edge_m"] * 1e3)],
            ["time step estimate, smallest edge / 180 m/s (us)", float(a["dt_estimate_s"] * 1e6)],
        ]
        for k in ("inner_liner_merged", "package_layers", "contour_elements_per_half"):
            if k in sec_attrs:
                qrows.append([k.replace("_", " "), str(sec_attrs[k])])
        figs = [
            (save_figure(section_figure(f), Path(fig_dir) / "mesh_section.png"),
             "Cross-section coloured by component, cord layers drawn (cf. the paper's Fig. 1a)."),
            (save_figure(view3d_figure(f), Path(fig_dir) / "mesh_3d.png"),
             "Revolved mesh, a quarter cut away (cf. the paper's Fig. 1b)."),
        ]
        total = float(a["mass_kg"])
    body = (
        "<p>Dimensions (mesh vs designation):</p>" + table(["", "mesh", "nominal"], dims)
        + f"<p>Components (total mass <b>{total:.2f} kg</b>, rubber plus cords; a 235/60 R18 weighs about 10-13 kg, "
        "PHYSICS §6; this section has a slick tread without grooves):</p>"
        + table(["component", "elements", "volume (L)", "density (kg/m³)", "mass (kg)"], rows)
        + table(["cord layer", "membranes", "angle (deg)", "areal density (kg/m²)", "mass (kg)"], lrows)
        + "<p>Mesh quality:</p>" + table(["", "value"], qrows)
    )
    return Section(title="Tyre mesh", html=body, figures=figs)
