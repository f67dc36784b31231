# The documentation site: pip install -e ".[docs]" && mkdocs build --strict (output in site/)
site_name: amos-gym
site_description: >-
  AMOS-WD06 and AMOS-WD08 of Manoonpong, Pasemann and Wörgötter (2008) in MuJoCo and Gymnasium:
  the sensor-driven neural controllers, the environments, evolution and a benchmark.
docs_dir: docs
site_dir: site
strict: true
exclude_docs: |
  _tools/
validation:
  links:
    absolute_links: warn
    unrecognized_links: warn
    anchors: warn
  nav:
    omitted_files: info
    not_found: warn
not_in_nav: |
  benchmark/*/table.md

theme:
  name: material
  features:
    - navigation.sections
    - navigation.top
    - content.code.copy
    - search.highlight

markdown_extensions:
  - admonition
  - attr_list
  - tables
  - toc:
      permalink: true
  - pymdownx.highlight
  - pymdownx.superfences
  - pymdownx.details

plugins:
  - search
  - mkdocstrings:
      default_handler: python
      handlers:
        python:
          paths: [.]
          options:
            docstring_style: google
            extensions:
              - docs/_tools/rst_roles.py:RstRoles
            show_source: false
            show_root_heading: true
            show_root_full_path: true
            heading_level: 2
            members_order: source
            filters: ["!^_"]
            show_signature_annotations: true
            separate_signature: true
            signature_crossrefs: false
            merge_init_into_class: true
            show_if_no_docstring: false

nav:
  - Home: index.md
  - Getting started: getting-started.md
  - Environments: envs.md
  - Parameters: parameters.md
  - Results:
      - Behaviour table: behaviour_table.md
      - Reactive behaviours: reactive_results.md
      - Fig. 25 sweep: fig25_sweep.md
      - Evolution: evolution.md
      - Rough terrain: terrain.md
      - Reflexes: reflexes.md
      - Reflex sweeps: reflexes_sweeps.md
      - Randomization: randomization.md
      - Walking reward v1: reward_v1.md
      - Benchmark: benchmark.md
  - Design:
      - Architecture: architecture.md
      - Contract: contract.md
  - Export (ONNX, C): export.md
  - Changelog: changelog.md
  - How-to:
      - Evolution on a Ray cluster: howto/ray.md
  - API reference:
      - amos_gym.envs: api/envs.md
      - amos_gym.neural: api/neural.md
      - amos_gym.control: api/control.md
      - amos_gym.rollout: api/rollout.md
      - amos_gym.bench: api/bench.md
      - amos_gym.export: api/export.md
      - amos_gym.figures: api/figures.md
      - evolve: api/evolve.md
