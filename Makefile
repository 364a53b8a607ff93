# The two set-up commands of the README:
#   make demo   installs what is missing, builds, and runs the main job on the bundled example
#   make test   installs what is missing, builds, and runs every C++ and Python test
# Both are idempotent and incremental.

VENV     := .venv
PY       := $(VENV)/bin/python
BUILD    := build/cpp
JOBS     ?= 2
CMAKE_ARGS ?=
PYTEST_ARGS ?=
OUT      ?= out/example

.PHONY: deps cpp python stubs test test-cpp test-python bench demo clean

deps:
	@scripts/install-deps.sh

cpp: deps
	cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release -DFMCWNET_BUILD_PYTHON=OFF $(CMAKE_ARGS)
	cmake --build $(BUILD) -j $(JOBS)

python: deps
	CMAKE_BUILD_PARALLEL_LEVEL=$(JOBS) $(PY) -m pip install -q --disable-pip-version-check \
	  --no-build-isolation --no-deps $(if $(CMAKE_ARGS),--config-settings=cmake.args="$(CMAKE_ARGS)") .

# python/fmcwnet/_core.pyi from the built extension (tests/python/test_stubs.py checks it is current).
stubs: python
	$(PY) scripts/generate_stubs.py

test-cpp: cpp
	ctest --test-dir $(BUILD) --output-on-failure -j $(JOBS)

test-python: python
	MPLBACKEND=Agg $(PY) -m pytest $(PYTEST_ARGS)

test: test-cpp test-python

bench: cpp python
	@for b in $(BUILD)/bench/bench_*; do echo "== $$b"; $$b --benchmark_min_time=0.2; done

demo: python
	MPLBACKEND=Agg scripts/demo.sh $(OUT)

clean:
	rm -rf build out
