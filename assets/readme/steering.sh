#!/usr/bin/env bash
# Regenerates assets/readme/steering.png, the README's unsteered and steered patterns for a
# near and a far charge: 1.2 m x 1 m x 6 mm pane, the charge facing (0.4, 0.6), a_c 12 mm for
# all four. Left: the paper's pattern (--steering 0 --spacing uniform --arrest off); right: the
# defaults (steered, local crack length, arrest). Top 1 kg at 0.5 m, bottom 100 kg at 15 m.
# Needs ImageMagick (`montage`). Run from the repository root.
set -euo pipefail
out=$(mktemp -d)
cargo build --release --quiet --bin bake
bake=target/release/bake
common=(fracture --width 1.2 --height 1 --grid 2048 --crack-length 0.012 --charge-at 0.4,0.6
  --angle-variation 20 --wiggle-prob 0.3 --wiggle-angle 20 --load blast)
paper=(--steering 0 --spacing uniform --arrest off)
"$bake" "${common[@]}" --tnt 1 --standoff 0.5 "${paper[@]}" --png "$out/a.png" 2>/dev/null
"$bake" "${common[@]}" --tnt 1 --standoff 0.5 --png "$out/b.png" 2>/dev/null
"$bake" "${common[@]}" --tnt 100 --standoff 15 "${paper[@]}" --png "$out/c.png" 2>/dev/null
"$bake" "${common[@]}" --tnt 100 --standoff 15 --png "$out/d.png" 2>/dev/null
montage "$out/a.png" "$out/b.png" "$out/c.png" "$out/d.png" -tile 2x2 -geometry 600x500+8+8 \
  assets/readme/steering.png
rm -r "$out"
