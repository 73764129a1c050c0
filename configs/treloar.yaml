# Treloar's (1944) vulcanised natural rubber as the tread's elastic curve: a check of the
# hyperelastic fit on real, published data in three modes (Treloar, Trans. Faraday Soc. 40:59,
# doi:10.1039/tf9444000059; files in tirerr_cli/data/). As the paper does (P 1, ASTM D412), only
# the uniaxial test is fitted; the equibiaxial and pure-shear tests are the models' predictions,
# shown against Treloar's data in the report. Everything else (the tread's relaxation data,
# the other rubbers, cords, damping) comes from the base. Note Treloar's gum rubber reaches
# λ ≈ 7.6, far past a tyre's strains: the fit uses the whole curve.
extends: materials_default.yaml
materials:
  rubbers:
    tread:
      uniaxial_csv: ../tirerr_cli/data/treloar1944_uniaxial.csv
      equibiaxial_csv: ../tirerr_cli/data/treloar1944_equibiaxial.csv
      pure_shear_csv: ../tirerr_cli/data/treloar1944_pure_shear.csv
      fit_modes: [uniaxial]
