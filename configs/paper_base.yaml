# Paper-fidelity base (configs/paper/*.yaml extend this). Fidelity chosen so that one case
# (flat + transition + 3 revolutions at 30 km/h) runs in under 30 minutes on 2 cores: the
# section is refined over the quick-start (2 tread layers, 8 mm target size) and 90 sectors
# put 3-4 elements in the footprint; no mass scaling (added mass 0). One element layer
# outside the carcass: 2 would make 1.75 mm sidewall layers, under min_layer_mm = 2, and
# the ~1.7x smaller time step would break the 30-minute budget.
extends: materials_default.yaml
tyre:
  size: 235/60R18
  inflation_kpa: 200
  mesh: {circumferential_elements: 90, tread_layers: 2, sidewall_layers: 1, target_size_mm: 8, min_layer_mm: 2.0}
vehicle:
  speed_kmh: 30
  wheel_load_n: 3000
  gravity_m_s2: 9.8
  suspension: {stiffness_n_per_m: 30000, damping_ns_per_m: 1500}
road:
  profile: psd
  surface: rough_runway
  seed: 1
  spacing_mm: 5
  flat_length_m: auto       # v x 0.38 s, the ring-down of the rolling start (road/schema.py)
  transition_length_m: auto
  transition_revolutions: 1          # one revolution after the fade-in starts (2.3 m)
  calc_revolutions: 3
  run_out_m: 0.3
contact: {friction: 1.0}
