# pre-commit install: ruff, ruff format and mypy from this venv (the lock's versions) before each
# commit. Local hooks, so that nothing is fetched from the network.
repos:
  - repo: local
    hooks:
      - id: ruff
        name: ruff check
        entry: python -m ruff check
        language: system
        types: [python]
        files: ^(src|tests|benchmarks|docs/_ext)/|^setup\.py$
      - id: ruff-format
        name: ruff format --check
        entry: python -m ruff format --check
        language: system
        types: [python]
        files: ^(src|tests|benchmarks)/|^setup\.py$
      - id: mypy
        name: mypy src/biped_sim
        entry: python -m mypy src/biped_sim
        language: system
        pass_filenames: false
        files: ^src/
