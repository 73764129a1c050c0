"""The simulate report's check table: values against the PHYSICS §6 bands (pure function)."""

from tirerr_cli.sim.report import check_rows


def _static(fp_m, spacing_m=None):
    c = {"vertical_stiffness_n_per_m": 200e3, "static_deflection_m": 0.015, "footprint_length_m": fp_m}
    if spacing_m is not None:
        c["footprint_node_spacing_m"] = spacing_m
    return {r[0]: r for r in check_rows(c, {})}


def test_static_rows_compare_with_the_bands():
    rows = _static(0.12)
    assert rows["1. vertical stiffness (N/mm)"][2] == "in band"
    assert rows["1. static deflection (mm)"][2] == "in band"
    assert rows["1. footprint length (mm), touching nodes"][2] == "in band"
    low = _static(0.05)
    assert low["1. footprint length (mm), touching nodes"][2].startswith("outside")


def test_footprint_bounds_from_the_node_spacing():
    # 102 mm of touching nodes every 26 mm: the patch is 102-154 mm long, which meets the band
    rows = _static(0.102, 0.026)
    assert rows["1. footprint length bounds (mm)"][1].startswith("102 - 154")
    assert rows["1. footprint length bounds (mm)"][2] == "overlaps band"
    # 40 mm every 20 mm: at most 80 mm, below 110 mm whatever the resolution
    assert _static(0.040, 0.020)["1. footprint length bounds (mm)"][2] == "outside band"
    assert "1. footprint length bounds (mm)" not in _static(0.1)
