# Thin wrapper over CMake: `make run` starts the server on the simulated rig,
# `make test` installs what is missing, builds and runs every test, `make experiment` runs the
# seed's depth experiment and the moving targets in full (build/experiments/).
BUILD ?= build
ASAN_BUILD ?= build-asan
JOBS ?= $(shell nproc)
CONFIG ?= config/default.json
CMAKE_FLAGS ?=

.PHONY: deps build run test test-sanitize bench experiment clean

deps:
	bash scripts/install-deps.sh

build: deps
	cmake -S . -B $(BUILD) $(CMAKE_FLAGS)
	cmake --build $(BUILD) -j $(JOBS)

run: build
	$(BUILD)/vergence-server --config $(CONFIG)

test: deps
	cmake -S . -B $(BUILD) -DVERGENCE_WERROR=ON $(CMAKE_FLAGS)
	cmake --build $(BUILD) -j $(JOBS)
	cd $(BUILD) && ctest --output-on-failure -j $(JOBS)
	$(MAKE) test-sanitize

# The pure unit tests once more under AddressSanitizer and UndefinedBehaviorSanitizer.
test-sanitize:
	cmake -S . -B $(ASAN_BUILD) -DVERGENCE_WERROR=ON -DVERGENCE_SANITIZE=ON -DVERGENCE_BUILD_BENCH=OFF -DCMAKE_BUILD_TYPE=Debug
	cmake --build $(ASAN_BUILD) -j $(JOBS) --target unit_tests
	cd $(ASAN_BUILD) && ctest --output-on-failure -L unit -j $(JOBS)

bench: build
	bash scripts/run-benchmarks.sh $(BUILD)

# The seed's depth protocol in full (18 distances x 5 samples; geometric and gradual; 100 and
# 250 mm; the ideal and the seed-like simulated head) and issue 11's moving targets for every
# automatic mode; tables on stdout, CSV, JSON and SVG under $(BUILD)/experiments/.
EXPERIMENT_CONFIG ?= config/seed-100mm.json
experiment: build
	$(BUILD)/vergence-experiment --config $(EXPERIMENT_CONFIG) --mode geometric,gradual \
	  --baseline 100,250 --profile ideal,seed-like --samples 5 --out $(BUILD)/experiments/depth
	$(BUILD)/vergence-experiment --config $(EXPERIMENT_CONFIG) --protocol moving \
	  --profile ideal,seed-like --out $(BUILD)/experiments/moving

clean:
	rm -rf $(BUILD) $(ASAN_BUILD)
