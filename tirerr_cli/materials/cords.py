"""Cord (rebar) layers: the config's cord data and the SI quantities the solver uses (PHYSICS §1.4).

A layer is unidirectional cords of modulus E_c and cross-section A_c at spacing s, at an angle
to the circumferential direction. Smeared over the layer's width it is a membrane with
    stiffness per width   EA/s = E_c A_c / s            [N/m]
    cord mass per area    ρ_A  = ρ_c A_c / s            [kg/m²]
    wave speed            c    = √((EA/s)/ρ_A) = √(E_c/ρ_c)   (the membrane's time-step speed)
    cord volume per area  t_eq = A_c / s                [m] (equivalent sheet thickness)
"""

from __future__ import annotations

import math

from .schema import CordCfg


def derived(c: CordCfg) -> dict[str, float]:
    E = c.cord_modulus_gpa * 1e9
    A = c.cord_area_mm2 * 1e-6
    s = c.spacing_mm * 1e-3
    return {
        "cord_modulus_pa": E,
        "cord_area_m2": A,
        "spacing_m": s,
        "angle_rad": math.radians(c.angle_deg),
        "EA_per_s_n_per_m": E * A / s,
        "area_density_kg_m2": c.density_kg_m3 * A / s,
        "equivalent_thickness_m": A / s,
        "wave_speed_m_s": math.sqrt(E / c.density_kg_m3),
    }
