# Thin wrapper over CMake: every target installs missing Debian packages first.
.PHONY: deps configure build test report sanitize bench clean

JOBS ?= $(shell nproc)

deps:
	@bash cmake/install-deps.sh

configure: deps
	@cmake --preset release >/dev/null

build: configure
	@cmake --build --preset release -j $(JOBS)

test: build
	@ctest --preset release -j $(JOBS)

report: build
	@bash bench/report.sh

sanitize: deps
	@cmake --preset asan >/dev/null
	@cmake --build --preset asan -j $(JOBS)
	@ctest --preset asan -j $(JOBS)

bench: build
	@bash bench/run.sh

clean:
	@rm -rf build build-asan report
