# Mesh convergence of the tyre's own loss (issue 15): the paper tyre free rolling on a flat
# road at 30 km/h; the sweeps configs/sweeps/convergence_*.yaml vary the element layers
# through the tread and the sidewall, the hourglass form and the sectors around the tyre.
# The measure is crr_tyre_loss (the tyre's losses per metre over Fz, PHYSICS §5.4), beside
# the static stiffness (check table) and the wall time (summary.csv wall_s).
extends: ../paper_base.yaml
name: convergence
vehicle: {speed_kmh: 30}
road: {profile: flat}
