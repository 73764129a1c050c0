# The paper's validation (P Figs 4-6) on the paper-fidelity mesh (26 mm tread node spacing
# around the circumference, against 48 mm in the quick-start's cleat_20mm.yaml): a 25 mm wide,
# 20 mm high cleat at 30 km/h and 200 kPa.
extends: ../paper_base.yaml
name: cleat_20mm_paper_mesh
vehicle: {speed_kmh: 30, rig: fixed_axle}  # the axle at its static loaded height, as the paper ran it
road:
  profile: cleat
  cleat: {width_mm: 25, height_mm: 20, corner_radius_mm: 2}
  flat_length_m: 0.6
  transition_length_m: 0.0
  calc_revolutions: 1
  run_out_m: 0.0
# the one-layer tread's bending from its material (issue 15's assumed-strain form): with it the
# peak no longer depends on where the tread nodes fall (docs/methods/simulate.md, Road contact)
simulation: {hourglass_form: physical}
