# pre-commit hooks (`.venv/bin/pre-commit install` once; `.venv/bin/pre-commit run --files F...` by hand).
# All hooks are `repo: local` and run the tools installed in .venv by `make deps` (requirements-dev.txt):
# pre-commit cannot fetch hook repositories from here. They check the files a commit touches only.
repos:
  - repo: local
    hooks:
      - id: clang-format
        name: clang-format (.clang-format)
        entry: .venv/bin/clang-format -i
        language: system
        types_or: [c++, c]
      - id: ruff
        name: ruff check ([tool.ruff] in pyproject.toml)
        entry: .venv/bin/ruff check --fix --force-exclude
        language: system
        types_or: [python, pyi]
      - id: ruff-format
        name: ruff format
        entry: .venv/bin/ruff format --force-exclude
        language: system
        types_or: [python, pyi]
      - id: cmake-format
        name: cmake-format (.cmake-format.yaml)
        entry: .venv/bin/cmake-format -i
        language: system
        files: (CMakeLists\.txt|\.cmake)$
