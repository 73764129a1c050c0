# The paper's study (P Figs 13, 17, 18): speeds 30/60/90 km/h on the smooth and rough runway.
name: paper
base: ../paper_base.yaml
grid:
  vehicle.speed_kmh: [30, 60, 90]
  road.surface: [smooth_runway, rough_runway]
  road.seed: [1]
workers: 1
