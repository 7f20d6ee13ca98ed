#!/usr/bin/env bash
# The main job: set up, build, and bake the bundled angel-ring sample.
# Writes the six cube faces and a lat-long preview to out/sample/ (or $1) and says where.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
out="${1:-$root/out/sample}"
bash "$root/scripts/build.sh" "$root/build" -DGLINT_BUILD_TESTS=OFF
glint="$root/build/app/glint"
preset="$root/build/resources/angel_ring.json"
mkdir -p "$out"
"$glint" bake "$preset" --size 256 --out "$out/angel_ring_{face}.png" \
  --latlong "$out/angel_ring_latlong.png" --preview "$out/angel_ring_preview.png"
echo "Baked the angel-ring sample into $out:"
ls -1 "$out"
