# The documentation site: .venv/bin/mkdocs build --strict (make test builds it into runs/site),
# .venv/bin/mkdocs serve to read it locally. The pages are docs/*.md; the home page is README.md.
site_name: MPF testbed
site_description: Monocular person following in closed loop, in MuJoCo
# Set once the repository has a public address: the site then links to it (header, edit buttons).
# repo_url: https://github.com/OWNER/REPO
# edit_uri: edit/main/docs/
docs_dir: docs
site_dir: runs/site
strict: true
theme:
  name: material
  features:
    - navigation.sections
    - navigation.top
    - content.code.copy
    - search.highlight
# README.md as the home page; links to repository files outside docs/ (../experiments/...)
# are copied into the site and checked (a missing target stops the build)
hooks:
  - experiments/mkdocs_hooks.py
markdown_extensions:
  - tables
  - toc:
      permalink: true
      # GitHub's heading anchors (no collapsing of "--"), so one #anchor works in both views
      slugify: !!python/object/apply:pymdownx.slugs.slugify {kwds: {case: lower}}
  - admonition
  - pymdownx.superfences
validation:
  nav:
    omitted_files: warn
    not_found: warn
  links:
    not_found: warn
    anchors: warn
    absolute_links: warn
    unrecognized_links: warn
nav:
  - Home: index.md
  - Getting started:
      - Installing: install.md
      - Command line and outputs: cli.md
      - CLI reference: cli_reference.md
  - The simulator:
      - Scenarios: scenarios.md
      - The simulated world: world.md
  - The system under test:
      - The pipeline: pipeline.md
      - The sim_reid descriptor: descriptor.md
  - Results:
      - Closed-loop results: results.md
      - The paper's results in simulation: paper_results.md
  - Using it:
      - Bags and open-loop evaluation: bags.md
      - Live view in Foxglove: view.md
      - ROS 1: ros.md
      - Gymnasium: gym.md
      - Tuning: tuning.md
      - Regression and faults: regression.md
      - Clusters: cluster.md
  - Reference:
      - Robustness: robustness.md
      - Benchmarks: benchmarks.md
      - Dependencies: dependencies.md
      - Design notes: design.md
