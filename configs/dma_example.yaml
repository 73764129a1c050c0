# DMA example (issue 36; PHYSICS §1.5): the quick-start tyre with every rubber's normalised
# relaxation taken from DMA frequency sweeps at 20-100 °C instead of a stress-relaxation test,
# and the tyre run at a uniform 60 °C. The sweeps are REPRESENTATIVE, NOT MEASURED: made by
# `python scripts/make_compounds.py --dma` from the shipped compounds' Prony series (their
# master curve at 60 °C) and a WLF law per compound (see that script for the sources). At 60 °C
# they give back, within the fit, the Prony series the relaxation path fits; at other
# temperatures the WLF law moves every relaxation time: a sweep over materials.temperature_c
# gives rolling loss against the running temperature (no thermal model: one uniform temperature).
extends: quickstart.yaml
name: dma_example

materials:
  temperature_c: 60
  rubbers:
    tread:
      relaxation_csv: null
      dma_csv: ../tirerr_cli/data/compounds/tread_dma.csv
      dma_mode: tension
    sidewall:
      relaxation_csv: null
      dma_csv: ../tirerr_cli/data/compounds/sidewall_dma.csv
      dma_mode: tension
    apex:
      relaxation_csv: null
      dma_csv: ../tirerr_cli/data/compounds/apex_dma.csv
      dma_mode: tension
    inner_liner:
      relaxation_csv: null
      dma_csv: ../tirerr_cli/data/compounds/inner_liner_dma.csv
      dma_mode: tension
