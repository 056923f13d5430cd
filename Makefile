# halfcar: the project's single entry point.
#
#   make serve    build the calculator and serve it (dist/site/) on http://127.0.0.1:8080/
#   make test     install what is missing, then run every test suite
#
# Other targets: setup, lint, build, dist, bench, clean, distclean, and the single
# test stages test-native, test-js, test-wasm, test-e2e (these assume setup/build ran).

SHELL := /bin/bash
.SHELLFLAGS := -eu -o pipefail -c
.DEFAULT_GOAL := help

# cargo-installed tools (wasm-pack, wasm-bindgen) live here.
export PATH := $(HOME)/.cargo/bin:$(PATH)
# For the e2e tests: Debian's Chromium, driven by playwright-core.
export CHROMIUM_PATH ?= /usr/bin/chromium

PYTHON ?= python3
CARGO  ?= cargo
E2E_DIR := tests/e2e
# The e2e test files, if any (node_modules excluded).
E2E_TESTS = $(shell find $(E2E_DIR) -name node_modules -prune -o -name '*.test.mjs' -print 2>/dev/null | sort)

.PHONY: audit help setup setup-wasm setup-npm setup-lint lint build dist serve test test-native test-js test-wasm test-e2e bench clean distclean

help:
	@sed -n '3,7p' Makefile | sed 's/^# \{0,1\}//'

## set-up ---------------------------------------------------------------------

setup:            # everything: wasm tool chain, Chromium, npm packages
	bash scripts/setup.sh

setup-wasm:       # only what the wasm build needs
	bash scripts/setup.sh wasm

setup-npm:        # only the npm packages (`make dist` bundles the page with Rollup)
	bash scripts/setup.sh npm

setup-lint:       # only what `make lint` needs (the wasm target, the npm packages)
	bash scripts/setup.sh lint

## lint (the first stage of `make test`) ---------------------------------------

lint: setup-lint  # formatting, clippy native and wasm32, MSRV, ESLint, Python syntax
	$(CARGO) fmt --check
	$(CARGO) clippy --all-targets --locked -- -D warnings
	$(CARGO) clippy --all-targets --locked --target wasm32-unknown-unknown -- -D warnings
	$(PYTHON) scripts/check_msrv.py
	npx --no-install eslint --max-warnings 0
	$(PYTHON) -m py_compile scripts/*.py bench/*.py tools/reference/*.py

## build and serve -------------------------------------------------------------

build: setup-wasm setup-npm # wasm-pack builds from wasm-pack.toml -> www/ (the unbundled site) and dist/site/ (served: bundled)
	$(PYTHON) scripts/build_docs.py
	$(PYTHON) scripts/build.py

dist: setup-npm build  # dist/halfcar.html: the whole calculator in one file (opens from file://, offline)
	$(PYTHON) scripts/build_dist.py

serve: build      # the bundled site: one app bundle, one worker bundle, one stylesheet, the wasm
	$(PYTHON) scripts/serve.py --root dist/site

## tests (in order, stopping at the first failure) --------------------------------

test: setup
	@$(MAKE) --no-print-directory lint
	@$(MAKE) --no-print-directory test-native
	@$(MAKE) --no-print-directory test-js
	@$(MAKE) --no-print-directory test-wasm
	@$(MAKE) --no-print-directory dist
	@$(MAKE) --no-print-directory test-e2e

test-native:      # unit + integration tests, native
	$(CARGO) test --release

test-js:          # node --test on tests/js/*.test.mjs: the page's modules without a browser
	node --test tests/js/*.test.mjs

test-wasm:        # wasm-pack test --node --release, as set in wasm-pack.toml [test]
	$(PYTHON) scripts/build.py --wasm-test

test-e2e:         # node --test on tests/e2e/*.test.mjs against the built www/
	@if [ -z "$(E2E_TESTS)" ]; then \
	  echo "test-e2e: no $(E2E_DIR)/*.test.mjs files yet, skipping"; \
	else \
	  echo "+ node --test $(E2E_TESTS)"; \
	  node --test $(E2E_TESTS); \
	fi

## benchmarks --------------------------------------------------------------------

bench: build       # criterion, CLI, wasm in Node, headless-browser workers and the NumPy baseline: one table
	$(CARGO) build --release
	@$(PYTHON) -c "import numpy, scipy" 2>/dev/null || $(PYTHON) -m pip install --quiet numpy scipy
	$(PYTHON) bench/run.py

## cleaning ----------------------------------------------------------------------

clean:
	$(CARGO) clean
	rm -rf www/pkg dist $(E2E_DIR)/artifacts

distclean: clean  # also the npm packages
	rm -rf node_modules

## dependency audit (not part of `make test`) -----------------------------------

audit:            # licences, bans and sources of every crate (cargo-deny, installed if missing)
	@command -v cargo-deny >/dev/null || $(CARGO) install cargo-deny --locked
	cargo deny --offline check licenses bans sources
