# The strain-cycle method (PHYSICS §5.6) on the paper mesh: `tirerr steady configs/steady_paper.yaml`.
# One inflated and statically loaded state on the flat road (the one characterize's 30 km/h
# flat run starts from: the same config sections), read at the speeds of its three flat runs.
extends: paper_base.yaml
name: steady_paper
road: {profile: flat, surface: smooth_runway}
steady:
  speeds_kmh: [30, 60, 90]
