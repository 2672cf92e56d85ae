#!/usr/bin/env bash
# Regenerates the README's gallery, assets/readme/gallery/: contact sheets of the default
# window, `two-charges`, `brick-wall` and `facade` and a clip of the window, each drawn by
# `bake-gpu` with the scene's own settings and seed (the sheets' times chosen by the motion).
# Needs a GPU adapter (Mesa's lavapipe will do: WGPU_BACKEND=vulkan) and about three minutes
# on two cores, the facade's bake most of it. Run from the repository root.
set -euo pipefail
dest=assets/readme/gallery
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
mkdir -p "$dest"
cargo build --release --quiet --bin bake-gpu
bake=target/release/bake-gpu
sheet() { # scene view: a six-tile sheet of the scene from the view
  "$bake" --quiet --scene "$1" --frames 6 --view "$2" --out "$out/$1"
  cp "$out/$1/$1-$2.png" "$dest/$1-$2.png"
}
sheet window front
sheet window side
sheet two-charges side
sheet brick-wall front
sheet facade front
"$bake" --quiet --scene window --clip "$dest/window.gif" --out "$out/clip"
ls -l "$dest"
