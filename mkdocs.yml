site_name: gearstudy
site_description: Nonlinear dynamics of backlash gear pairs and gear trains (exact piecewise solver, Snakemake pipeline, report)
repo_url: ""
docs_dir: docs
site_dir: site
strict: true
theme:
  name: mkdocs
  navigation_depth: 3
hooks:
  - mkdocs_hooks.py
markdown_extensions:
  - tables
  - toc:
      permalink: true
plugins:
  - search
  - mkdocstrings:
      default_handler: python
      handlers:
        python:
          paths: [.]
          options:
            docstring_style: numpy
            docstring_section_style: table
            merge_init_into_class: true
            show_if_no_docstring: false
            show_source: false
            show_root_heading: true
            show_root_full_path: true
            heading_level: 2
            members_order: source
            show_signature_annotations: true
            separate_signature: false
            filters: ["!^_"]
nav:
  - Home: index.md
  - Model and assumptions: model.md
  - The solver: solver.md
  - Command line: cli.md
  - Gear trains: trains.md
  - The pipeline: pipeline.md
  - Operating envelope and tolerances: envelope.md
  - Literature study: literature.md
  - Configuration reference: config_reference.md
  - Data dictionary: data_dictionary.md
  - Architecture: architecture.md
  - Python API:
      - Overview: api/index.md
      - core: api/core.md
      - gearbox: api/gearbox.md
      - dynamics: api/dynamics.md
      - reference: api/reference.md
      - analysis: api/analysis.md
      - loads: api/loads.md
      - config: api/config.md
      - plots and report: api/output.md
      - stages, cli, warm: api/stages.md
  - Measured figures: performance.md
  - Running on a cluster: cluster.md
  - Tests: testing.md
