# Thin wrapper over CMake: `make run` starts the server on the simulated rig,
# `make test` installs what is missing, builds and runs every test, `make experiment` runs the
# seed's depth experiment and the moving targets in full (build/experiments/). `make help` lists
# the targets: each one documented by the `##` comment on its line.
BUILD ?= build
ASAN_BUILD ?= build-asan
FUZZ_BUILD ?= build-fuzz
FUZZ_SECONDS ?= 300
# The fuzz targets `make test` runs briefly: all but routes, which drives the whole server and so
# needs the whole core built instrumented (some 20 minutes more on 2 cores from cold); `make fuzz`
# runs it, and the normal build replays its corpus (fuzz_regression_routes).
QUICK_FUZZ_TARGETS ?= maestro_reply config json_body router_path stream_query
SOAK_SECONDS ?= 600
JOBS ?= $(shell nproc)
CONFIG ?= config/default.json
CMAKE_FLAGS ?=

.PHONY: help deps build run test test-sanitize fuzz bench soak experiment image image-videoio test-image clean

help: ## list the targets
	@echo "usage: make TARGET [BUILD=build] [CONFIG=config/default.json] [JOBS=N]"
	@grep -E '^[a-z][a-z-]*:.*## ' $(MAKEFILE_LIST) | sed 's/:.*## /\t/' | awk -F'\t' '{printf "  %-14s %s\n", $$1, $$2}'

deps: ## install the Debian packages the build and the tests need
	bash scripts/install-deps.sh

# The server alone (and the dashboard, served from web/ as it is): a fresh machine shows the
# dashboard as soon as the server is compiled, without building tests and benchmarks first.
run: ## build the server only and start it on the simulated rig (CONFIG=...)
	bash scripts/install-deps.sh --build-only
	cmake -S . -B $(BUILD) $(CMAKE_FLAGS)
	cmake --build $(BUILD) -j $(JOBS) --target vergence-server
	$(BUILD)/vergence-server --config $(CONFIG)

build: deps ## build everything: server, tools, tests, benchmarks
	cmake -S . -B $(BUILD) $(CMAKE_FLAGS)
	cmake --build $(BUILD) -j $(JOBS)

test: deps ## build with warnings as errors, run every test, a short fuzz run, then the sanitizer run
	cmake -S . -B $(BUILD) -DVERGENCE_WERROR=ON $(CMAKE_FLAGS)
	cmake --build $(BUILD) -j $(JOBS)
	cd $(BUILD) && ctest --output-on-failure -j $(JOBS)
	FUZZ_BUILD=$(abspath $(FUZZ_BUILD)) JOBS=$(JOBS) FUZZ_TARGETS="$(QUICK_FUZZ_TARGETS)" bash scripts/fuzz.sh 10
	$(MAKE) test-sanitize

# The pure unit tests once more under AddressSanitizer and UndefinedBehaviorSanitizer.
test-sanitize: ## the unit tests under AddressSanitizer and UBSan
	cmake -S . -B $(ASAN_BUILD) -DVERGENCE_WERROR=ON -DVERGENCE_SANITIZE=ON -DVERGENCE_BUILD_BENCH=OFF -DCMAKE_BUILD_TYPE=Debug
	cmake --build $(ASAN_BUILD) -j $(JOBS) --target unit_tests
	cd $(ASAN_BUILD) && ctest --output-on-failure -L unit -j $(JOBS)

# Each libFuzzer target of tests/fuzz (clang-14) for FUZZ_SECONDS on its corpus; a crash's input
# is kept in FUZZ_BUILD/crashes/<target>/ (`make test` runs the same for 10 s each).
fuzz: deps ## every fuzz target for FUZZ_SECONDS (300) seconds, clang's libFuzzer and sanitizers
	FUZZ_BUILD=$(abspath $(FUZZ_BUILD)) JOBS=$(JOBS) bash scripts/fuzz.sh $(FUZZ_SECONDS)

bench: build ## every benchmark once, results in BUILD/bench-results/
	bash scripts/run-benchmarks.sh $(BUILD)

# The server for SOAK_SECONDS with stream and event clients coming and going and the status
# polled: passes when its resident memory is flat after the first minute and its file
# descriptors come back (scripts/soak.py says how each is judged); samples in BUILD/soak/soak.csv.
soak: ## the server soaked with clients coming and going for SOAK_SECONDS (600): memory and fds
	bash scripts/install-deps.sh --build-only
	cmake -S . -B $(BUILD) $(CMAKE_FLAGS)
	cmake --build $(BUILD) -j $(JOBS) --target vergence-server
	python3 scripts/soak.py --server $(BUILD)/vergence-server --seconds $(SOAK_SECONDS) --csv $(BUILD)/soak/soak.csv

# The seed's depth protocol in full (18 distances x 5 samples; geometric, gradual and pursuit;
# 100 and 250 mm; the ideal and the seed-like simulated head) and issue 11's moving targets for
# every automatic mode (the controller factory's, pursuit among them), then both again on
# cameras 0, 50 and 150 ms late that stamp only arrivals (the loop learns the latency); tables
# on stdout, CSV, JSON and SVG under $(BUILD)/experiments/.
EXPERIMENT_CONFIG ?= config/seed-100mm.json
experiment: build ## the depth experiment and the moving targets in full, in BUILD/experiments/
	$(BUILD)/vergence-experiment --config $(EXPERIMENT_CONFIG) --mode geometric,gradual,pursuit \
	  --baseline 100,250 --profile ideal,seed-like --samples 5 --out $(BUILD)/experiments/depth
	$(BUILD)/vergence-experiment --config $(EXPERIMENT_CONFIG) --protocol moving \
	  --profile ideal,seed-like --out $(BUILD)/experiments/moving
	$(BUILD)/vergence-experiment --config $(EXPERIMENT_CONFIG) --protocol moving \
	  --profile seed-like --latency 0,50,150 --out $(BUILD)/experiments/moving-latency
	$(BUILD)/vergence-experiment --config $(EXPERIMENT_CONFIG) --mode geometric,gradual \
	  --profile seed-like --latency 0,50,150 --distances 30,60,100,150 --samples 2 \
	  --calibrate 30,60,100,150 --out $(BUILD)/experiments/depth-latency

# The container image (docker/Dockerfile) with Docker, or podman when no Docker daemon answers.
# vergence:latest is the lean one (V4L2 and http:// MJPEG cameras); vergence:videoio adds
# OpenCV's videoio for rtsp://, https:// and video-file cameras (~314 MB more).
image: ## build the lean container image vergence:latest (docker or podman)
	bash scripts/build-image.sh

image-videoio: ## build the container image with videoio (rtsp, files) as vergence:videoio
	bash scripts/build-image.sh --videoio

# The image built for real and its server run from the image's root (tests/deploy/test_image.py):
# minutes, and apt inside the build needs a Debian mirror, so it is not part of `make test`.
# The lean image; `make test-image VIDEOIO=ON` the one with videoio.
test-image: ## build the image with podman and run its server from the image's root
	bash scripts/install-deps.sh --image
	mkdir -p $(BUILD)
	python3 tests/deploy/run.py test_image $(abspath $(BUILD)) $(if $(filter ON,$(VIDEOIO)),--videoio)

clean: ## remove the build folders
	rm -rf $(BUILD) $(ASAN_BUILD) $(FUZZ_BUILD)
