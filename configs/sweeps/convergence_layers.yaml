# Element layers through the tread (1/2/3) and the sidewall (1/2), with each hourglass form
# (the stiffness form's one-layer bending is kappa's, the physical form's the material's), at
# the paper mesh's 90 sectors: 12 flat-road runs at 30 km/h (several hours on 2 cores).
name: convergence_layers
base: ../convergence/base.yaml
grid:
  simulation.hourglass_form: [stiffness, physical]
  tyre.mesh.tread_layers: [1, 2, 3]
  tyre.mesh.sidewall_layers: [1, 2]
workers: 1
