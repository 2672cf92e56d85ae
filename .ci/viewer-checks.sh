#!/usr/bin/env bash
# The viewer's GPU checks, called from .ci/run after the plain tests.
#
# Everything runs twice, once per software adapter, because many laptops, VMs and remote
# desktops only offer OpenGL and the renderer must work there too:
#   - Mesa lavapipe, software Vulkan (WGPU_BACKEND=vulkan);
#   - Mesa llvmpipe through wgpu's GL backend (WGPU_BACKEND=gl), which has WebGL2-like limits:
#     no storage buffers in the vertex stage, no texture view formats.
# So CI needs no GPU. Per backend:
# 1. The wgpu image-snapshot tests (`--features gpu-snapshots`). They also print the frame times
#    the README quotes. Passing means: cargo succeeded AND at least as many tests passed as
#    viewer_gpu.rs declares (a binary that ran zero tests must not pass).
# 2. `bake-gpu --frames`: a contact sheet drawn with the viewer's renderer.
# 3. The real window: the viewer under Xvfb for a few seconds in Blast mode (the wgpu paint
#    callback is the risky part), a clean exit, and a screenshot whose 3D viewport (the
#    rectangle the viewer logs) shows the scene, not only egui's panels or the clear colour.
#
# Both use the debug build that `cargo test` already compiled: a release build of eframe and
# wgpu would cost several minutes on 2 cores for no extra coverage.
set -euo pipefail
cd "$(dirname "$0")/.."
start=$SECONDS
step() { echo; echo "=== [viewer $((SECONDS - start))s] $*"; }
fail() { echo "viewer checks: $*"; exit 1; }

SUDO=""
if [ "$(id -u)" != 0 ] && command -v sudo >/dev/null; then SUDO=sudo; fi

step "system packages: lavapipe, llvmpipe (EGL/GL), Xvfb, ImageMagick, the X11 libraries winit loads"
if command -v apt-get >/dev/null; then
  $SUDO apt-get update -qq
  # mesa-vulkan-drivers: lavapipe (software Vulkan). libegl1 + libegl-mesa0 + libgl1-mesa-dri:
  # EGL and Mesa's llvmpipe, what wgpu's GL backend loads. xvfb: a display without a screen.
  # imagemagick: `import` takes the screenshot, `convert`/`compare` measure it. winit dlopens
  # libX11, libXcursor, libXrandr, libXi and libxkbcommon-x11 at run time, so they are not
  # build deps.
  $SUDO env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends \
    mesa-vulkan-drivers libvulkan1 libegl1 libegl-mesa0 libgl1-mesa-dri \
    xvfb xauth imagemagick \
    libx11-6 libx11-xcb1 libxcursor1 libxrandr2 libxi6 libxkbcommon-x11-0 >/dev/null
fi

target_dir="${CARGO_TARGET_DIR:-target}"
work=$(mktemp -d)
xvfb=""
trap '[ -n "$xvfb" ] && kill "$xvfb" 2>/dev/null; rm -rf "$work"' EXIT
mkdir -p target/viewer-ci

step "build: the GPU test binary, viewer and bake-gpu"
cargo test -p viewer --features gpu-snapshots --test viewer_gpu --locked --no-run
cargo build -p viewer --bin viewer --bin bake-gpu --locked
# The number of tests viewer_gpu.rs declares: every one must run and pass on each backend.
declared=$(grep -c '^#\[test\]' crates/viewer/tests/viewer_gpu.rs)
listed=$(cargo test -p viewer --features gpu-snapshots --test viewer_gpu --locked -q -- --list 2>/dev/null \
  | grep -c ': test$' || true)
[ "$listed" -ge "$declared" ] || fail "viewer_gpu lists $listed tests, the file declares $declared"
echo "viewer_gpu: $declared tests"

# The clear colour of the 3D view (render::CLEAR, linear 0.09, 0.10, 0.12) as sRGB bytes.
clear_rgb="rgb(85,89,97)"

Xvfb -displayfd 3 -screen 0 1280x800x24 -nolisten tcp 3>"$work/display" >"$work/xvfb.log" 2>&1 &
xvfb=$!
# -displayfd: Xvfb picks a free display number and writes it once it accepts connections.
for _ in $(seq 100); do [ -s "$work/display" ] && break; sleep 0.1; done
[ -s "$work/display" ] || fail "Xvfb did not start: $(cat "$work/xvfb.log")"
display=":$(cat "$work/display")"

for backend in vulkan gl; do
  # wgpu's name for the backend, as the tests print it in "adapter: NAME (Backend)".
  case $backend in vulkan) wgpu_name=Vulkan ;; gl) wgpu_name=Gl ;; esac
  export WGPU_BACKEND=$backend
  log="$work/gpu-tests-$backend.log"

  step "[$backend] wgpu image snapshots (and frame times)"
  if ! cargo test -p viewer --features gpu-snapshots --test viewer_gpu --locked \
      -- --nocapture --test-threads 1 >"$log" 2>&1; then
    cat "$log"; fail "[$backend] the GPU tests failed"
  fi
  grep -E "FRAME TIME|TILE CHANGE|adapter:|test result" "$log" || true
  grep -q "adapter: .*($wgpu_name)" "$log" || { cat "$log"; fail "[$backend] the tests did not run on a $wgpu_name adapter"; }
  # "test result: ok. N passed; 0 failed; ..." with N at least the declared count.
  passed=$(sed -n 's/^test result: ok\. \([0-9]*\) passed; 0 failed.*/\1/p' "$log" | tail -n 1)
  [ -n "$passed" ] && [ "$passed" -ge "$declared" ] \
    || { cat "$log"; fail "[$backend] ${passed:-no} GPU tests passed, expected $declared"; }
  cp "$log" "target/viewer-ci/gpu-tests-$backend.log"

  step "[$backend] bake-gpu --frames: a contact sheet with the viewer's renderer"
  "$target_dir/debug/bake-gpu" --quiet --frames 3 --view side --out "$work/sheet-$backend"
  sheet="$work/sheet-$backend/window-side.png"
  [ -s "$sheet" ] || fail "[$backend] bake-gpu wrote no contact sheet"
  echo "contact sheet: $(convert "$sheet" -format "%wx%h, %k colours" info:)"
  cp "$sheet" "target/viewer-ci/sheet-$backend.png"
  if [ "$backend" = vulkan ]; then
    # Where no adapter can render (here: Metal, which Linux has not), bake-gpu must exit 2
    # with a one-line reason, not panic.
    set +e
    WGPU_BACKEND=metal "$target_dir/debug/bake-gpu" --quiet --frames 2 --out "$work/none" 2>"$work/none.err"
    status=$?
    set -e
    [ "$status" = 2 ] && [ "$(grep -c . "$work/none.err")" = 1 ] && grep -q "no GPU adapter" "$work/none.err" \
      || { cat "$work/none.err"; fail "bake-gpu without an adapter: exit $status, expected 2 and one line"; }
    echo "without an adapter: exit 2, $(cat "$work/none.err")"
  fi

  step "[$backend] the real window under Xvfb"
  # The app closes itself after VIEWER_EXIT_AFTER_S seconds through eframe (saving its
  # settings), which is the clean close checked below; its settings go to a scratch directory.
  # VIEWER_LOG_VIEWPORT: it prints the 3D view's rectangle, which the screenshot check crops.
  app_log="$work/viewer-$backend.log"
  DISPLAY=$display XDG_DATA_HOME="$work" VIEWER_MODE=blast VIEWER_EXIT_AFTER_S=12 \
    VIEWER_LOG_VIEWPORT=1 "$target_dir/debug/viewer" >"$app_log" 2>&1 &
  app=$!
  sleep 8
  shot="$work/shot-$backend.png"
  DISPLAY=$display import -window root "$shot"
  wait $app || { cat "$app_log"; fail "[$backend] the viewer did not exit cleanly"; }
  cp "$shot" "target/viewer-ci/window-$backend.png"
  grep "viewer: frames" "$app_log" || { cat "$app_log"; fail "[$backend] the viewer reported no frames"; }
  if grep -q "3D view is off\|3D view stopped" "$app_log"; then
    cat "$app_log"; fail "[$backend] the 3D view did not render"
  fi
  # The 3D view's last rectangle: "viewer: 3D view at x=X y=Y w=W h=H px".
  rect=$(sed -n 's/^viewer: 3D view at x=\([0-9]*\) y=\([0-9]*\) w=\([0-9]*\) h=\([0-9]*\) px$/\3x\4+\1+\2/p' \
    "$app_log" | tail -n 1)
  [ -n "$rect" ] || { cat "$app_log"; fail "[$backend] the viewer logged no 3D view rectangle"; }
  view="$work/view-$backend.png"
  convert "$shot" -crop "$rect" +repage "$view"
  size=$(convert "$view" -format "%wx%h" info:)
  # The scene, drawn by the renderer: the view was cleared to the clear colour (some of it, the
  # sky, still is), most of it has geometry over it, and some of that is coloured (the brick
  # wall, the charge): neither a blank, nor a cleared-only view, nor egui's grey "needs a GPU"
  # placeholder passes.
  colours=$(convert "$view" -format "%k" info:)
  spread=$(convert "$view" -colorspace Gray -format "%[fx:standard_deviation]" info:)
  # Saturation over 20 %: the brick wall (lit, about 25-40 %), not the grey floor and sky (3 %).
  saturated=$(convert "$view" -colorspace HSL -channel G -separate +channel -threshold 20% \
    -format "%[fx:mean]" info:)
  convert -size "$size" "xc:$clear_rgb" "$work/clear.png"
  # compare exits 1 when the images differ, which is the expected outcome here.
  not_clear=$(compare -metric AE -fuzz 3% "$view" "$work/clear.png" null: 2>&1 || true)
  echo "3D view $rect: $colours colours, grey standard deviation $spread," \
    "$not_clear pixels not the clear colour, saturated fraction $saturated"
  awk -v c="$colours" -v s="$spread" -v n="$not_clear" -v sat="$saturated" -v size="$size" 'BEGIN {
      split(size, wh, "x"); area = wh[1] * wh[2]
      exit !(c > 50 && s > 0.02 && n > 0.3 * area && n < 0.95 * area && sat > 0.02) }' \
    || { cat "$app_log"; fail "[$backend] the 3D view shows no scene (see target/viewer-ci/window-$backend.png)"; }
done

step "viewer checks passed on Vulkan and GL in $((SECONDS - start))s"
