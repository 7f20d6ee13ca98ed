#!/usr/bin/env bash
# --png-compression measurements for docs/cli.md and docs/PERFORMANCE.md, in one run:
# `glint bake` of the animated sample, 240 frames of 256^2 faces as PNG (1440 images),
# with each setting in turn (default, fast, small; ROUNDS rounds, A B C A B C), whole
# processes under /usr/bin/time: wall seconds, CPU seconds (user + system), total bytes.
# Usage: scripts/bench-png-compression.sh [BUILD_DIR] [ROUNDS]   (builds first)
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${1:-$root/build}"
rounds="${2:-3}"
bash "$root/scripts/build.sh" "$build" >/dev/null
glint="$build/app/glint"
preset="$build/resources/angel_ring_animated.json"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT

echo "machine: $(nproc) cores, load $(cut -d' ' -f1-3 /proc/loadavg)"
for r in $(seq "$rounds"); do
  for c in default fast small; do
    rm -rf "$work/$c"
    /usr/bin/time -f "%e %U %S" -o "$work/t" "$glint" bake "$preset" --frames 1-240 --size 256 \
      --png-compression "$c" --out "$work/$c/ring_{face}.####.png" -q
    read -r wall user sys < "$work/t"
    bytes=$(du -cb "$work/$c"/*.png | tail -n 1 | cut -f1)
    echo "$r $c $wall $(awk -v u="$user" -v s="$sys" 'BEGIN { printf "%.2f", u + s }') $bytes"
  done
done | tee "$work/runs"
echo
echo "| setting | wall s (min / median) | CPU s (min / median) | bytes (1440 files) |"
echo "|---|---|---|---|"
median() { sort -g | awk '{ v[NR] = $1 } END { printf "%.2f / %.2f", v[1], v[int((NR + 1) / 2)] }'; }
for c in default fast small; do
  wall=$(grep " $c " "$work/runs" | cut -d' ' -f3 | median)
  cpu=$(grep " $c " "$work/runs" | cut -d' ' -f4 | median)
  bytes=$(grep -m1 " $c " "$work/runs" | cut -d' ' -f5)
  echo "| $c | $wall | $cpu | $bytes |"
done
