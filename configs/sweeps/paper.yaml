# The paper's study (P Figs 13, 17, 18): speeds 30/60/90 km/h on the smooth and rough runway,
# five road seeds per point: ensemble.csv and the sweep report give the mean with its Student-t
# 95 % interval and say where CRR rises or falls with speed at 95 % confidence (PHYSICS §5.3).
name: paper
base: ../paper_base.yaml
grid:                          # seed first: the points run one complete seed after another
  road.seed: [1, 2, 3, 4, 5]
  vehicle.speed_kmh: [30, 60, 90]
  road.surface: [smooth_runway, rough_runway]
# two points at once, the cores split between them: on the 2-core host two 1-thread points
# stepped at 6.5-7.4 ms each (3.3-3.7 ms a step for the pair) against 3.9-4.4 ms for one point
# on 2 threads (docs/performance/benchmarks.md); no answer depends on the thread count
workers: 2
# each finished point's answer is kept in studies/paper/ (committed), so the study goes on across
# sessions and machines: a later `make paper` takes the points whose inputs are unchanged from there
archive: ../../studies/paper
