site_name: tirerr
site_description: Rolling resistance of a pneumatic tyre on an uneven road, by 3-D explicit finite elements
docs_dir: docs
site_dir: site
strict: true
theme:
  name: material
  features:
    - navigation.sections
    - navigation.top
    - search.highlight
    - content.code.copy
markdown_extensions:
  - tables
  - toc:
      permalink: true
  - admonition
  - attr_list
  - pymdownx.superfences
validation:
  nav:
    omitted_files: warn
    not_found: warn
    absolute_links: warn
  links:
    not_found: warn
    anchors: warn
    absolute_links: warn
    unrecognized_links: warn
nav:
  - Home: index.md
  - Getting started:
      - Install and first run: getting-started/install.md
      - Reading the report: getting-started/report.md
      - The run folder: getting-started/run-folder.md
      - Limits to know: getting-started/limits.md
  - How-to guides:
      - Your own tyre: howto/own-tyre.md
      - Roads and measured profiles: howto/roads.md
      - A measured road (OpenCRG): howto/opencrg.md
      - Compounds, DMA and temperature: howto/compounds.md
      - Sweeps and ensembles: howto/sweeps.md
      - A Dask cluster: howto/dask.md
      - Resume after a stop: howto/resume.md
  - Methods:
      - fit-materials: methods/materials.md
      - build-mesh: methods/mesh.md
      - gen-road: methods/road.md
      - simulate: methods/simulate.md
      - postprocess: methods/postprocess.md
      - The strain-cycle method (steady state): methods/steady-state.md
  - Validation:
      - Verification cases: validation/verify.md
      - Mesh convergence: validation/convergence.md
      - The tyre beside its references: validation/characterization.md
      - Cleats: validation/cleats.md
      - Ensembles and stationarity: validation/ensembles.md
  - Performance:
      - Targets and where they stand: performance/index.md
      - Benchmarks: performance/benchmarks.md
      - What was tried: performance/tried.md
  - Studies:
      - The paper study: studies/paper.md
      - The transverse study: studies/transverse.md
      - The cleat peak against the mesh: studies/cleats.md
      - Roughness (CRR against IRI): studies/roughness.md
  - Reference:
      - Commands: reference/cli.md
      - Config keys: reference/config.md
      - Shipped configs and data: reference/data.md
      - Artefacts: reference/artefacts.md
      - Errors and exit codes: reference/errors.md
      - Reproducibility: reference/reproducibility.md
  - Development: development/index.md
