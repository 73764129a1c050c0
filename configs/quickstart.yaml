# Quick-start case: the real model (fitted compounds, cord layers, quarter car, rough road)
# on a coarse mesh and a short road, so `make run` finishes in minutes on 2 cores.
# The paper-fidelity cases are in configs/paper/.
extends: materials_default.yaml
name: quickstart
output_dir: runs

tyre:
  size: 235/60R18
  inflation_kpa: 200
  mesh:
    circumferential_elements: 48     # 7.5° sectors, ~48 mm of tread per element
    tread_layers: 1
    sidewall_layers: 1
    target_size_mm: 12

vehicle:
  speed_kmh: 30
  wheel_load_n: 3000                 # the static road load (P: 3000 N); the chassis mass is derived
  gravity_m_s2: 9.8
  suspension: {stiffness_n_per_m: 30000, damping_ns_per_m: 1500}

road:
  profile: psd
  surface: rough_runway
  seed: 1
  spacing_mm: 5
  flat_length_m: auto               # v x 0.38 s: the rolling start rings down (road/schema.py)
  transition_length_m: auto
  transition_revolutions: 1          # one revolution after the fade-in starts (2.3 m)
  calc_revolutions: 3
  run_out_m: 0.3

contact: {friction: 1.0}

simulation:
  # a floor on the step: mass scaling only if the estimate falls under it (the added mass is
  # reported); the calibrated quick-start mesh estimates 7.3 us, so none is added
  target_dt_s: 4.0e-6
