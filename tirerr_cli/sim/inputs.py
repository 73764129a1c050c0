"""Read the upstream artefacts the simulation needs (materials.h5, mesh.h5, road.h5)."""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import h5py
import numpy as np

from ..artefacts import read_artefact
from ..config import ConfigError


@dataclass
class RubberProps:
    C10_pa: float
    C20_pa: float
    C30_pa: float
    D1_per_pa: float
    density_kg_m3: float
    prony_g: np.ndarray
    prony_tau_s: np.ndarray


@dataclass
class CordProps:
    modulus_pa: float
    area_m2: float
    spacing_m: float
    angle_deg: float
    density_kg_m3: float
    compression_factor: float = 1.0

    @property
    def area_density_kg_m2(self) -> float:
        return self.density_kg_m3 * self.area_m2 / self.spacing_m


@dataclass
class Materials:
    rubbers: dict[str, RubberProps]
    cords: dict[str, CordProps]
    alpha_per_s: float
    beta_s: float


@dataclass
class TyreMesh:
    nodes_m: np.ndarray
    hex: np.ndarray
    hex_component: np.ndarray
    component_names: list[str]
    membranes: dict[str, np.ndarray]
    membrane_directions: dict[str, np.ndarray | None]
    bead_nodes: np.ndarray
    inner_faces: np.ndarray
    tread_nodes: np.ndarray
    outer_diameter_m: float
    mass_kg: float
    attrs: dict = field(default_factory=dict)


@dataclass
class RoadProfile:
    x_m: np.ndarray
    z_m: np.ndarray
    attrs: dict
    # a 3-D road (road.h5 /surface): heights (len(x_m), len(surface_y_m)) on the same x
    surface_y_m: np.ndarray | None = None
    surface_z_m: np.ndarray | None = None


def load_materials(path: Path) -> Materials:
    with read_artefact(path) as f:
        rub = {}
        for name, g in f["rubbers"].items():
            a = g.attrs
            rub[name] = RubberProps(
                float(a["C10_pa"]), float(a["C20_pa"]), float(a["C30_pa"]), float(a["D1_per_pa"]),
                float(a["density_kg_m3"]), np.asarray(g["prony_g"][()], float), np.asarray(g["prony_tau_s"][()], float),
            )
        cords = {}
        for name, g in f.get("reinforcements", {}).items():
            a = g.attrs
            cords[name] = CordProps(
                float(a["cord_modulus_gpa"]) * 1e9, float(a["cord_area_mm2"]) * 1e-6, float(a["spacing_mm"]) * 1e-3,
                float(a["angle_deg"]), float(a["density_kg_m3"]), float(a.get("compression_factor", 1.0)),
            )
        ray = f["rayleigh"].attrs if "rayleigh" in f else f.attrs
        alpha = float(ray.get("alpha_per_s", 0.0))
        beta = float(ray.get("beta_s", 0.0))
    return Materials(rub, cords, alpha, beta)


def load_mesh(path: Path) -> TyreMesh:
    with read_artefact(path) as f:
        names = [n.decode() if isinstance(n, bytes) else str(n) for n in f["hex_component"].attrs["names"]]
        mem, dirs = {}, {}
        for k, d in f["membranes"].items():
            if k.endswith("_direction") or not isinstance(d, h5py.Dataset) or d.ndim != 2 or d.shape[1] != 4:
                continue
            mem[k] = d[()].astype(np.int64)
            dk = f"{k}_direction"
            dirs[k] = f["membranes"][dk][()] if dk in f["membranes"] else None
        return TyreMesh(
            nodes_m=f["nodes_m"][()].astype(float),
            hex=f["hex"][()].astype(np.int64),
            hex_component=f["hex_component"][()].astype(np.int64),
            component_names=names,
            membranes=mem,
            membrane_directions=dirs,
            bead_nodes=f["sets/bead_nodes"][()].astype(np.int64),
            inner_faces=f["sets/inner_faces"][()].astype(np.int64),
            tread_nodes=f["sets/tread_nodes"][()].astype(np.int64),
            outer_diameter_m=float(f.attrs["outer_diameter_m"]),
            mass_kg=float(f.attrs["mass_kg"]),
            # the mesh stage's per-component densities (the bead bundle's steel-filled one) are a
            # dataset; the tyre model reads them with the attributes
            attrs={**dict(f.attrs), **{k: f[k][()] for k in ("component_density_kg_m3", "sector_angles_rad")
                                       if k in f}},
        )


def load_road(path: Path) -> RoadProfile:
    with read_artefact(path) as f:
        x, z = f["profile/x_m"][()], f["profile/z_m"][()]
        ys = zs = None
        if "surface" in f:
            ys, zs = f["surface/y_m"][()], f["surface/z_m"][()]
            xs = f["surface/x_m"][()]
            dy = np.diff(ys)
            if (zs.shape != (len(xs), len(ys)) or not np.array_equal(xs, x) or len(ys) < 2
                    or not np.all(dy > 0) or np.ptp(dy) > 1e-9 * dy.mean()
                    or not np.all(np.isfinite(zs))):
                raise ConfigError(f"{path}: /surface must be a finite grid z_m (len(x_m), len(y_m)) on "
                                  "/profile/x_m and uniform, increasing y_m; rerun gen-road")
        return RoadProfile(x, z, dict(f.attrs), ys, zs)
