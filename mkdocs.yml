site_name: gripcore
site_description: Adaptive-critic NN grasping control of a three-finger gripper with LuGre friction
docs_dir: docs
strict: true
theme:
  name: readthedocs
nav:
  - Home: index.md
  - Installing: install.md
  - Using gripcore: usage.md
  - Presets and open values: presets.md
  - Unknown objects, tuning, learning: tuning.md
  - The reproduction: reproduction.md
  - Objects and grasps: objects.md
  - Design: design.md
  - Example notebook: quickstart.ipynb
  - API reference:
      - Python: api.md
      - Rust core: rust.md
      - Embedding in C: embedding-c.md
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
