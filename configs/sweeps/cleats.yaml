# The paper's validation (P Figs 4-6): 25 mm wide cleats 10, 20 and 25 mm high, 30 km/h, 200 kPa.
name: cleats
base: ../cleat_10mm.yaml
grid:
  road.cleat.height_mm: [10, 20, 25]
workers: 1
