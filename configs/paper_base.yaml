# Paper-fidelity base (configs/paper/*.yaml extend this). The section is refined over the
# quick-start (2 tread layers, 8 mm target size), 90 sectors put 3-4 elements in the footprint,
# no mass scaling (added mass 0). min_layer_mm 1.2 keeps the 1.2 mm inner liner as its own
# element layer with its own compound: the convergence study (docs/validation/convergence.md, issue 15) found that the
# earlier min_layer_mm 2, which merged the liner into the rubber outside the carcass, gave a
# tyre-only loss 6.3 % under the mesh with the liner and 8.3 % under the finest (2 sidewall
# layers), outside the 5 % the study asks; with the liner it is 1.8 % under the finest. One
# sidewall layer: the second adds 1.8 % to the loss for 1.5 times the cost. The thin liner
# sets the element time-step estimate (4.28 us) but not the assembled mesh's highest mode
# (5.75 us): time_step_estimate global takes the latter (solver/timestep.py), so the mesh's
# 16 560 hexes cost about 1.5 times the 10 980 of min_layer_mm 2 (at 5.63 us), not 2 times.
# The physical hourglass form: one element layer bends and dissipates as its material does
# (the study's form; the Flanagan-Belytschko stiffness form, kappa 0.25, gave 4 % more loss,
# most of it in the one-layer apex, where its kappa bending is not the material's).
extends: materials_default.yaml
tyre:
  size: 235/60R18
  inflation_kpa: 200
  mesh: {circumferential_elements: 90, tread_layers: 2, sidewall_layers: 1, target_size_mm: 8, min_layer_mm: 1.2}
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
simulation: {time_step_estimate: global, hourglass_form: physical}
