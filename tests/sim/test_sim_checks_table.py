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


def test_load_and_stationarity_rows():
    c = {"static_road_load_n": 2994.9, "wheel_load_n": 3000.0, "chassis_mass_kg": 280.4,
         "unsprung_mass_kg": 25.7}
    st = {"fx_mean_per_revolution_n": [11.7, 11.7, 11.7], "fx_std_per_revolution_n": [6.0, 6.0, 5.9],
          "fx_mean_drift": -0.0004, "fx_std_drift": -0.015}
    rows = {r[0]: r for r in check_rows(c, {}, {"stationarity": st, "profile": "flat"})}
    assert rows["0. static road load (N), end of the load step"][2] == "within 1 %"
    assert rows["4. stationarity: drift of the per-revolution Fx standard deviation"][2] == "<= 5 %"
    off = {r[0]: r for r in check_rows({**c, "static_road_load_n": 3250.0}, {},
                                       {"stationarity": {**st, "fx_std_drift": 0.2}, "profile": "flat"})}
    assert off["0. static road load (N), end of the load step"][2].startswith("off by +8.3")
    assert off["4. stationarity: drift of the per-revolution Fx standard deviation"][2] == "> 5 % (not stationary)"
    rough = {r[0]: r for r in check_rows(c, {}, {"stationarity": {**st, "fx_mean_drift": 1.9}, "profile": "psd"})}
    assert "judge by the ensemble" in rough["4. stationarity: drift of the per-revolution Fx mean"][2]


def test_artificial_energy_check_does_not_apply_to_the_physical_hourglass_form():
    """With the physical form the hourglass energy is the elements' bending energy: AE/IE is no
    error measure there, and the row says so instead of failing."""
    c = {"energy_drift_fraction": 0.001, "artificial_to_internal": 0.4}
    fb = {r[0]: r for r in check_rows(c, {"hourglass_form": "stiffness"})}
    ph = {r[0]: r for r in check_rows(c, {"hourglass_form": "physical"})}
    key = "3. artificial / internal energy"
    assert fb[key][2] == "> 5 %"
    assert ph[key][2].startswith("does not apply")
