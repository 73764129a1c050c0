# Sectors around the tyre (90 = the paper mesh, 120, 180, 240) with the paper mesh's layers
# and each hourglass form: 8 flat-road runs at 30 km/h; the finest sets the reference the
# paper mesh must come within 5 % of (issue 15).
name: convergence_sectors
base: ../convergence/base.yaml
grid:
  simulation.hourglass_form: [stiffness, physical]
  tyre.mesh.circumferential_elements: [90, 120, 180, 240]
workers: 1
