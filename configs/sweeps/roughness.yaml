# How much a road's roughness adds (issue 34; PHYSICS §5.5): the paper tyre (3000 N, 200 kPa,
# the paper mesh) on ISO 8608 classes A-E and the smooth runway (IRI ~0.2 m/km, the flat-road
# end), five road seeds each, at 60 and 90 km/h. Each point reports its calculation window's
# IRI, crr_tyre_loss, crr_damper, crr_signed, crr_effective, contact_loss_fraction and the FE
# damper against a linear quarter car; iri_trend.csv and the sweep report give CRR against IRI.
#
# Cost on the 2-core host (planned): one thread per point, two at once, ~7.3 ms a step each;
# the flat rolling start is computed once per speed and shared (sim/roll_cache.py), so a point
# rolls ~102 k steps at 60 km/h and ~68 k at 90 km/h after it: ~12.4 + 8.3 min, one seed's
# twelve points ~62 min, the five seeds ~5.2 h plus the shared states (~0.5 h).
name: roughness
base: ../paper/roughness_base.yaml
grid:                          # seed first: each seed's twelve points before the next seed
  road.seed: [1, 2, 3, 4, 5]
  vehicle.speed_kmh: [60, 90]
  road.surface: [smooth_runway, iso8608_A, iso8608_B, iso8608_C, iso8608_D, iso8608_E]
workers: 2
# each finished point's answer is kept in studies/roughness/ (committed): `make roughness` on a
# fresh clone takes the finished points from there and simulates only the rest
archive: ../../studies/roughness
