#!/usr/bin/env bash
# What a Glint process costs as a whole (issue 15; docs/PERFORMANCE.md, "Whole
# processes"), in one run: each command in turn, ROUNDS rounds (A B C ... A B C ...),
# CPU seconds (perf stat's task-clock) and peak RSS of each. Compared: `true`,
# `glint --version`, `glint validate` of the bundled preset, a one-frame 512^2 float
# exr-cube bake of the animated sample (bounds cache warm, as on a farm node after its
# first task), and OpenEXR's exrenvmap making the same 512^2 cube from a lat-long of the
# same bake: at its cheapest setting (-f 1 1) from 1024 x 512 and at its defaults from
# 2048 x 1024. Prints min / median per command and the ratios of the medians.
# Usage: scripts/bench-process.sh [BUILD_DIR] [ROUNDS]   (builds first)
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${1:-$root/build}"
rounds="${2:-5}"
bash "$root/scripts/build.sh" "$build" >/dev/null
glint="$build/app/glint"
preset="$build/resources/angel_ring_animated.json"
command -v exrenvmap >/dev/null || { echo "bench-process: exrenvmap (package openexr) is needed" >&2; exit 2; }
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
export GLINT_CACHE_DIR="$work/cache"

# The lat-long inputs of exrenvmap, baked by Glint (untimed); one warm-up bake fills the
# bounds cache.
"$glint" bake "$preset" --frame 1 --size 256 --layout exr-cube --out "$work/warm.exr" -q \
  --latlong "$work/ll1024.exr"
"$glint" bake "$preset" --frame 1 --size 512 --layout exr-cube --out "$work/warm2.exr" -q \
  --latlong "$work/ll2048.exr"

# CPU: perf stat's task-clock of the command (/usr/bin/time and getrusage print
# hundredths of a second or count the fork, too coarse for `true`); peak RSS: a second
# run under /usr/bin/time.
command -v perf >/dev/null || { echo "bench-process: perf (package linux-perf) is needed" >&2; exit 2; }
measure() {
  perf stat -x, -e task-clock -o "$work/perf" "$@" >/dev/null
  local ms; ms=$(awk -F, '/task-clock/ { print $1 }' "$work/perf")
  /usr/bin/time -f "%M" -o "$work/rss" "$@" >/dev/null
  awk -v ms="$ms" -v kib="$(tail -n 1 "$work/rss")" 'BEGIN { printf "%.4f %d\n", ms / 1000, kib }'
}

names=(true version validate bake512 exrenvmap_f11 exrenvmap_defaults)
argv() {
  case "$1" in
    true) cmd=(/bin/true) ;;
    version) cmd=("$glint" --version) ;;
    validate) cmd=("$glint" validate "$preset") ;;
    bake512) cmd=("$glint" bake "$preset" --frame 1 --size 512 --layout exr-cube --depth float --out "$work/cube.exr" -q) ;;
    exrenvmap_f11) cmd=(exrenvmap -c -w 512 -f 1 1 "$work/ll1024.exr" "$work/env_f11.exr") ;;
    exrenvmap_defaults) cmd=(exrenvmap -c -w 512 "$work/ll2048.exr" "$work/env_def.exr") ;;
  esac
}

echo "machine: $(nproc) cores, load $(cut -d' ' -f1-3 /proc/loadavg)"
for r in $(seq "$rounds"); do
  for n in "${names[@]}"; do
    argv "$n"
    read -r cpu rss < <(measure "${cmd[@]}")
    echo "$r $n $cpu $rss"
  done
done > "$work/runs"
echo "| command | CPU s (min / median) | peak RSS MiB (median) |"
echo "|---|---|---|"
stat() { sort -g | awk '{ v[NR] = $1 } END { printf "%.4f %.4f\n", v[1], v[int((NR + 1) / 2)] }'; }
declare -A med
for n in "${names[@]}"; do
  read -r mn md < <(grep " $n " "$work/runs" | cut -d' ' -f3 | stat)
  rss=$(grep " $n " "$work/runs" | cut -d' ' -f4 | sort -g | awk '{ v[NR] = $1 } END { printf "%.1f", v[int((NR + 1) / 2)] / 1024 }')
  med[$n]=$md
  echo "| $n | $mn / $md | $rss |"
done
ratio() { awk -v a="${med[$1]}" -v b="${med[$2]}" 'BEGIN { if (b > 0) printf "%.2f", a / b; else print "n/a" }'; }
echo
echo "ratios of medians: version/true $(ratio version true), validate/true $(ratio validate true),"
echo "  bake512/exrenvmap_f11 $(ratio bake512 exrenvmap_f11), exrenvmap_defaults/bake512 $(ratio exrenvmap_defaults bake512)"
