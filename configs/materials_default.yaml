# Base materials section for tirerr runs (other configs `extends:` this file and override).
# PHYSICS §1. Rubber test data are REPRESENTATIVE compounds made by scripts/make_compounds.py
# (see tirerr_cli/data/README.md): the paper's own curves and constants are not published.
# No `name:` here on purpose: a config extending this one is named after its own file.

materials:
  rubbers:
    # Common to all rubbers:
    # - bulk_to_shear_ratio K0/μ0 = 20 (ν = 0.475): the value explicit codes assume for
    #   "nearly incompressible" rubber when none is given (PHYSICS §1.1). Real filled rubber is
    #   50-200 or more, but K0 sets the dilatational wave speed and so the stable time step
    #   (Δt ∝ 1/√(K0 + 4μ0/3)); 20 keeps volume changes below ~1 % in the footprint at a
    #   third of the cost of 200. Raise it with --set to check sensitivity.
    # - hyperelastic_moduli: long_term - the uniaxial curves are quasi-static (a D412 pull
    #   lasts ~10 s, by which time g_R has nearly reached g∞), so the instantaneous constants
    #   the solver needs are the fitted ones divided by g∞.
    # Densities: typical specific gravities of the compound families (filled SBR/BR tread
    # 1.12-1.18; NR/BR sidewall ~1.10; highly filled apex 1.2-1.3; halobutyl liner with black
    # and clay ~1.15-1.2): Rodgers & Waddell, "Tire engineering", in Mark, Erman & Roland
    # (eds.), The Science and Technology of Rubber, 4th ed. 2013.
    tread:
      uniaxial_csv: ../tirerr_cli/data/compounds/tread_uniaxial.csv
      relaxation_csv: ../tirerr_cli/data/compounds/tread_relaxation.csv
      density_kg_m3: 1150
      bulk_to_shear_ratio: 20
      hyperelastic_model: yeoh
      hyperelastic_moduli: long_term
      prony_terms: auto
    sidewall:
      uniaxial_csv: ../tirerr_cli/data/compounds/sidewall_uniaxial.csv
      relaxation_csv: ../tirerr_cli/data/compounds/sidewall_relaxation.csv
      density_kg_m3: 1100
      bulk_to_shear_ratio: 20
      hyperelastic_model: yeoh
      hyperelastic_moduli: long_term
      prony_terms: auto
    apex:
      uniaxial_csv: ../tirerr_cli/data/compounds/apex_uniaxial.csv
      relaxation_csv: ../tirerr_cli/data/compounds/apex_relaxation.csv
      density_kg_m3: 1200
      bulk_to_shear_ratio: 20
      hyperelastic_model: yeoh
      hyperelastic_moduli: long_term
      prony_terms: auto
    inner_liner:
      uniaxial_csv: ../tirerr_cli/data/compounds/inner_liner_uniaxial.csv
      relaxation_csv: ../tirerr_cli/data/compounds/inner_liner_relaxation.csv
      density_kg_m3: 1150
      bulk_to_shear_ratio: 20
      hyperelastic_model: yeoh
      hyperelastic_moduli: long_term
      prony_terms: auto

  reinforcements:
    # Rebar layers (PHYSICS §1.4). angle_deg is measured from the circumferential direction.
    # Sources for the typical values: A.N. Gent & J.D. Walter (eds.), The Pneumatic Tire,
    # NHTSA DOT HS 810 561 (2006), chapters on tire cords and construction; F. Koutný,
    # Geometry and Mechanics of Pneumatic Tires (Zlín 2007), §2.2 Cords.
    # Cord area = metal / fibre cross-section (not the cord's envelope): for textiles
    # A = linear density / fibre density (1 dtex = 1e-7 kg/m).
    belt_1:
      cord_modulus_gpa: 180     # steel cord: wire ~200 GPa, twisted 2+2 cord somewhat lower
      cord_area_mm2: 0.283      # 2+2x0.30 mm HT steel cord: 4 x π(0.15 mm)²
      spacing_mm: 1.41          # 18 ends per inch (passenger belts 16-22 epi)
      angle_deg: 22             # passenger belts at ±20-25° to the circumferential direction
      density_kg_m3: 7850       # steel
    belt_2:
      cord_modulus_gpa: 180
      cord_area_mm2: 0.283
      spacing_mm: 1.41
      angle_deg: -22            # crossed with belt_1
      density_kg_m3: 7850
    cap_ply:
      cord_modulus_gpa: 4.0     # nylon 6.6 dipped cord, 3-5 GPa (PHYSICS §1.4)
      cord_area_mm2: 0.165      # 940 dtex/2 = 1880 dtex / 1140 kg/m³
      spacing_mm: 1.0           # ~25 epi
      angle_deg: 0              # spirally wound at ~0°
      density_kg_m3: 1140       # nylon 6.6
    carcass:
      cord_modulus_gpa: 7.0     # polyester (PET) dipped cord, 4-10 GPa (PHYSICS §1.4)
      cord_area_mm2: 0.159      # 1100 dtex/2 = 2200 dtex / 1380 kg/m³
      spacing_mm: 1.0           # ~25 epi
      angle_deg: 90             # radial ply
      density_kg_m3: 1380       # PET
    bead:
      cord_modulus_gpa: 200     # straight high-tensile bead wire
      cord_area_mm2: 0.724      # 0.96 mm bronze-coated bead wire: π(0.48 mm)²
      spacing_mm: 1.2           # wire pitch in the bundle, with its rubber coat
      angle_deg: 0              # hoop
      density_kg_m3: 7850

  rayleigh:
    # P 5-6. alpha = 0: mass-proportional damping acts on absolute nodal velocity (PHYSICS
    # §1.3, force -α m v), so on a tyre travelling at v it would be a drag ~α m v that shows
    # up in the spindle force as false rolling resistance. beta = 1e-7 s: ζ = βω/2 is 3e-5 at
    # 100 Hz (negligible beside the rubber's tan δ/2 ~ 0.05-0.1) and ~0.05 at the highest mesh
    # frequency (ω_max ~ 1e6 rad/s for ~10 mm steel-cord membranes), enough to quiet
    # contact chatter at a ~5 % cost in time step (P 10). To derive α, β from a damping ratio
    # instead: {damping_ratio: 0.02, frequencies_hz: [10, 1000]}.
    alpha_per_s: 0.0
    beta_s: 1.0e-7
