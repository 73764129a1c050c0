# Mesh convergence of the tyre's own loss (issue 15): the paper tyre free rolling on a flat
# road at 30 km/h with the physical hourglass form (one element layer bends and dissipates as
# its material does); configs/sweeps/convergence.yaml varies the element layers through the
# tread and the sidewall, the sectors around the tyre, the hourglass form and the rubbers'
# bulk/shear ratio. The measure is
# crr_tyre_loss (the tyre's losses per metre over Fz, PHYSICS §5.4), beside the static
# stiffness (check table) and the wall time (summary.csv wall_s).
#
# Window: the flat start (v x 0.38 s, 3.2 m), a quarter revolution, then one revolution
# measured. On the quick-start tyre at 30 km/h (runs/paper_grid_quickstart, smooth seed 1) the
# loss per metre over successive quarter revolutions settles to within 0.5 % of its value
# 10 m on after 3.5 m of rolling, so the window starts on the steady state and one whole
# revolution averages the element passing.
#
# The study ran on the paper mesh of before its change (min_layer_mm 2: the inner liner merged
# into the rubber outside the carcass; the element time-step rule): pinned here, so that its
# variants stay the rows of docs/validation/convergence.md's table; min_layer_1p2 is today's paper mesh.
extends: ../paper_base.yaml
name: convergence
tyre: {mesh: {min_layer_mm: 2.0}}
vehicle: {speed_kmh: 30}
road: {profile: flat, transition_revolutions: 0.25, calc_revolutions: 1}
simulation: {hourglass_form: physical, time_step_estimate: min}
