"""Tyre size designation W/AR R D -> nominal dimensions (PHYSICS §2).

235/60 R18: section width 235 mm, section height 0.60 x 235 = 141 mm, rim diameter
18 in = 457.2 mm, outer diameter 457.2 + 2 x 141 = 739.2 mm. The measuring rim width,
when not given, follows the ETRTO rule of thumb: about 0.7 x section width, rounded to
the nearest 0.5 in (235 mm -> 6.5 in, 205 mm -> 5.5 in).
"""

from __future__ import annotations

from dataclasses import dataclass

from .schema import SIZE_PATTERN

INCH_MM = 25.4


@dataclass(frozen=True)
class TyreSize:
    designation: str
    section_width_mm: float
    aspect_ratio_pct: float
    rim_code_in: float
    rim_width_in: float

    @property
    def section_height_mm(self) -> float:
        return self.section_width_mm * self.aspect_ratio_pct / 100.0

    @property
    def rim_diameter_mm(self) -> float:
        return self.rim_code_in * INCH_MM

    @property
    def outer_diameter_mm(self) -> float:
        return self.rim_diameter_mm + 2.0 * self.section_height_mm

    @property
    def rim_width_mm(self) -> float:
        return self.rim_width_in * INCH_MM


def measuring_rim_width_in(section_width_mm: float) -> float:
    """ETRTO rule of thumb: ~0.7 x section width, rounded to 0.5 in."""
    return round(0.7 * section_width_mm / INCH_MM * 2.0) / 2.0


def parse_size(designation: str, rim_width_in: float | None = None) -> TyreSize:
    """Parse '235/60R18' (also '235/60 R18', '235/60ZR18'). ValueError if unparsable."""
    m = SIZE_PATTERN.match(designation)
    if not m:
        raise ValueError(
            f"size '{designation}' is not a tyre size designation; expected WWW/AARDD, e.g. 235/60R18"
        )
    w, ar, d = (float(g) for g in m.groups())
    rw = rim_width_in if rim_width_in is not None else measuring_rim_width_in(w)
    return TyreSize(designation.strip(), w, ar, d, rw)
