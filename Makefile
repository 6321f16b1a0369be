# md2tool: the two set-up commands are `make demo` and `make test` (see README.md).
# Each installs the Debian packages that are missing (scripts/install-deps.sh), then builds.

BUILD ?= build
JOBS ?= $(shell nproc 2>/dev/null || echo 2)
# WERROR=1 (as CI sets) turns compiler warnings into errors.
WERROR ?= 0
CMAKE_FLAGS ?=
# Release at -O2 without debug information (see CMakeLists.txt), also in a build folder that an
# older md2tool configured otherwise.
CMAKE_ARGS = -S . -B $(BUILD) -DMD2_WERROR=$(if $(filter 1,$(WERROR)),ON,OFF) -DCMAKE_BUILD_TYPE=Release \
             -DCMAKE_CXX_FLAGS_RELEASE="-O2 -DNDEBUG" $(CMAKE_FLAGS)
MD2TOOL = $(BUILD)/tools/md2tool
# npm packages used only by tests, kept inside the build tree.
NPM_DIR = $(BUILD)/npm
NPM_STAMP = $(NPM_DIR)/node_modules/.md2tool-installed
DEMO = $(BUILD)/demo

# One clang build with AddressSanitizer + UndefinedBehaviorSanitizer and libFuzzer's coverage
# (-fsanitize=fuzzer-no-link) serves both the sanitizer run of the test suite and the fuzz
# targets (both part of `make test`): one sanitizer build instead of two.
# It is built at -O1 with line tables only (what sanitizer reports need), ASan's advice, and
# faster to compile than -O2 -g.
FUZZ_BUILD ?= build-fuzz
FUZZ_CMAKE_ARGS = -S . -B $(FUZZ_BUILD) -DMD2_FUZZ=ON -DMD2_SANITIZE=address,undefined -DCMAKE_BUILD_TYPE=Release \
                  -DCMAKE_CXX_FLAGS_RELEASE="-O1 -gline-tables-only -DNDEBUG" $(CMAKE_FLAGS)
FUZZ_SECONDS ?= 60
# make fuzz FUZZ_TARGETS=md2 FUZZ_RUNS=10000000: one target, stopped after that many executions.
FUZZ_TARGETS ?= md2 image clips pak gltf oiio
FUZZ_RUNS ?=
FUZZ_LIMIT = $(if $(FUZZ_RUNS),-runs=$(FUZZ_RUNS),-max_total_time=$(FUZZ_SECONDS))
SMOKE_RUNS ?= 6000
LSAN = LSAN_OPTIONS=suppressions=$(CURDIR)/tests/lsan.supp:print_suppressions=0 \
       UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 ASAN_OPTIONS=detect_leaks=1

# The formatter of .clang-format: clang-format 14 (Debian 12's), as other versions format
# differently. Every tracked C++ file is formatted (make format) and checked (make format-check).
CLANG_FORMAT ?= $(shell command -v clang-format-14 || command -v clang-format)
FORMAT_FILES = $(shell git ls-files '*.cpp' '*.hpp' '*.h' 2>/dev/null || find bench fuzz lib tests tools -name '*.[ch]pp')

.PHONY: all deps deps-test configure build demo test test-unit test-asan fuzz fuzz-build fuzz-smoke docs clean npm bench install deb format format-check

all: build

# The targets here are steps in order (install, configure, build, run); the compiling inside
# each is already parallel (cmake --build -j $(JOBS)). `make -j2 build` must not configure
# before the packages are installed, nor run two apt-gets at once.
.NOTPARALLEL:

deps:
	@scripts/install-deps.sh build

deps-test:
	@scripts/install-deps.sh test

configure:
	@cmake $(CMAKE_ARGS) >$(BUILD).configure.log 2>&1 || { cat $(BUILD).configure.log; exit 1; }

build: deps configure
	@cmake --build $(BUILD) -j $(JOBS)

# The main job on the project's own sample model. It runs md2tool alone, so it builds md2tool
# alone (not the tests, benchmarks and fuzz seeds `make build` and `make test` build).
demo: deps configure
	@cmake --build $(BUILD) -j $(JOBS) --target md2tool
	@$(MD2TOOL) make-sample -o $(DEMO)
	@$(MD2TOOL) info $(DEMO)/sample.md2
	@$(MD2TOOL) convert -v $(DEMO)/sample.md2 -o $(DEMO)/sample.glb
	@$(MD2TOOL) convert -v $(DEMO)/sample.md2 -o $(DEMO)/sample_meshopt.glb --compress meshopt
	@$(MD2TOOL) bake-frames -v $(DEMO)/sample.md2 --rate 30 --out-dir $(DEMO)/obj
	@$(MD2TOOL) render-thumbnail -v $(DEMO)/sample.md2 -o $(DEMO)/sample.png
	@$(MD2TOOL) render-thumbnail -v $(DEMO)/sample.md2 --clip run --sheet -o $(DEMO)/sample_run_sheet.png --size 128
	@$(MD2TOOL) make-sample --player -o $(DEMO)
	@$(MD2TOOL) convert -v $(DEMO)/players/robot -o $(DEMO)/robot.glb
	@$(MD2TOOL) render-thumbnail -v $(DEMO)/players/robot --sheet --variants -o $(DEMO)/robot_variants.png --size 128

npm: $(NPM_STAMP)

$(NPM_STAMP): tests/clients/package.json
	@mkdir -p $(NPM_DIR)
	@cp tests/clients/package.json $(NPM_DIR)/package.json
	@cd $(NPM_DIR) && npm install --no-audit --no-fund --loglevel=error >/dev/null
	@touch $@

# Everything CI runs: the format and layout checks (seconds), a fuzz smoke, the suite under ASan + UBSan,
# then the suite and the real clients (last, so the run ends on ctest's summary).
test: format-check fuzz-smoke test-asan test-unit

format: deps-test
	@$(CLANG_FORMAT) -i $(FORMAT_FILES)

format-check: deps-test
	@$(CLANG_FORMAT) --dry-run --Werror $(FORMAT_FILES) || { echo "format-check: run 'make format'"; exit 1; }
	@cmake -DSOURCE_DIR=$(CURDIR) -P cmake/check_layout.cmake

# The GoogleTest suite runs as one process per core (scripts/test-shards.sh): ctest would start
# one process per test, and each start loads OpenImageIO's 261 libraries (half a second).
# ctest runs the rest (clients, man pages, completions, install): the tests whose names start
# in lower case. `ctest` alone still runs every test one by one.
test-unit: deps-test configure
	@$(MAKE) --no-print-directory npm
	@cmake --build $(BUILD) -j $(JOBS)
	@cd $(BUILD) && $(SHARDS) shards ./tests/md2_tests --gtest_brief=1
	@cd $(BUILD) && ctest --output-on-failure -j $(JOBS) -E '^[A-Z]'

# The GoogleTest suite built with AddressSanitizer and UndefinedBehaviorSanitizer. Leak checking
# is on everywhere except the render tests: Mesa's llvmpipe leaks at exit from code it compiled
# at run time, which no suppression by library can name (tests/lsan.supp covers the rest).
# Tests whose processes load Mesa or OpenImageIO run without leak checking: both keep
# allocations until exit, and the libraries they pull in (OpenVDB, TBB, LLVM) are unmapped before
# LeakSanitizer reports, so their frames cannot be suppressed by name (tests/lsan.supp).
# The suite runs as $(JOBS) shards side by side (scripts/test-shards.sh): one process alone
# would leave every core but one idle.
NO_LEAK_CHECK = Render*:ImageIo*:DocImages*:VatFiles*
SHARDS = $(CURDIR)/scripts/test-shards.sh $(JOBS)
# The sanitizer passes in 4 slices a core, handed out as workers free up (their tests' times differ
# by minutes; gtest's every-Nth-test shards left one core idle for a minute).
ASAN_SHARDS = SHARD_SLICES=$$(( 4 * $(JOBS) )) $(SHARDS)
test-asan: fuzz-build
	@cmake --build $(FUZZ_BUILD) -j $(JOBS) --target md2_tests md2tool
	@cd $(FUZZ_BUILD) && { $(LSAN) ASAN_OPTIONS=detect_leaks=0 $(ASAN_SHARDS) shards/no-leaks ./tests/md2_tests \
	    --gtest_brief=1 --gtest_filter='$(NO_LEAK_CHECK)' & no_leaks=$$!; \
	  $(LSAN) $(ASAN_SHARDS) shards/leaks ./tests/md2_tests --gtest_brief=1 --gtest_filter='-$(NO_LEAK_CHECK)'; \
	  leaks=$$?; wait $$no_leaks && [ $$leaks -eq 0 ]; }

fuzz-build: deps-test
	@CXX=clang++ cmake $(FUZZ_CMAKE_ARGS) >$(FUZZ_BUILD).configure.log 2>&1 || { cat $(FUZZ_BUILD).configure.log; exit 1; }
	@cmake --build $(FUZZ_BUILD) -j $(JOBS) --target fuzz_md2 fuzz_image fuzz_clips fuzz_pak fuzz_gltf fuzz_oiio md2-fuzz-seeds
	@$(FUZZ_BUILD)/fuzz/md2-fuzz-seeds $(FUZZ_BUILD)/seeds

# Runs every fuzz target for FUZZ_SECONDS (make fuzz FUZZ_SECONDS=600) or FUZZ_RUNS executions
# from a random seed, starting from the corpus kept in fuzz/corpus/<target> (what past runs
# grew), the seeds and the regressions; what it adds is merged back into fuzz/corpus/<target>,
# minimised (libFuzzer -merge=1), so the next run starts where this one stopped. A crash, leak or
# sanitizer report fails it and leaves the input as $(FUZZ_BUILD)/crash-* (and prints it in
# base64 when it is small, so a CI log carries it). Copy such an input into
# fuzz/regressions/<target>/ once it is fixed.
FUZZ_REPORT = { tail -40 $(FUZZ_BUILD)/fuzz_$$t.log; for c in $(FUZZ_BUILD)/crash-* $(FUZZ_BUILD)/leak-*; do \
	  [ -f "$$c" ] && [ $$(stat -c %s "$$c") -le 8192 ] && { echo "$$c (base64):"; base64 -w 100 "$$c"; }; done; exit 1; }
FUZZ_MERGE = rm -rf $(FUZZ_BUILD)/merged/$$t && mkdir -p $(FUZZ_BUILD)/merged/$$t && \
	  (cd $(FUZZ_BUILD) && ./fuzz/fuzz_$$t -merge=1 -max_len=65536 merged/$$t $(CURDIR)/fuzz/corpus/$$t corpus/$$t >merge_$$t.log 2>&1) && \
	  rm -rf fuzz/corpus/$$t && mv $(FUZZ_BUILD)/merged/$$t fuzz/corpus/$$t && echo "fuzz/corpus/$$t: $$(ls fuzz/corpus/$$t | wc -l) inputs"
fuzz: fuzz-build
	@for t in $(FUZZ_TARGETS); do \
	  rm -rf $(FUZZ_BUILD)/corpus/$$t; mkdir -p $(FUZZ_BUILD)/corpus/$$t fuzz/corpus/$$t; \
	  echo "fuzz_$$t: $(FUZZ_LIMIT)"; \
	  (cd $(FUZZ_BUILD) && ./fuzz/fuzz_$$t $(FUZZ_LIMIT) -max_len=65536 -dict=$(CURDIR)/fuzz/md2.dict \
	     -print_final_stats=1 corpus/$$t $(CURDIR)/fuzz/corpus/$$t seeds/$$t $(CURDIR)/fuzz/regressions/$$t >fuzz_$$t.log 2>&1) || $(FUZZ_REPORT); \
	  grep -E "stat::number_of_executed_units|stat::average_exec_per_sec|cov:" $(FUZZ_BUILD)/fuzz_$$t.log | tail -3; \
	  $(FUZZ_MERGE) || { tail -20 $(FUZZ_BUILD)/merge_$$t.log; exit 1; }; \
	done

# The smoke run in make test is deterministic: it replays every input in fuzz/regressions (past
# finds), the kept corpus and the seeds, then runs SMOKE_RUNS mutations from a fixed seed, so
# the same commit gives the same verdict on every machine. Exploration belongs to make fuzz.
fuzz-smoke: fuzz-build
	@for t in md2 image clips pak gltf oiio; do \
	  rm -rf $(FUZZ_BUILD)/smoke/$$t; mkdir -p $(FUZZ_BUILD)/smoke/$$t; \
	  echo "fuzz_$$t: regressions, kept corpus, seeds and $(SMOKE_RUNS) runs from seed 1"; \
	  (cd $(FUZZ_BUILD) && ./fuzz/fuzz_$$t -seed=1 -runs=$(SMOKE_RUNS) -max_len=65536 -dict=$(CURDIR)/fuzz/md2.dict \
	     -print_final_stats=1 smoke/$$t $$([ -d $(CURDIR)/fuzz/corpus/$$t ] && echo $(CURDIR)/fuzz/corpus/$$t) seeds/$$t $(CURDIR)/fuzz/regressions/$$t >fuzz_$$t.log 2>&1) || $(FUZZ_REPORT); \
	  grep -E "stat::number_of_executed_units" $(FUZZ_BUILD)/fuzz_$$t.log | tail -1; \
	done

# Benchmarks against the peers, written to docs/performance.md (not part of make test).
bench: build
	@bench/run.sh

# make install [PREFIX=/usr/local] [DESTDIR=]: md2tool, its man pages and shell completions,
# share/doc/md2tool, libmd2 (shared and static), md2/md2.hpp, the CMake package
# (find_package(md2tool)) and md2.pc, through CMake's install rules.
PREFIX ?= /usr/local
install: deps
	@cmake $(CMAKE_ARGS) -DCMAKE_INSTALL_PREFIX=$(PREFIX) -DMD2_DEBIAN_DOCS=OFF >$(BUILD).configure.log 2>&1 || { cat $(BUILD).configure.log; exit 1; }
	@cmake --build $(BUILD) -j $(JOBS)
	@DESTDIR="$(DESTDIR)" cmake --install $(BUILD)

# make deb: $(BUILD)/md2tool_*.deb, libmd2-*_*.deb and libmd2-dev_*.deb through CPack
# (dependencies from dpkg-shlibdeps), then lintian over them (fails on an error).
deb:
	@scripts/install-deps.sh deb
	@cmake $(CMAKE_ARGS) -DCMAKE_INSTALL_PREFIX=/usr -DMD2_DEBIAN_DOCS=ON >$(BUILD).configure.log 2>&1 || { cat $(BUILD).configure.log; exit 1; }
	@cmake --build $(BUILD) -j $(JOBS)
	@rm -f $(BUILD)/*.deb
	@cd $(BUILD) && cpack -G DEB >cpack.log 2>&1 || { cat cpack.log; exit 1; }
	@ls -1 $(BUILD)/*.deb
	@lintian --fail-on error $(BUILD)/*.deb

# Regenerates the generated documentation: docs/diagnostics.md, the engine rule tables in
# docs/md2-format.md, the man pages (docs/man/*.1),
# the shell completions (completions/*) and the pictures (docs/images/, drawn by md2tool); a test
# fails when one is stale.
# The README's screenshot of a catalog index is taken by the test browser (Debian's chromium).
docs: deps-test build $(NPM_STAMP)
	@$(BUILD)/tools/md2-gen-docs > docs/diagnostics.md
	@$(BUILD)/tools/md2-gen-docs --engine-rules docs/md2-format.md
	@echo "wrote docs/diagnostics.md, the engine rules in docs/md2-format.md"
	@$(BUILD)/tools/md2-gen-cli-docs $(CURDIR)
	@$(BUILD)/tools/md2-gen-doc-images $(CURDIR)
	@node tests/clients/catalog_screenshot.mjs $(NPM_DIR)/node_modules $(MD2TOOL) docs/images/catalog_index.png

clean:
	rm -rf $(BUILD) $(FUZZ_BUILD) build-asan *.configure.log
