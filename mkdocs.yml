site_name: gearsim
site_description: Gear–bearing vibration simulator (34-DOF Sawalhi & Randall model) and bearing diagnostics
docs_dir: docs
site_dir: site
theme:
  name: readthedocs
  navigation_depth: 3
# Built offline: no plugin or theme here fetches anything at build time.
nav:
  - Home: index.md
  - Guides:
      - The model: model.md
      - "Machines: presets and your own": rigs.md
      - Mesh stiffness: mesh_stiffness.md
      - Extended faults: extended_faults.md
      - Diagnostics: diagnostics.md
      - Simulated against measured: compare.md
      - Datasets: datasets.md
      - "Sim-to-real classifier": sim_to_real.md
      - Reproduction of the paper: reproduction.md
      - Performance: performance.md
      - Architecture: architecture.md
      - Nomenclature: nomenclature.md
      - Gallery: gallery.md
      - Example notebooks: examples.md
      - "Notebook: simulate and diagnose": notebooks/simulate_and_diagnose.ipynb
      - "Notebook: a dataset for a classifier": notebooks/dataset_classifier.ipynb
      - "Notebook: a measured recording": notebooks/real_recording.ipynb
  - API reference:
      - Simulation: api/simulate.md
      - Configuration: api/config.md
      - Diagnostics: api/diagnostics.md
      - Datasets: api/dataset.md
      - Learning: api/learn.md
      - Files: api/io.md
      - Plotting: api/plotting.md
      - Reproduction: api/reproduce.md
exclude_docs: |
  figures/**/*.py
validation:
  nav:
    omitted_files: warn
    not_found: warn
  links:
    not_found: warn
    anchors: warn
    absolute_links: warn
    unrecognized_links: warn
markdown_extensions:
  - toc:
      permalink: true
  - tables
  - fenced_code
  - admonition
plugins:
  - search
  # The example notebooks with their stored outputs (not executed at build time).
  - mkdocs-jupyter:
      execute: false
      include_source: true
  - mkdocstrings:
      default_handler: python
      handlers:
        python:
          paths: [src]
          options:
            docstring_style: numpy
            docstring_section_style: table
            members_order: source
            filters: ["!^_"]
            show_root_heading: true
            show_root_full_path: true
            show_source: false
            show_signature_annotations: true
            separate_signature: true
            merge_init_into_class: true
            heading_level: 2
