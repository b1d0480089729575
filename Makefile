# Thin wrapper over CMake: every target installs missing Debian packages first.
.PHONY: deps configure build test report sanitize tsan coverage bench readme clean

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

sanitize:
	@bash cmake/install-deps.sh clang
	@cmake --preset asan >/dev/null
	@cmake --build --preset asan -j $(JOBS)
	@ctest --preset asan -j $(JOBS)
	@cmake --preset libfuzzer >/dev/null
	@cmake --build --preset libfuzzer -j $(JOBS)
	@mkdir -p build-fuzz/corpus
	@./build-fuzz/bin/polyhit_libfuzzer -max_total_time=30 -rss_limit_mb=4096 -print_final_stats=1 \
	  -artifact_prefix=build-fuzz/ build-fuzz/corpus tests/libfuzzer/corpus \
	  > build-fuzz/libfuzzer.log 2>&1; status=$$?; tail -4 build-fuzz/libfuzzer.log; exit $$status

# ThreadSanitizer over the thread-safety tests (concurrent first use and queries, every
# layout and scene model).
tsan:
	@bash cmake/install-deps.sh clang
	@cmake --preset tsan >/dev/null
	@cmake --build --preset tsan -j $(JOBS)
	@ctest --preset tsan

# Line and branch coverage of kernels/ and reference/ over the whole test suite (gcov,
# merged over the per-ISA translation units by gcovr); fails if kernels/ is under 97%.
coverage:
	@bash cmake/install-deps.sh gcovr
	@cmake --preset coverage >/dev/null
	@cmake --build --preset coverage -j $(JOBS)
	@find build-coverage -name '*.gcda' -delete
	@ctest --preset coverage -j $(JOBS); status=$$?; \
	  bash cmake/coverage.sh build-coverage report/coverage && exit $$status

bench: build
	@bash bench/run.sh

# Rewrites the README's generated tables (bench/readme_tables.py) from the last
# runs they name: those kept in bench/results/ (bench/keep_run.py), build/bench.json, report/data/.
readme:
	@/usr/bin/python3 bench/readme_tables.py README.md

clean:
	@rm -rf build build-asan build-fuzz build-tsan build-coverage report
