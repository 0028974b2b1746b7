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
  - Configuration reference: config.md
  - Presets and open values: presets.md
  - Unknown objects, tuning, learning: tuning.md
  - The reproduction: reproduction.md
  - Objects and grasps: objects.md
  - Design: design.md
  - Glossary: glossary.md
  - Example notebook: quickstart.ipynb
  - Reliability: reliability.md
  - The controller in your loop: controller.md
  - MuJoCo: mujoco.md
  - Speed: speed.md
  - API reference:
      - Python: api.md
      - Rust core: rust.md
      - Embedding in C: embedding-c.md
  - Developing gripcore: development.md
markdown_extensions:
  - admonition
  - toc:
      permalink: true
  - pymdownx.highlight
  - pymdownx.superfences
  - pymdownx.snippets:
      base_path: ["."]
      check_paths: true
  - pymdownx.arithmatex:
      generic: true
extra_css:
  - stylesheets/extra.css
extra_javascript:
  - javascripts/mathjax.js
  - https://cdn.jsdelivr.net/npm/mathjax@3/es5/tex-mml-chtml.js
plugins:
  - search
  - mkdocs-jupyter:
      execute: false
  - mkdocstrings:
      handlers:
        python:
          paths: [python]
          options:
            extensions:
              - tools/griffe_sphinx_roles.py:SphinxRoles
            show_source: false
            show_root_heading: true
            members_order: source
            docstring_style: google
            filters: ["!^_"]
            show_if_no_docstring: false
            allow_inspection: true
