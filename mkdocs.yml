# The documentation site: `make docs` builds it into runs/site; `make test` builds it with
# --strict, so a broken link, a missing page or a failing docstring reference fails the suite.
site_name: filament-lab
site_description: A ROS 2 Jazzy lab stack for active filaments that collect particles
docs_dir: docs
site_dir: runs/site
repo_url: https://github.com/filament-lab/filament-lab
edit_uri: ""
theme:
  name: material
  features: [navigation.sections, navigation.top, search.highlight, content.code.copy]
exclude_docs: |
  requirements.txt
  gen_reference.py
validation:
  omitted_files: warn
  absolute_links: warn
  unrecognized_links: warn
  anchors: warn
  not_found: warn
markdown_extensions:
  - tables
  - admonition
  - toc:
      permalink: true
  - pymdownx.superfences
plugins:
  - search
  - gen-files:
      scripts: [docs/gen_reference.py]
  - mkdocstrings:
      default_handler: python
      handlers:
        python:
          paths: [bags, analysis, sim_node, tracker_node, filament_lab]
          options:
            docstring_style: google
            show_source: false
            show_root_heading: false
            heading_level: 3
            members_order: source
            filters: ["!^_"]
nav:
  - Home: index.md
  - Getting started: getting-started.md
  - Tracking guide: tracking.md
  - Live nodes: live.md
  - Sweeps and clusters (SLURM): sweeps.md
  - Topic contract: contract.md
  - The paper's results: results.md
  - Validation: validation.md
  - Reference:
      - Command line: reference/cli.md
      - Nodes: reference/nodes.md
      - API:
          - filament_lab_bags: reference/api/filament_lab_bags.md
          - filament_lab_analysis: reference/api/filament_lab_analysis.md
          - filament_lab_sim: reference/api/filament_lab_sim.md
          - filament_lab_tracker: reference/api/filament_lab_tracker.md
          - filament_lab: reference/api/filament_lab.md
  - Choices and measurements:
      - Analysis: analysis.md
      - Live nodes' choices: nodes.md
      - Engine: engine.md
      - Mutation testing: mutation.md
  - Development: development.md
  - Changelog: changelog.md
