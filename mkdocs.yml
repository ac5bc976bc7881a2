# `make docs`: the site in site/ (mkdocs-material + mkdocstrings, the `docs` extra).
site_name: colornav
site_description: A reproduction of a contact-driven, colour-discriminating navigation network
docs_dir: docs
site_dir: site
theme:
  name: material
  features: [navigation.sections, content.code.copy]
plugins:
  - search
  - mkdocstrings:
      handlers:
        python:
          paths: ["."]
          options:
            show_source: false
            show_root_heading: true
            docstring_style: google
            heading_level: 2
nav:
  - Home: index.md
  - Tutorial: tutorial.md
  - Scenarios: scenarios.md
  - Model: model.md
  - Architecture: architecture.md
  - Baselines: baselines.md
  - Sweeps: sweeps.md
  - Reproduction: reproduction.md
  - Performance: performance.md
  - Reliability: reliability.md
  - API reference:
      - Scenarios: api/scenario.md
      - Runs (train, evaluate, compare): api/runs.md
      - Gymnasium (env, load_agent): api/envs.md
      - Sweeps: api/sweep.md
