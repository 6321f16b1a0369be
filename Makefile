# md2tool: the two set-up commands are `make demo` and `make test` (see README.md).
# Each installs the Debian packages that are missing (scripts/install-deps.sh), then builds.

BUILD ?= build
JOBS ?= $(shell nproc 2>/dev/null || echo 2)
# WERROR=1 (as CI sets) turns compiler warnings into errors.
WERROR ?= 0
CMAKE_FLAGS ?=
CMAKE_ARGS = -S . -B $(BUILD) -DMD2_WERROR=$(if $(filter 1,$(WERROR)),ON,OFF) $(CMAKE_FLAGS)
MD2TOOL = $(BUILD)/tools/md2tool
# npm packages used only by tests, kept inside the build tree.
NPM_DIR = $(BUILD)/npm
NPM_STAMP = $(NPM_DIR)/node_modules/.md2tool-installed
DEMO = $(BUILD)/demo

.PHONY: all deps deps-test configure build demo test docs clean npm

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
	@$(MD2TOOL) convert -v $(DEMO)/sample.md2 -o $(DEMO)/sample.glb
	@$(MD2TOOL) bake-frames -v $(DEMO)/sample.md2 --rate 30 --out-dir $(DEMO)/obj
	@$(MD2TOOL) render-thumbnail -v $(DEMO)/sample.md2 -o $(DEMO)/sample.png
	@$(MD2TOOL) render-thumbnail -v $(DEMO)/sample.md2 --clip run --sheet -o $(DEMO)/sample_run_sheet.png --size 128

npm: $(NPM_STAMP)

$(NPM_STAMP): tests/clients/package.json
	@mkdir -p $(NPM_DIR)
	@cp tests/clients/package.json $(NPM_DIR)/package.json
	@cd $(NPM_DIR) && npm install --no-audit --no-fund --loglevel=error >/dev/null
	@touch $@

test: deps-test configure
	@$(MAKE) --no-print-directory npm
	@cmake --build $(BUILD) -j $(JOBS)
	@cd $(BUILD) && ctest --output-on-failure -j $(JOBS)

# Regenerates the generated documentation (a test fails when it is stale).
docs: build
	@$(BUILD)/tools/md2-gen-docs > docs/diagnostics.md
	@echo "wrote docs/diagnostics.md"

clean:
	rm -rf $(BUILD) $(BUILD).configure.log
