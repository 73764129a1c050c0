# Validation case of the paper (P Figs 4-6): a 25 mm wide, 10 mm high cleat at 30 km/h and
# 200 kPa. Compare the vertical and longitudinal spindle force histories between heights.
extends: quickstart.yaml
name: cleat_10mm
tyre:
  inflation_kpa: 200
  # 8 mm elements over the 200 mm of tread that meets the cleat (48 mm elsewhere): the tread
  # envelopes a 25 mm cleat over a few centimetres, and the peaks of this mesh agree within
  # 10 % with twice its sectors and half its arc element (docs/studies/cleats.md, the cleat peak against the
  # mesh). The arc is placed for the cleat's centre: flat_length_m + half its width.
  mesh: {refine_arc: {centre_travel_m: 0.6125, length_mm: 200, element_mm: 8}}
vehicle: {speed_kmh: 30, rig: fixed_axle}  # the axle at its static loaded height, as the paper ran it
road:
  profile: cleat
  cleat: {width_mm: 25, height_mm: 10, corner_radius_mm: 2}
  flat_length_m: 0.6
  transition_length_m: 0.0
  calc_revolutions: 1
  run_out_m: 0.0
# the one-layer tread's bending from its material (issue 15's assumed-strain form): with it the
# peak no longer depends on where the tread nodes fall (docs/methods/simulate.md, Road contact)
# no mass scaling (quickstart.yaml's target_dt_s floor): the arc's short elements set the step,
# so the added mass would land on the tread that meets the cleat (6.6 % of the tyre's mass there
# moved the Fx peak by 13 %)
simulation: {hourglass_form: physical, target_dt_s: null}
