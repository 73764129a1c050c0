# The paper's case: smooth runway at 60 km/h (P Figs 17-18), 235/60 R18 at 200 kPa, 3000 N.
extends: ../paper_base.yaml
name: smooth_runway_60
vehicle: {speed_kmh: 60}
road: {surface: smooth_runway}
