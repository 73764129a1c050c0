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
length grows by at most `growth` per element up to the base length; the rest of the
circumference is equal sectors of about the base length 2 pi / n, in two runs that meet at the
bottom where they cover it (the standing tyre's footprint centred on a plane, as on equal
sectors). No element is more than `growth` times its neighbour, up to the rounding of the base
runs to whole sectors (a factor 1 + 1/(2m) for a run of m, at most 4/3).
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
    length 2 pi / n_base, equal sectors of about that length elsewhere. Where the base sectors
    cover the bottom (theta = 0) one plane lies on it, as on equal sectors, so the standing
    tyre's footprint is centred on a plane whatever the arc's place."""
    base = 2.0 * np.pi / n_base
    if not (0.0 < element_rad < base):
        raise ValueError(f"the refined element ({element_rad:.4g} rad) must be shorter than the base sector ({base:.4g} rad)")
    if not growth >= 1.01:
        raise ValueError(f"growth {growth} must be at least 1.01")
    n_fine = max(1, math.ceil(arc_rad / element_rad - 1e-9))
    fine = np.full(n_fine, element_rad)
    grade = []
    h = element_rad * growth
    while h < base:  # the last graded element is within `growth` of the base length
        grade.append(h)
        h *= growth
    grade = np.array(grade)
    used = fine.sum() + 2.0 * grade.sum()
    if used >= 2.0 * np.pi - 2.0 * base:
        raise ValueError(f"the refined arc and its grading ({used:.3f} rad) leave no room for the base sectors")
    start = centre_rad - 0.5 * fine.sum()
    # the base sectors run from the end of the grading (rest_0) round to the start of the next
    rest_len = 2.0 * np.pi - used
    rest_0 = start + fine.sum() + grade.sum()
    to_bottom = float(np.mod(-rest_0, 2.0 * np.pi))  # from rest_0 forward to theta = 0 (mod 2 pi)
    if 0.75 * base <= to_bottom <= rest_len - 0.75 * base:
        # two runs of equal sectors that meet at the bottom
        m1 = max(1, round(to_bottom / base))
        m2 = max(1, round((rest_len - to_bottom) / base))
        rest = np.concatenate([np.full(m1, to_bottom / m1), np.full(m2, (rest_len - to_bottom) / m2)])
    else:
        m = max(1, round(rest_len / base))
        rest = np.full(m, rest_len / m)
    # lengths of consecutive elements, from the start of the fine arc round the circle
    lengths = np.concatenate([fine, grade, rest, grade[::-1]])
    theta = np.mod(start + np.concatenate([[0.0], np.cumsum(lengths)[:-1]]), 2.0 * np.pi)
    # the plane on the bottom comes out a rounding off 0, and mod takes one just below it to 2 pi
    # itself: put it on 0 exactly
    theta[(theta < 1e-12) | (theta > 2.0 * np.pi - 1e-12)] = 0.0
    return np.sort(theta)
