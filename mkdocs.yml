# The webmbs documentation site: `mkdocs serve` (live preview), `mkdocs build --strict`.
# Installed by the docs extra: pip install -e '.[docs]'.
site_name: webmbs
site_description: Orbital tether and space-web dynamics on the Exudyn multibody engine
repo_name: webmbs
site_dir: out/site
docs_dir: docs
exclude_docs: |
  hooks.py
validation:
  omitted_files: warn
  unrecognized_links: warn
  anchors: warn

theme:
  name: material
  features:
    - navigation.sections
    - navigation.indexes
    - navigation.top
    - content.code.copy
    - search.highlight
  palette:
    - scheme: default
      primary: indigo

hooks:
  - docs/hooks.py

markdown_extensions:
  - admonition
  - attr_list
  - def_list
  - footnotes
  - tables
  - toc:
      permalink: true
  - pymdownx.details
  - pymdownx.highlight
  - pymdownx.inlinehilite
  - pymdownx.superfences

plugins:
  - search
  - mkdocstrings:
      default_handler: python
      handlers:
        python:
          paths: [.]
          options:
            docstring_style: google
            heading_level: 2
            show_root_heading: true
            show_root_full_path: true
            show_submodules: false
            members_order: source
            merge_init_into_class: true
            separate_signature: true
            show_signature_annotations: true
            show_source: false
            show_if_no_docstring: false
            filters: ["!^_"]

# The hook (docs/hooks.py) replaces the "Design notes" entry by a section holding
# docs/design/index.md and every other docs/design/*.md, titled by its H1.
nav:
  - Home: index.md
  - User guide:
      - Tethers and frames: guide/tethers.md
      - MMET and throws: guide/mmet.md
      - Deployment and retrieval: guide/deployment.md
      - Webs and robots: guide/webs.md
      - Stowed deployment: guide/stowed_deployment.md
      - The orbital environment: guide/environment.md
      - Contact and net capture: guide/contact.md
      - Studies: guide/studies.md
      - Results and exports: guide/exports.md
      - Command line: guide/cli.md
      - Bad input and trust: guide/reliability.md
  - Stability maps: maps.md
  - Validation: validation.md
  - Benchmarks: benchmarks.md
  - Design notes: design/index.md
  - API reference:
      - webmbs: api/index.md
      - webmbs.model: api/model.md
      - webmbs.orbits: api/orbits.md
      - webmbs.environment: api/environment.md
      - webmbs.contact: api/contact.md
      - webmbs.catalogue: api/catalogue.md
      - webmbs.results: api/results.md
      - webmbs.web: api/web.md
      - webmbs.throw: api/throw.md
      - webmbs.studies: api/studies.md
      - webmbs.analytic: api/analytic.md
      - webmbs.exports: api/exports.md
      - webmbs.viz: api/viz.md
      - webmbs.cli: api/cli.md
