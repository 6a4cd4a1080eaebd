# Read the Docs: the same build as .ci/run's (Sphinx, warnings as errors), once the repository is
# published there, with the lock's versions.
version: 2
build:
  os: ubuntu-24.04
  tools:
    python: "3.11"
  jobs:
    install:
      - pip install -e ".[docs]" -c requirements/lock.txt
sphinx:
  configuration: docs/conf.py
  fail_on_warning: true
