#!/usr/bin/env bash
# The farm path's overhead (docs/PERFORMANCE.md, "Farm"): the 240-frame animated sample
# baked through the local Slurm cluster (scripts/slurm-local.sh) with 2 array tasks at
# once (one CPU and --threads 1 each), at several chunk sizes, against one
# `glint bake --threads 2` process, in one run on the same machine.
#
#   scripts/bench-farm.sh [BUILD_DIR]     (as root; GLINT_BENCH_SIZE=N face size, default 256,
#                                          GLINT_BENCH_CHUNKS="10 20 40 60 120")
#
# Times are wall clock: for the farm from `glint farm submit` until squeue no longer
# lists the job (polled every 0.1 s): scheduling, each task's start-up, the bake; for the
# single process the bake itself. Each farm result is verified and compared byte for
# byte with the single bake. Prints one line per run and the ratios.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${1:-$root/build}"
glint="$build/app/glint"
preset="$build/resources/angel_ring_animated.json"
size="${GLINT_BENCH_SIZE:-256}"
chunks="${GLINT_BENCH_CHUNKS:-10 20 40 60 120}"
work="$root/out/bench-farm"
[ -x "$glint" ] || { echo "bench-farm: build glint first ($glint)" >&2; exit 1; }

export GLINT_SLURM_DIR="${GLINT_SLURM_DIR:-/tmp/glint-slurm-bench}"
started=0
if ! bash "$root/scripts/slurm-local.sh" status >/dev/null 2>&1; then
  bash "$root/scripts/slurm-local.sh" start >/dev/null
  started=1
fi
eval "$(bash "$root/scripts/slurm-local.sh" env)"
cleanup() { [ "$started" -eq 0 ] || bash "$root/scripts/slurm-local.sh" stop >/dev/null; }
trap cleanup EXIT

now() { date +%s.%N; }
calc() { awk "BEGIN { printf \"%.4f\", $1 }"; }
rm -rf "$work"
mkdir -p "$work"

t0=$(now)
"$glint" bake "$preset" --frames 1-240 --size "$size" --layout exr-cube --threads 2 -q --out "$work/single/ring.####.exr"
single=$(calc "$(now) - $t0")
printf 'single process, --threads 2:  %6.2f s  %6.1f frames/s\n' "$single" "$(calc "240 / $single")"

for c in $chunks; do
  rm -rf "$work/farm"
  "$glint" farm plan "$preset" --frames 1-240 --chunk "$c" --name ring --size "$size" --layout exr-cube --threads 1 \
      --out "$work/farm/ring.####.exr" --plan "$work/ring.json" >/dev/null
  tasks=$(( (240 + c - 1) / c ))
  t0=$(now)
  job="$("$glint" farm submit "$work/ring.json" --scheduler slurm --cpus-per-task 1 --max-running 2 2>/dev/null)"
  # Polled every 0.1 s (sbatch --wait polls at growing intervals of seconds).
  while [ -n "$(squeue -h -j "$job" -o %i 2>/dev/null)" ]; do sleep 0.1; done
  farm=$(calc "$(now) - $t0")
  "$glint" farm verify "$work/ring.json" >/dev/null
  for f in "$work"/single/*.exr; do cmp -s "$f" "$work/farm/$(basename "$f")" || { echo "bench-farm: $f differs" >&2; exit 1; }; done
  printf 'farm, chunk %3d (%3d tasks, 2 at once): %6.2f s  %6.1f frames/s  %5.2fx the single process\n' \
      "$c" "$tasks" "$farm" "$(calc "240 / $farm")" "$(calc "$farm / $single")"
done
