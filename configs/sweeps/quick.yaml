# A small sweep on the quick-start model: two speeds, two surfaces, two seeds.
name: quick
base: ../quickstart.yaml
grid:
  vehicle.speed_kmh: [30, 60]
  road.surface: [smooth_runway, rough_runway]
  road.seed: [1, 2]
workers: 2
