# The paper's case: rough runway at 60 km/h (P Figs 17-18), 235/60 R18 at 200 kPa, 3000 N.
extends: ../paper_base.yaml
name: rough_runway_60
vehicle: {speed_kmh: 60}
road: {surface: rough_runway}
