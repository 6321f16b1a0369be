# md2tool: the two set-up commands are `make demo` and `make test` (see README.md).
# Each installs the Debian packages that are missing (scripts/install-deps.sh), then builds.

BUILD ?= build
JOBS ?= $(shell nproc 2>/dev/null || echo 2)
# WERROR=1 (as CI sets) turns compiler warnings into errors.
WERROR ?= 0
CMAKE_FLAGS ?=
CMAKE_ARGS = -S . -B $(BUILD) -DMD2_WERROR=$(if $(filter 1,$(WERROR)),ON,OFF) $(CMAKE_FLAGS)
MD2TOOL = $(BUILD)/tools/md2tool
DEMO = $(BUILD)/demo

.PHONY: all deps deps-test configure build demo test docs clean

all: build

deps:
	@scripts/install-deps.sh build

deps-test:
	@scripts/install-deps.sh test

configure:
	@cmake $(CMAKE_ARGS) >$(BUILD).configure.log 2>&1 || { cat $(BUILD).configure.log; exit 1; }

build: deps configure
	@cmake --build $(BUILD) -j $(JOBS)

# The main job on the project's own sample model.
demo: build
	@$(MD2TOOL) make-sample -o $(DEMO)
	@$(MD2TOOL) info $(DEMO)/sample.md2

test: deps-test configure
	@cmake --build $(BUILD) -j $(JOBS)
	@cd $(BUILD) && ctest --output-on-failure -j $(JOBS)

# Regenerates the generated documentation (a test fails when it is stale).
docs: build
	@$(BUILD)/tools/md2-gen-docs > docs/diagnostics.md
	@echo "wrote docs/diagnostics.md"

clean:
	rm -rf $(BUILD) $(BUILD).configure.log
