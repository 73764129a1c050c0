# The quick-start tyre on measured pavé: the ASAM OpenCRG standard's sample belgian_block.crg
# (10 m x 3.4 m at 10 mm, measured by DaimlerChrysler in 2005; Apache-2.0, source and licence in
# tirerr_cli/data/roads/README.md). The quick-start road needs 9.59 m after the flat length
# (1 revolution of transition, 3 of calculation, 0.3 m run-out), which the file's 10 m cover.
# Its reference line turns by 0.35 rad: the heights are read on the (u, v) grid, one warning
# says the curvature is not simulated. Heights sit near 2.1 m: the mean under the tyre is
# taken as the datum. Needs pycrg (pip install 'tirerr[crg]'). docs/howto/opencrg.md.
extends: quickstart.yaml
name: crg_belgian_block

road:
  profile: crg
  file: ../tirerr_cli/data/roads/belgian_block.crg
  crg: {lateral_offset_m: 0.0}
