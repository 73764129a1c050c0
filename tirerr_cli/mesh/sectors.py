"""Sector-plane angles of the revolved mesh: equal sectors, or equal sectors with one arc of
the circumference refined (issue 18: a tread fine enough where it meets a cleat).

A cleat 25 mm wide is enveloped by the tread over a few centimetres; resolving that needs
circumferential elements of a few millimetres, and refining the whole circumference that far
costs the run twenty times over (the cords' time step falls with the element's length, and the
element count grows). Explicit tyre models refine the arc that meets the obstacle instead: the
tread is material, so the arc that lies in the footprint when the axle reaches travel s is the
one at reference angle s / R_e ahead of the bottom (mesh/revolve.py: theta grows towards +x and
the wheel turns towards -theta as it rolls towards +x), with R_e the free-rolling radius.

The arc holds equal elements of `element_mm` (at the outer radius); on each side the element
length grows by at most `growth` per element up to the base length, so no element is more than
`growth` times its neighbour; the rest of the circumference is equal sectors of about the base
length 2 pi / n.
"""

from __future__ import annotations

import math

import numpy as np


def equal_angles(n: int) -> np.ndarray:
    return 2.0 * np.pi * np.arange(n) / n


def refined_angles(n_base: int, centre_rad: float, arc_rad: float, element_rad: float,
                   growth: float = 1.3) -> np.ndarray:
    """Increasing sector-plane angles in [0, 2 pi): equal elements of `element_rad` over the arc
    of `arc_rad` centred at `centre_rad`, graded by at most `growth` per element to the base
    length 2 pi / n_base, equal sectors of about that length elsewhere."""
    base = 2.0 * np.pi / n_base
    if not (0.0 < element_rad < base):
        raise ValueError(f"the refined element ({element_rad:.4g} rad) must be shorter than the base sector ({base:.4g} rad)")
    if not growth > 1.0:
        raise ValueError(f"growth {growth} must exceed 1")
    n_fine = max(1, math.ceil(arc_rad / element_rad - 1e-9))
    fine = np.full(n_fine, element_rad)
    grade = []
    h = element_rad * growth
    while h < base:  # the last graded element is within `growth` of the base length
        grade.append(h)
        h *= growth
    grade = np.array(grade)
    used = fine.sum() + 2.0 * grade.sum()
    if used >= 2.0 * np.pi - base:
        raise ValueError(f"the refined arc and its grading ({used:.3f} rad) leave no room for the base sectors")
    m = max(1, round((2.0 * np.pi - used) / base))
    rest = np.full(m, (2.0 * np.pi - used) / m)
    # lengths of consecutive elements, from the start of the fine arc round the circle
    lengths = np.concatenate([fine, grade, rest, grade[::-1]])
    start = centre_rad - 0.5 * fine.sum()
    theta = start + np.concatenate([[0.0], np.cumsum(lengths)[:-1]])
    return np.sort(np.mod(theta, 2.0 * np.pi))
