site_name: wavelander
site_description: Train, evaluate, sweep and deploy learned landing controllers for UAVs on wave-driven decks
repo_url: https://github.com/wavelander/wavelander
docs_dir: docs
strict: true
theme:
  name: material
  features:
    - navigation.sections
    - navigation.top
    - content.code.copy
    - search.highlight
plugins:
  - search
  - mkdocstrings:
      handlers:
        python:
          paths: [.]
          options:
            docstring_style: google
            show_source: false
            show_root_heading: true
            members_order: source
            filters: ["!^_"]
markdown_extensions:
  - admonition
  - tables
  - toc:
      permalink: true
  - pymdownx.superfences
  - pymdownx.snippets:
      base_path: [.]
      check_paths: true
validation:
  omitted_files: warn
  absolute_links: warn
  unrecognized_links: warn
  anchors: warn
not_in_nav: |
  /experiments/**/*.md
nav:
  - Home: index.md
  - Getting started:
      - Install: getting-started/install.md
      - Quickstart: getting-started/quickstart.md
  - Concepts:
      - The control hierarchy: concepts/hierarchy.md
      - Observation and reward: concepts/observation-and-reward.md
      - Wave models: concepts/waves.md
      - The evaluation protocol: concepts/evaluation.md
      - Run folders, resume and MLflow: concepts/runs.md
  - Walkthroughs:
      - Train and ship your own policy: walkthroughs/train-your-own.md
      - Evaluate any ONNX policy: walkthroughs/onnx-policy.md
      - Add a vehicle: walkthroughs/add-vehicle.md
      - Add a wave or a replay record: walkthroughs/add-wave.md
      - Add a strategy: walkthroughs/add-strategy.md
      - Tune a baseline: walkthroughs/tune-baseline.md
      - Land over MAVLink and ROS 2: walkthroughs/mavlink.md
  - How-tos:
      - Use it from your RL library: how-to/rl-libraries.md
      - Sweeps on SLURM: how-to/slurm.md
      - Train on a GPU: how-to/gpu.md
      - Read the extended report: how-to/extended-report.md
  - FAQ and troubleshooting: faq.md
  - Reference:
      - Commands and configuration: reference/cli.md
      - How each stage behaves: reference/details.md
      - Python API: reference/api.md
  - Results: results.md
  - Experiments:
      - Sweeps behind the recipe: experiments/README.md
      - Controller mass range: experiments/controller-mass-range.md
      - Training performance: performance/training.md
  - Changelog: changelog.md
  - Contributing: contributing.md
