# Mesh convergence of the tyre-only loss (issue 15), flat road, 30 km/h, physical hourglass:
# the paper mesh (90 sectors, 2 tread layers, 1 sidewall layer), then one refinement at a
# time, cheapest first (wall times on 2 cores in docs/validation/convergence.md). A sidewall of 2 layers needs
# min_layer_mm 1.2 (3.5 mm sidewall / 2, and the belt package split at 1.2 mm): that also
# keeps the 1.2 mm inner liner as its own layer. stiffness_form: the paper mesh with the
# Flanagan-Belytschko form (kappa 0.25) every result before issue 15 used. bulk_50, bulk_100:
# every rubber's bulk/shear ratio K0/mu0 (default 20, nu = 0.475); a larger ratio stiffens the
# P wave and so shortens the time step (about sqrt(ratio) where rubber sets it).
# min_layer_1p2: the paper mesh with min_layer_mm 1.2 and one sidewall layer (the inner liner
# its own layer, the belt package split), to part those from sidewall_2's second layer.
name: convergence
base: ../convergence/base.yaml
variants:
  paper_mesh: {}
  tread_1: {tyre.mesh.tread_layers: 1}
  stiffness_form: {simulation.hourglass_form: stiffness}
  tread_3: {tyre.mesh.tread_layers: 3}
  sectors_135: {tyre.mesh.circumferential_elements: 135}
  sidewall_2: {tyre.mesh.sidewall_layers: 2, tyre.mesh.min_layer_mm: 1.2}
  min_layer_1p2: {tyre.mesh.min_layer_mm: 1.2}
  bulk_50:
    materials.rubbers.tread.bulk_to_shear_ratio: 50
    materials.rubbers.sidewall.bulk_to_shear_ratio: 50
    materials.rubbers.apex.bulk_to_shear_ratio: 50
    materials.rubbers.inner_liner.bulk_to_shear_ratio: 50
  sectors_180: {tyre.mesh.circumferential_elements: 180}
  bulk_100:
    materials.rubbers.tread.bulk_to_shear_ratio: 100
    materials.rubbers.sidewall.bulk_to_shear_ratio: 100
    materials.rubbers.apex.bulk_to_shear_ratio: 100
    materials.rubbers.inner_liner.bulk_to_shear_ratio: 100
workers: 1
