# The documentation site: `make docs` builds it into build/docs/ with --strict (warnings are errors).
# Pages run their code at build time (markdown-exec); tests/docs/test_pages.py runs every block too.
site_name: brainspec
site_description: Dynamical systems and whole-brain network models written as metadata.
docs_dir: docs
site_dir: build/docs
use_directory_urls: false  # build/docs/index.html and its pages open from disk
strict: true

theme:
  name: material
  features:
    - navigation.sections
    - navigation.top
    - content.code.copy
  palette:
    scheme: default

markdown_extensions:
  - admonition
  - attr_list
  - md_in_html
  - tables
  - toc:
      permalink: true
  - pymdownx.arithmatex:
      generic: true
  - pymdownx.details
  - pymdownx.highlight
  - pymdownx.superfences

plugins:
  - search
  - markdown-exec
  - mkdocstrings:
      default_handler: python
      handlers:
        python:
          paths: [src]
          options:
            docstring_style: numpy
            docstring_options:
              warn_unknown_params: false  # keyword options passed on (**kwargs) are documented
              warn_missing_types: false  # types live in the signatures, not the docstrings
            show_source: false
            show_root_heading: true
            show_root_full_path: true
            members_order: source
            show_signature_annotations: false
            separate_signature: true
            merge_init_into_class: true
            filters: ["!^_"]
            heading_level: 2

extra_javascript:
  - https://unpkg.com/mathjax@3/es5/tex-mml-chtml.js

nav:
  - Home: index.md
  - Getting started: getting-started.md
  - Conventions: conventions.md
  - For TVB users: tvb-users.md
  - User guide:
      - Writing a model: guide/models.md
      - Integration and noise: guide/integration.md
      - Backends and auto: backends.md
      - Networks and couplings: guide/networks.md
      - Observations: guide/observations.md
      - Explorations and reductions: guide/explorations.md
      - Clusters and stores: clusters.md
      - Phase plane and fixed points: guide/phase-plane.md
      - Continuation and bifurcations: guide/continuation.md
      - The model database: guide/database.md
      - YAML and the command line: guide/yaml-cli.md
      - Results on disk: guide/results.md
      - TVB-O's files: tvbo.md
  - API reference:
      - brainspec: reference/brainspec.md
      - brainspec.schema: reference/schema.md
      - Subpackages: reference/subpackages.md
  - Validation: validation.md
  - Architecture: architecture.md
  - How to cite: cite.md
