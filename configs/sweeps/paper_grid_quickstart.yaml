# The paper's grid (P Figs 13, 17, 18: 30/60/90 km/h on the smooth and rough runway, five road
# seeds per point) on the quick-start model: coarse mesh, so the whole ensemble runs in about
# an hour on 2 cores. `make paper` runs the same grid at paper fidelity (configs/paper_base.yaml).
name: paper_grid_quickstart
base: ../quickstart.yaml
grid:                          # seed first: the points run one complete seed after another
  road.seed: [1, 2, 3, 4, 5]
  vehicle.speed_kmh: [30, 60, 90]
  road.surface: [smooth_runway, rough_runway]
workers: 2
