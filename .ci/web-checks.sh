#!/usr/bin/env bash
# The browser build, called from .ci/run after the plain tests: `crates/viewer/web/build`
# writes the static site, then headless Chromium drives it (crates/viewer/web/test/run.mjs):
# no console errors, the first frame within 5 s, Fracture mode's pattern changes with the
# branch-angle slider, Blast mode simulates the default window to the bytes of the native
# bake (its time printed) and its timeline plays. Screenshots of each step are kept in
# target/viewer-ci/web/ (CI artifacts).
set -euo pipefail
cd "$(dirname "$0")/.."
start=$SECONDS
step() { echo; echo "=== [web $((SECONDS - start))s] $*"; }

SUDO=""
if [ "$(id -u)" != 0 ] && command -v sudo >/dev/null; then SUDO=sudo; fi

step "system packages: Chromium (headless, WebGL2 on SwiftShader)"
if command -v apt-get >/dev/null && ! command -v chromium >/dev/null; then
  $SUDO env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends chromium >/dev/null
fi

# .ci/run builds the site in the background before calling this; alone, this builds it.
if [ ! -f crates/viewer/dist/index.html ]; then
  step "build the site (crates/viewer/web/build)"
  crates/viewer/web/build
fi

step "the native bake of the default window (the bytes the browser must match)"
target_dir="${CARGO_TARGET_DIR:-target}"
native=$(mktemp -d)
trap 'rm -rf "$native"' EXIT
"$target_dir/debug/bake" --quiet --scene window --out "$native"

step "headless Chromium against the served site"
(cd crates/viewer/web/test && npm ci --no-audit --no-fund --silent)
mkdir -p target/viewer-ci/web
node crates/viewer/web/test/run.mjs crates/viewer/dist "$native/window.glb" target/viewer-ci/web

step "browser checks passed in $((SECONDS - start))s"
