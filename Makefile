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
	@cmake --preset libfuzzer >/dev/null
	@cmake --build --preset libfuzzer -j $(JOBS)
	@mkdir -p build-fuzz/corpus
	@./build-fuzz/bin/polyhit_libfuzzer -max_total_time=30 -rss_limit_mb=4096 -print_final_stats=1 \
	  -artifact_prefix=build-fuzz/ build-fuzz/corpus tests/libfuzzer/corpus \
	  > build-fuzz/libfuzzer.log 2>&1; status=$$?; tail -4 build-fuzz/libfuzzer.log; exit $$status

bench: build
	@bash bench/run.sh

clean:
	@rm -rf build build-asan build-fuzz report
