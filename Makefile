# Thin wrapper so a fresh Debian 12 machine needs one command per job (README.md).
BUILD ?= build
JOBS ?= $(shell nproc)
CMAKE_FLAGS ?= -DCMAKE_BUILD_TYPE=RelWithDebInfo

.PHONY: deps build test paper bench bench-scenarios clean

deps:
	bash scripts/install-deps.sh

build: deps
	cmake -S . -B $(BUILD) $(CMAKE_FLAGS)
	cmake --build $(BUILD) -j $(JOBS)

test: build
	ctest --test-dir $(BUILD) --output-on-failure -j $(JOBS) --timeout 600

paper: build
	bash scripts/paper.sh $(BUILD)

bench: build
	bash bench/run_kernels.sh $(BUILD)

bench-scenarios: build
	bash bench/scenarios/run.sh $(BUILD)

clean:
	rm -rf $(BUILD)
