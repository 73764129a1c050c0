# The quick-start tyre on the ASAM OpenCRG standard's hand-made text sample
# handmade_straight.crg (22 m x 3 m on a 1 m x 0.5 m grid, heights within ±33 mm; Apache-2.0,
# source and licence in tirerr_cli/data/roads/README.md). Its NaN lie at v = ±1.5 m, far
# outside the band the tyre covers, and are ignored. Needs pycrg. docs/howto/opencrg.md.
extends: quickstart.yaml
name: crg_handmade_straight

road:
  profile: crg
  file: ../tirerr_cli/data/roads/handmade_straight.crg
  crg: {lateral_offset_m: 0.0}
