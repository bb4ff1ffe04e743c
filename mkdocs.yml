site_name: smc68k
site_description: Firmware-in-the-loop emulation of a regressor-based sliding-mode controller on an 8 MHz MC68000
docs_dir: docs
site_dir: site
strict: true
theme:
  name: material
  features: [navigation.sections, content.code.copy]
hooks:
  - tools/docs/mkdocs_hooks.py
plugins:
  - search
  - mkdocstrings:
      handlers:
        python:
          paths: [build/docs-package]
          options:
            docstring_style: numpy
            show_source: false
            members_order: source
validation:
  links:
    not_found: warn
    anchors: warn
    absolute_links: warn
    unrecognized_links: warn
nav:
  - Home: index.md
  - Tutorial: tutorial.md
  - Tour: tour.md
  - How-to:
      - A sweep: howto/sweeps.md
      - A number format: howto/new-format.md
      - A property test: howto/property-tests.md
      - The budget in CI: howto/budget-in-ci.md
      - Wait states and the interrupt: howto/wait-states.md
      - Your own firmware: howto/firmware.md
      - The EPROM and your own image: howto/eprom.md
  - Explanation:
      - The budget: explanation/budget.md
      - The formats: explanation/formats.md
      - Fixed-point design: explanation/fixed-point-design.md
      - Pascal, compiled: explanation/pascal.md
      - Defaults and choices: explanation/choices.md
      - Architecture: ARCHITECTURE.md
  - Results: results.md
  - Reference:
      - Command line: reference/cli.md
      - Python API: reference/api.md
