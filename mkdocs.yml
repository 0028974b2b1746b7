site_name: gripcore
site_description: Adaptive-critic NN grasping control of a three-finger gripper with LuGre friction
docs_dir: docs
strict: true
theme:
  name: readthedocs
nav:
  - Home: index.md
  - Using gripcore: usage.md
  - Presets and open values: presets.md
  - The reproduction: reproduction.md
  - Reliability: reliability.md
  - Example notebook: quickstart.ipynb
  - API reference:
      - Python: api.md
      - Rust core: rust.md
markdown_extensions:
  - admonition
  - toc:
      permalink: true
  - pymdownx.highlight
  - pymdownx.superfences
  - pymdownx.snippets:
      base_path: ["."]
      check_paths: true
plugins:
  - search
  - mkdocs-jupyter:
      execute: false
  - mkdocstrings:
      handlers:
        python:
          paths: [python]
          options:
            show_source: false
            show_root_heading: true
            members_order: source
            docstring_style: google
            filters: ["!^_"]
            show_if_no_docstring: false
            allow_inspection: true
