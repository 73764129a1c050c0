"""Mass of the tyre model by component and cord layer (PHYSICS §2, §6: a 235/60 R18 weighs
about 10-13 kg).

Rubber regions: volume x density of their rubber. Cord layers (membranes): areal density
rho_cord x A_cord / spacing per unit membrane area (cord count per unit width is 1/spacing
whatever the angle); the rubber the cords displace is not subtracted (a few % of the cord mass
for textile, ~15 % for steel belts; under 2 % of the tyre).

Bead bundle: meshed as the solid region `bead`, steel wires packed in rubber. The `bead`
reinforcement's wire area A and pitch s give a steel fraction A / s^2 (wires on a square grid)
of the nominal bundle (bead_width x bead_height); the meshed region can be larger than the
bundle on a coarse mesh (it then also holds the toe and rim-strip rubber), so its density is
the mass-weighted mix: steel of the nominal bundle plus apex rubber for the rest.
"""

from __future__ import annotations

import numpy as np


def steel_fraction(cord_area_mm2: float, spacing_mm: float) -> float:
    """Steel volume fraction of a bundle of wires of area A on a square grid of pitch s."""
    return float(min(cord_area_mm2 / spacing_mm**2, 0.9))


def bead_density(phi: float, rho_steel: float, rho_rubber: float, bundle_fraction: float = 1.0) -> float:
    """Density of the meshed bead region: a fraction `bundle_fraction` of it is the nominal
    bundle (steel fraction `phi`), the rest rubber."""
    f = float(np.clip(bundle_fraction, 0.0, 1.0))
    return f * (phi * rho_steel + (1.0 - phi) * rho_rubber) + (1.0 - f) * rho_rubber


def quad_areas_3d(nodes: np.ndarray, quads: np.ndarray) -> np.ndarray:
    """Area of (nearly planar) quads: half the cross product of the diagonals."""
    X = nodes[quads]
    return 0.5 * np.linalg.norm(np.cross(X[:, 2] - X[:, 0], X[:, 3] - X[:, 1]), axis=1)


def component_table(volumes_m3: np.ndarray, component: np.ndarray, names, density_kg_m3: dict) -> dict:
    """name -> {elements, volume_m3, density_kg_m3, mass_kg} for every component name."""
    out = {}
    for k, name in enumerate(names):
        sel = component == k
        v = float(volumes_m3[sel].sum())
        rho = float(density_kg_m3.get(name, np.nan))
        out[name] = dict(elements=int(sel.sum()), volume_m3=v, density_kg_m3=rho, mass_kg=v * rho if sel.any() else 0.0)
    return out


def membrane_table(nodes: np.ndarray, membranes: dict, areal_density_kg_m2: dict) -> dict:
    out = {}
    for layer, quads in membranes.items():
        a = float(quad_areas_3d(nodes, quads).sum())
        rho_a = float(areal_density_kg_m2.get(layer, 0.0))
        out[layer] = dict(elements=len(quads), area_m2=a, areal_density_kg_m2=rho_a, mass_kg=a * rho_a)
    return out
