# Smoke case for CI and the end-to-end tests: the whole chain on a very coarse tyre and a
# road of one calculation revolution. Not a result to quote.
extends: quickstart.yaml
name: tiny
tyre:
  mesh: {circumferential_elements: 24, target_size_mm: 20}
vehicle: {speed_kmh: 60}
road: {flat_length_m: 0.3, transition_length_m: 0.3, calc_revolutions: 1, run_out_m: 0.1, spacing_mm: 10, band_cycles_per_m: [0.09, 4.5]}
simulation: {target_dt_s: 5.0e-6, inflation_time_s: 0.01, settle_time_s: 0.1, frame_interval_s: 0.02}
