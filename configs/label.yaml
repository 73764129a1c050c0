# The paper tyre at its EU-label test conditions: `tirerr steady configs/label.yaml`.
# ISO 28580 for a C1 tyre: 80 % of the load index's maximum load, 210 kPa (standard load),
# 80 km/h, on a 2.0 m drum; the class of Regulation (EU) 2020/740 (steady/label.py).
# steady.label replaces vehicle.wheel_load_n, tyre.inflation_kpa, vehicle.speed_kmh and
# steady.speeds_kmh (config.py, before validation). The tyre stands on the drum (vehicle.rig:
# drum): the strain-cycle method reads the drum-loaded state; Clark's sqrt(1 + r/R) gives the
# flat-road equivalent beside it.
# 235/60 R18 is sold as a standard-load tyre with load index 103 (875 kg), 107 extra load:
# the paper does not give one, so 103 standard load is this config's choice.
extends: paper_base.yaml
name: label_paper
vehicle: {rig: drum, drum_diameter_m: 2.0}
road: {profile: flat, surface: smooth_runway}
steady:
  label: {load_index: 103, load_version: standard, tyre_class: C1}
