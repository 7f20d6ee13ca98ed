#!/usr/bin/env bash
# The headless job: set up, build, bake the bundled angel-ring sample and render it.
# Writes the six cube faces and a lat-long preview to out/sample/ (or $1), and a
# 12-frame turntable of the hair with the highlight (glint render, offscreen EGL) to
# out/sample/turntable/, and says where.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
out="${1:-$root/out/sample}"
bash "$root/scripts/build.sh" "$root/build" -DGLINT_BUILD_TESTS=OFF
glint="$root/build/app/glint"
preset="$root/build/resources/angel_ring.json"
mkdir -p "$out"
"$glint" bake "$preset" --size 256 --out "$out/angel_ring_{face}.png" \
  --latlong "$out/angel_ring_latlong.png" --preview "$out/angel_ring_preview.png"
"$glint" render "$preset" --size 480x360 --frames 1-12 --turntable -q \
  --out "$out/turntable/hair.####.png"
echo "Baked the angel-ring sample into $out, and rendered a turntable into $out/turntable:"
ls -1 "$out" "$out/turntable"
