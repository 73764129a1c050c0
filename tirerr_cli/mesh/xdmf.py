"""mesh.xdmf: an XDMF 3 file pointing into mesh.h5 so ParaView opens the mesh (CONTRACT:
build-mesh -> RUN/mesh.h5 + RUN/mesh.xdmf).

Two grids: `tyre` (hexahedra; cell data `component`) and `cords` (all membrane quads;
cell data `layer` and `cord_direction`). XDMF's Hexahedron node order is VTK's. The data
items are `Format="HDF"` references `mesh.h5:/path`, relative to the xdmf file.
"""

from __future__ import annotations

from pathlib import Path
from xml.sax.saxutils import escape

import h5py

from ..artefacts import write_text


def _item(h5name: str, path: str, shape, dtype) -> str:
    kind = "Float" if dtype.kind == "f" else "Int"
    dims = " ".join(str(s) for s in shape)
    return (
        f'<DataItem Dimensions="{dims}" NumberType="{kind}" Precision="{dtype.itemsize}" Format="HDF">'
        f"{escape(h5name)}:{escape(path)}</DataItem>"
    )


def xdmf_text(h5_path: str | Path, h5_name: str | None = None) -> str:
    """The XDMF document for an existing mesh.h5 (shapes read from the file)."""
    h5_path = Path(h5_path)
    name = h5_name or h5_path.name
    with h5py.File(h5_path, "r") as f:
        def it(p):
            return _item(name, p, f[p].shape, f[p].dtype)

        nodes = f["nodes_m"]
        geo = f'<Geometry GeometryType="XYZ">{it("/nodes_m")}</Geometry>'
        parts = [
            '<?xml version="1.0" ?>',
            '<Xdmf Version="3.0" xmlns:xi="http://www.w3.org/2001/XInclude"><Domain>',
            f'<Grid Name="tyre" GridType="Uniform">'
            f'<Topology TopologyType="Hexahedron" NumberOfElements="{f["hex"].shape[0]}">{it("/hex")}</Topology>'
            f"{geo}"
            f'<Attribute Name="component" AttributeType="Scalar" Center="Cell">{it("/hex_component")}</Attribute>'
            "</Grid>",
        ]
        if "xdmf/membrane_quads" in f and f["xdmf/membrane_quads"].shape[0] > 0:
            m = f["xdmf/membrane_quads"]
            parts.append(
                f'<Grid Name="cords" GridType="Uniform">'
                f'<Topology TopologyType="Quadrilateral" NumberOfElements="{m.shape[0]}">{it("/xdmf/membrane_quads")}</Topology>'
                f"{geo}"
                f'<Attribute Name="layer" AttributeType="Scalar" Center="Cell">{it("/xdmf/membrane_layer")}</Attribute>'
                f'<Attribute Name="cord_direction" AttributeType="Vector" Center="Cell">{it("/xdmf/membrane_direction")}</Attribute>'
                "</Grid>"
            )
        del nodes
        parts.append("</Domain></Xdmf>")
    return "\n".join(parts) + "\n"


def write_xdmf(xdmf_path: str | Path, h5_path: str | Path) -> Path:
    return write_text(xdmf_path, xdmf_text(h5_path, Path(h5_path).name))
