# The documentation site: `mkdocs build --strict` (run by the suite, tests/test_docs.py),
# `mkdocs serve` to read it locally.
site_name: drake-catch
site_description: A Franka Panda catching a thrown Piglet, as a Drake systems diagram
docs_dir: docs
site_dir: site
theme:
  name: material
  features:
    - navigation.sections
    - content.code.copy
nav:
  - Home: index.md
  - Getting started: getting-started.md
  - Architecture: architecture.md
  - Results: results.md
  - Earlier results: earlier-results.md
  - The paper's lab: paper-lab.md
  - The gap to the oracle: oracle-gap.md
  - Towards the real cell: hardware.md
  - Experiments: experiments.md
  - Beyond the paper: beyond-the-paper.md
  - Frames, throws and physics: physics.md
  - Sensors and the paper's baseline: sensors.md
  - The learned pipeline: learned-pipeline.md
  - Models: models.md
  - Measured: measured.md
  - Scenario files: scenario-files.md
  - Scenario reference: scenario-reference.md
  - Sources: sources.md
  - API: reference.md
  - Not yet: not-yet.md
  - Changelog: changelog.md
plugins:
  - search
  - mkdocstrings:
      handlers:
        python:
          paths: [.]
          options:
            show_source: false
            heading_level: 3
markdown_extensions:
  - tables
  - admonition
  - pymdownx.superfences
  - toc:
      permalink: true
