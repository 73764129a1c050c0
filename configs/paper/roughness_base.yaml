# The roughness study's tyre (configs/sweeps/roughness.yaml): the paper tyre and mesh, 3000 N,
# 200 kPa, on ISO 8608 roads. The only addition is the tyre's tangent vertical stiffness for
# postprocess's linear quarter car (post/quarter_car.py; the FE model does not read it):
# 195.5 N/mm as `make characterize` measured it on this mesh (2026-12-18, code 138caf1, README
# "The paper tyre"; the construction was calibrated to the static stiffness band).
extends: ../paper_base.yaml
name: roughness
vehicle:
  speed_kmh: 60
  tyre_stiffness_n_per_m: 195500
road:
  surface: iso8608_C
