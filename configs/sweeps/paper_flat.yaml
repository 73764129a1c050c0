# The start and stationarity check (PHYSICS §5.3) on the paper mesh: a flat road at the paper's
# three speeds. Each run's results.json has `stationarity` (per-revolution Fx mean and standard
# deviation and their drift over the calculation revolutions) and crr_tyre_loss, the tyre's
# flat-road loss coefficient.
name: paper_flat
base: ../paper_base.yaml
grid:
  vehicle.speed_kmh: [30, 60, 90]
  road.profile: [flat]
workers: 1
