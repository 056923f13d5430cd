#!/usr/bin/env bash
# Install what halfcar's build and tests need; skip what is already there.
#
#   scripts/setup.sh            everything (what `make setup` / `make test` run)
#   scripts/setup.sh wasm       only the Rust -> wasm tool chain (`make build`, `make serve`)
#   scripts/setup.sh npm        only the npm packages (`make dist` bundles with Rollup)
#   scripts/setup.sh lint       only what `make lint` needs (wasm target, npm packages)
#   scripts/setup.sh --dry-run  say what would be installed, install nothing
#
# Idempotent: on a machine where everything is present it only checks and
# takes a few seconds. It never downloads prebuilt binaries from outside the
# package registries: wasm-pack and wasm-bindgen-cli come from crates.io
# (`cargo install`), Chromium from Debian, ESLint, Rollup and playwright-core
# from npm.
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$ROOT"
export PATH="$HOME/.cargo/bin:$PATH"

WASM_TARGET=wasm32-unknown-unknown
WASM_PACK_VERSION=0.15.1      # installed when wasm-pack is missing

what=all
dry=0
for arg in "$@"; do
  case "$arg" in
    all | wasm | npm | lint) what="$arg" ;;
    --dry-run | -n) dry=1 ;;
    -h | --help) sed -n '2,14p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "setup: unknown argument '$arg' (try --help)" >&2; exit 2 ;;
  esac
done

log() { echo "setup: $*"; }
die() { echo "setup: error: $*" >&2; exit 1; }
# run CMD...: print it, and run it unless --dry-run
run() {
  echo "setup: + $*"
  if [ "$dry" = 0 ]; then "$@"; fi
}

# --- npm packages (package.json at the root: ESLint, Rollup as
# @rollup/wasm-node, playwright-core; no native binaries, no browser
# download) --------------------------------------------------------------------
npm_packages() {
  command -v node >/dev/null || die "'node' is not on PATH (Node.js 20+ is needed for make dist, the lint and the tests)"
  command -v npm >/dev/null || die "'npm' is not on PATH"
  local stamp=node_modules/.package-lock.json   # npm's own record of node_modules
  if [ -f "$stamp" ] && [ "$stamp" -nt package.json ] && [ "$stamp" -nt package-lock.json ]; then
    log "npm packages: present"
  else
    run npm ci --no-audit --no-fund --loglevel=error
    if [ "$dry" = 0 ]; then touch "$stamp"; fi
  fi
}

if [ "$what" = npm ]; then
  npm_packages
  log "done (npm packages)"
  exit 0
fi

for tool in cargo rustup python3; do
  command -v "$tool" >/dev/null || die "'$tool' is not on PATH (install Rust with rustup, and Python 3.11+)"
done

# --- Rust: wasm target ------------------------------------------------------
if rustup target list --installed | grep -qx "$WASM_TARGET"; then
  log "rust target $WASM_TARGET: present"
else
  run rustup target add "$WASM_TARGET"
fi

if [ "$what" = lint ]; then
  npm_packages
  log "done (lint)"
  exit 0
fi

# --- wasm-pack ----------------------------------------------------------------
if command -v wasm-pack >/dev/null; then
  log "wasm-pack: present ($(wasm-pack --version))"
else
  run cargo install wasm-pack --version "=$WASM_PACK_VERSION" --locked
fi

# --- wasm-bindgen CLI, at exactly the version in Cargo.lock --------------------
# wasm-pack refuses a wasm-bindgen CLI that differs from the crate's
# wasm-bindgen, and would otherwise try to download one from GitHub.
if [ ! -f Cargo.lock ] && [ -f Cargo.toml ]; then
  run cargo generate-lockfile
fi
bindgen_version=""
if [ -f Cargo.lock ]; then
  bindgen_version="$(python3 - <<'EOF'
import tomllib
with open("Cargo.lock", "rb") as f:
    pkgs = tomllib.load(f).get("package", [])
print(next((p["version"] for p in pkgs if p.get("name") == "wasm-bindgen"), ""))
EOF
)"
fi
if [ -z "$bindgen_version" ]; then
  log "wasm-bindgen CLI: skipped (no wasm-bindgen in Cargo.lock yet)"
else
  have="$( (wasm-bindgen --version 2>/dev/null || true) | awk '{print $2}')"
  if [ "$have" = "$bindgen_version" ] && command -v wasm-bindgen-test-runner >/dev/null; then
    log "wasm-bindgen CLI $bindgen_version: present"
  else
    log "wasm-bindgen CLI: have '${have:-none}', need $bindgen_version (cargo install takes ~10 min)"
    # --locked first (reproducible); its lock file can name a crate version
    # the registry no longer serves (0.2.130 pins a yanked webpki-roots), so
    # fall back to a fresh resolution of the same pinned CLI version.
    if ! run cargo install wasm-bindgen-cli --version "=$bindgen_version" --locked --force; then
      log "wasm-bindgen CLI: --locked install failed; retrying with a fresh dependency resolution"
      run cargo install wasm-bindgen-cli --version "=$bindgen_version" --force
    fi
  fi
fi

# --- Python-Markdown, which renders docs/validation*.md into www/ -------------
if python3 -c "import markdown" 2>/dev/null; then
  log "python markdown: present"
else
  run python3 -m pip install --quiet --disable-pip-version-check "markdown==3.11.4"
fi

if [ "$what" = wasm ]; then
  log "done (wasm tool chain)"
  exit 0
fi

# --- Chromium + ChromeDriver (Debian), for the browser tests ------------------
# and poppler-utils (pdftoppm, pdfinfo, pdftotext): the report test checks
# the printed PDF's pages.
if [ -x /usr/bin/chromium ] && [ -x /usr/bin/chromedriver ] && command -v pdftoppm >/dev/null; then
  log "chromium + chromedriver + poppler-utils: present"
elif [ "$(id -u)" = 0 ]; then
  export DEBIAN_FRONTEND=noninteractive
  run apt-get update -qq
  run apt-get install -y -qq chromium chromium-driver poppler-utils
else
  log "chromium or poppler-utils is missing and this is not root: run"
  log "    sudo apt-get update && sudo apt-get install -y chromium chromium-driver poppler-utils"
  log "  (the browser tests are skipped or fail without it)"
fi

npm_packages

log "done"
