# The cleat validation (P Figs 4-6) on the paper-fidelity mesh: 25 mm wide cleats 10, 20 and
# 25 mm high at 30 km/h and 200 kPa (`tirerr sweep configs/sweeps/cleats_paper.yaml`).
name: cleats_paper
base: ../paper/cleat_10mm.yaml
grid:
  road.cleat.height_mm: [10, 20, 25]
workers: 1
