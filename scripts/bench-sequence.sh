#!/usr/bin/env bash
# Sequence-bake measurements for docs/PERFORMANCE.md, all in one run on this machine:
#  1. `glint bake` of 240 frames of 256^2 faces as PNG (the animated sample), against the
#     encoding floor: rewriting the same 1440 images with Glint's libpng encoder alone, at
#     the same settings (tests/bench/encode_floor.cpp);
#  2. peak RSS of 24-frame and 240-frame bakes (it must not grow with the frame count);
#  3. one frame to exr-cube at 512^2 faces against OpenEXR's exrenvmap turning a lat-long
#     EXR of the same bake into a 512^2 cube map at its default quality, and the
#     difference of the two cube maps texel by texel (idiff).
# Usage: scripts/bench-sequence.sh [BUILD_DIR]   (builds first; prints a report)
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${1:-$root/build}"
bash "$root/scripts/build.sh" "$build" >/dev/null
glint="$build/app/glint"
floor="$build/tests/bench/glint_encode_floor"
preset="$build/resources/angel_ring_animated.json"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT

timed() {   # timed OUTFILE CMD... -> "seconds peak_kib" in OUTFILE
  local out="$1"; shift
  /usr/bin/time -f "%e %M" -o "$out" "$@" >/dev/null 2>&1
}

echo "machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs)"
echo

timed "$work/t240" "$glint" bake "$preset" --frames 1-240 --size 256 --out "$work/seq240/ring_{face}.####.png" -q
read -r s240 rss240 < "$work/t240"
timed "$work/t24" "$glint" bake "$preset" --frames 1-24 --size 256 --out "$work/seq24/ring_{face}.####.png" -q
read -r s24 rss24 < "$work/t24"
f1=$("$floor" "$work/seq240" "$work/floor1" 1 | sed 's/.*seconds=//')
f2=$("$floor" "$work/seq240" "$work/floor2" 2 | sed 's/.*seconds=//')
images=$(ls "$work/seq240" | wc -l)

echo "## 240 frames, 256^2 faces, PNG 8-bit ($images images)"
awk -v s="$s240" -v f1="$f1" -v f2="$f2" 'BEGIN {
  printf "| run | seconds | frames/s | ratio to the 2-thread floor |\n|---|---|---|---|\n";
  printf "| glint bake --frames 1-240 (whole process, 2 threads) | %.2f | %.1f | %.2f |\n", s, 240/s, s/f2;
  printf "| the PNG encoder alone, 2 threads (the floor) | %.2f | %.1f | 1.00 |\n", f2, 240/f2;
  printf "| the PNG encoder alone, 1 thread | %.2f | %.1f | %.2f |\n", f1, 240/f1, f1/f2 }'
echo
echo "## Peak memory (RSS)"
echo "| frames | peak RSS (MiB) | seconds |"
echo "|---|---|---|"
awk -v r="$rss24" -v s="$s24" 'BEGIN { printf "| 24 | %.1f | %.2f |\n", r/1024, s }'
awk -v r="$rss240" -v s="$s240" 'BEGIN { printf "| 240 | %.1f | %.2f |\n", r/1024, s }'
echo

timed "$work/tcube" "$glint" bake "$preset" --frame 1 --size 512 --layout exr-cube --depth float --out "$work/glint_cube.exr" -q
read -r scube _ < "$work/tcube"
"$glint" bake "$preset" --frame 1 --size 512 --layout latlong --depth float --out "$work/latlong.exr" -q
timed "$work/tenv" exrenvmap -c -w 512 -z zip "$work/latlong.exr" "$work/exrenvmap_cube.exr"
read -r senv _ < "$work/tenv"
echo "## One frame to a 512^2 cube map (OpenEXR cube layout, float)"
awk -v g="$scube" -v e="$senv" 'BEGIN {
  printf "| run | seconds |\n|---|---|\n";
  printf "| glint bake --layout exr-cube --size 512 (whole process) | %.3f |\n", g;
  printf "| exrenvmap -c -w 512 latlong.exr (default filter 1.0, 5x5 samples) | %.3f |\n", e;
  printf "\nglint is %.1fx faster.\n", e/g }'
echo
echo "Difference of the two cube maps, texel by texel (idiff, all channels):"
idiff -a "$work/glint_cube.exr" "$work/exrenvmap_cube.exr" 2>&1 | grep -E "Mean error|RMS error|Peak SNR|Max error|pixels" || true
