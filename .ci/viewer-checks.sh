#!/usr/bin/env bash
# The viewer's GPU checks, called from .ci/run after the plain tests.
#
# 1. The wgpu image-snapshot tests (`--features gpu-snapshots`) on Mesa lavapipe, a software
#    Vulkan driver, so CI needs no GPU. They also print the frame times the README quotes.
# 2. The real window: the viewer under Xvfb for a few seconds in Blast mode (the wgpu paint
#    callback is the risky part), a screenshot that must not be blank, and a clean exit.
#
# Both use the debug build that `cargo test` already compiled: a release build of eframe and
# wgpu would cost several minutes on 2 cores for no extra coverage.
set -euo pipefail
cd "$(dirname "$0")/.."
start=$SECONDS
step() { echo; echo "=== [viewer $((SECONDS - start))s] $*"; }

SUDO=""
if [ "$(id -u)" != 0 ] && command -v sudo >/dev/null; then SUDO=sudo; fi

step "system packages: lavapipe, Xvfb, ImageMagick, the X11 libraries winit loads"
if command -v apt-get >/dev/null; then
  $SUDO apt-get update -qq
  # mesa-vulkan-drivers: lavapipe (software Vulkan). xvfb: a display without a screen.
  # imagemagick: `import` takes the screenshot, `convert` measures it. winit dlopens libX11,
  # libXcursor, libXrandr, libXi and libxkbcommon-x11 at run time, so they are not build deps.
  $SUDO env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends \
    mesa-vulkan-drivers libvulkan1 xvfb xauth imagemagick \
    libx11-6 libx11-xcb1 libxcursor1 libxrandr2 libxi6 libxkbcommon-x11-0 >/dev/null
fi

# Force Vulkan, so wgpu picks lavapipe rather than a GL fallback.
export WGPU_BACKEND=vulkan

step "wgpu image snapshots on lavapipe (and frame times)"
cargo test -p viewer --features gpu-snapshots --test viewer_gpu --locked -- --nocapture --test-threads 1 2>&1 \
  | tee /tmp/viewer-gpu-tests.log | grep -E "FRAME TIME|adapter:|test result|panicked|FAILED" || true
grep -q "test result: ok" /tmp/viewer-gpu-tests.log || { cat /tmp/viewer-gpu-tests.log; exit 1; }

step "bake-gpu --frames: a contact sheet with the viewer's renderer"
cargo build -p viewer --bin viewer --bin bake-gpu --locked
target_dir="${CARGO_TARGET_DIR:-target}"
work=$(mktemp -d)
"$target_dir/debug/bake-gpu" --quiet --frames 3 --view side --out "$work/sheet"
sheet="$work/sheet/window-side.png"
[ -s "$sheet" ] || { echo "bake-gpu wrote no contact sheet"; exit 1; }
echo "contact sheet: $(convert "$sheet" -format "%wx%h, %k colours" info:)"

step "the real window under Xvfb"
# -displayfd: Xvfb picks a free display number and writes it once it accepts connections.
Xvfb -displayfd 3 -screen 0 1280x800x24 -nolisten tcp 3>"$work/display" >"$work/xvfb.log" 2>&1 &
xvfb=$!
trap 'kill $xvfb 2>/dev/null || true; rm -rf "$work"' EXIT
for _ in $(seq 100); do [ -s "$work/display" ] && break; sleep 0.1; done
export DISPLAY=":$(cat "$work/display")"
# The app closes itself after VIEWER_EXIT_AFTER_S seconds through eframe (saving its settings),
# which is the clean close checked below; its settings go to a scratch directory.
XDG_DATA_HOME="$work" VIEWER_MODE=blast VIEWER_EXIT_AFTER_S=12 \
  "$target_dir/debug/viewer" >"$work/viewer.log" 2>&1 &
app=$!
sleep 8
import -window root "$work/shot.png"
if ! wait $app; then
  echo "the viewer did not exit cleanly:"; cat "$work/viewer.log"; exit 1
fi
# Not blank: a solid image has zero standard deviation and one colour.
colours=$(convert "$work/shot.png" -format "%k" info:)
spread=$(convert "$work/shot.png" -colorspace Gray -format "%[fx:standard_deviation]" info:)
echo "screenshot: $colours colours, grey standard deviation $spread"
mkdir -p target/viewer-ci && cp "$work/shot.png" target/viewer-ci/window.png
awk -v c="$colours" -v s="$spread" 'BEGIN { exit !(c > 50 && s > 0.02) }' || { echo "the screenshot is blank"; cat "$work/viewer.log"; exit 1; }
grep "viewer: frames" "$work/viewer.log" || { echo "the viewer reported no frames"; cat "$work/viewer.log"; exit 1; }

step "viewer checks passed in $((SECONDS - start))s"
