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

.PHONY: deps cpp python stubs test test-cpp test-python test-sanitize fuzz bench demo clean

deps:
	@scripts/install-deps.sh

cpp: deps
	cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release -DFMCWNET_BUILD_PYTHON=OFF -DFMCWNET_NATIVE=ON $(CMAKE_ARGS)
	cmake --build $(BUILD) -j $(JOBS)

# The extension for this machine (FMCWNET_NATIVE=ON, as make cpp); a wheel (pip install .) stays
# portable (the option's default, OFF).
python: deps
	CMAKE_BUILD_PARALLEL_LEVEL=$(JOBS) $(PY) -m pip install -q --disable-pip-version-check \
	  --no-build-isolation --no-deps --config-settings=cmake.define.FMCWNET_NATIVE=ON \
	  $(if $(CMAKE_ARGS),--config-settings=cmake.args="$(CMAKE_ARGS)") .

# python/fmcwnet/_core.pyi from the built extension (tests/python/test_stubs.py checks it is current).
stubs: python
	$(PY) scripts/generate_stubs.py

test-cpp: cpp
	ctest --test-dir $(BUILD) --output-on-failure -j $(JOBS)

test-python: python
	MPLBACKEND=Agg $(PY) -m pytest $(PYTEST_ARGS)

test: test-cpp test-python

# ASan + UBSan build of the C++ tests and of the extension (in-tree package: PYTHONPATH), then the
# C++ tests and a Python subset on it (docs/reliability.md says which, and why).
SAN_BUILD  := build/sanitize
SAN_FLAGS  := -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined
SAN_CTEST_EXCLUDE ?= install_consumer
SAN_PYTEST ?= tests/python/test_malformed_inputs.py tests/python/test_fuzz_corpora.py \
              tests/python/test_calibration_bindings.py tests/python/test_detection_radar.py

test-sanitize: deps
	cmake -S . -B $(SAN_BUILD) -DCMAKE_BUILD_TYPE=RelWithDebInfo -DFMCWNET_BUILD_BENCHMARKS=OFF \
	  -DFMCWNET_BUILD_PYTHON=ON -DPython_EXECUTABLE=$(abspath $(PY)) -DCMAKE_CXX_FLAGS="$(SAN_FLAGS)" \
	  -DCMAKE_EXE_LINKER_FLAGS="$(SAN_FLAGS)" -DCMAKE_SHARED_LINKER_FLAGS="$(SAN_FLAGS)" \
	  -DCMAKE_MODULE_LINKER_FLAGS="$(SAN_FLAGS)" $(CMAKE_ARGS)
	cmake --build $(SAN_BUILD) -j $(JOBS)
	UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1 ASAN_OPTIONS=detect_leaks=1 \
	  ctest --test-dir $(SAN_BUILD) --output-on-failure -j $(JOBS) -E '$(SAN_CTEST_EXCLUDE)'
	# libstdc++ preloaded after the ASan runtime: otherwise ASan finds no real __cxa_throw to intercept
	# when the interpreter loads the extension, and the first C++ exception aborts.
	LD_PRELOAD="$$(gcc -print-file-name=libasan.so) $$(gcc -print-file-name=libstdc++.so)" ASAN_OPTIONS=detect_leaks=0 \
	  UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1 PYTHONPATH=$(SAN_BUILD)/python MPLBACKEND=Agg \
	  $(PY) -m pytest -q -p no:cacheprovider $(SAN_PYTEST)

# Each atheris target in tests/fuzz for FUZZ_SECONDS (new inputs go to out/fuzz/<target>, the seeds
# stay as they are); a finding stops with the crashing input in out/fuzz/ (docs/reliability.md).
FUZZ_SECONDS ?= 60
FUZZ_TARGETS ?= $(patsubst tests/fuzz/fuzz_%.py,%,$(wildcard tests/fuzz/fuzz_*.py))

fuzz: python
	@for t in $(FUZZ_TARGETS); do \
	  mkdir -p out/fuzz/$$t; echo "== fuzz $$t ($(FUZZ_SECONDS) s)"; \
	  (cd tests/fuzz && MPLBACKEND=Agg ../../$(PY) fuzz_$$t.py ../../out/fuzz/$$t seeds/$$t \
	    -max_total_time=$(FUZZ_SECONDS) -timeout=60 -rss_limit_mb=4096 \
	    -artifact_prefix=../../out/fuzz/$$t- -print_final_stats=1) || exit 1; \
	done

bench: cpp python
	@for b in $(BUILD)/bench/bench_*; do echo "== $$b"; $$b --benchmark_min_time=0.2; done

demo: python
	MPLBACKEND=Agg scripts/demo.sh $(OUT)

clean:
	rm -rf build out
