#!/usr/bin/env bash
# Sets up, builds (warnings as errors) and runs every test with CTest; then the same
# suite again under AddressSanitizer + UndefinedBehaviorSanitizer (skip that second
# pass with GLINT_SKIP_SANITIZE=1); then the fuzz harnesses over their corpora plus a
# fixed number of mutations (scripts/fuzz.sh --ci; skip with GLINT_SKIP_FUZZ=1).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
jobs="$(nproc)"

bash "$root/scripts/build.sh" "$root/build" -DGLINT_WERROR=ON
# The glint processes of the tests keep mesh bounds (docs/meshes.md) in a cache of the
# run's own, emptied first, not in the user's ~/.cache.
export GLINT_CACHE_DIR="$root/build/tests/scratch/cache"
rm -rf "$GLINT_CACHE_DIR"
ctest --test-dir "$root/build" --output-on-failure -j "$jobs"

if [ "${GLINT_SKIP_SANITIZE:-0}" != "1" ]; then
  # The farm tests (label farm, a local Slurm cluster) are left out of this pass: they
  # test process orchestration, which the first pass covers (tests/CMakeLists.txt). So
  # are the engine-export tests (label engines): exported shaders run by llvmpipe.
  echo "== the same suite under ASan + UBSan =="
  bash "$root/scripts/build.sh" "$root/build-sanitize" -DGLINT_WERROR=ON -DGLINT_SANITIZE=ON \
       -DGLINT_BUILD_BENCHMARKS=OFF -DCMAKE_BUILD_TYPE=Debug
  export GLINT_CACHE_DIR="$root/build-sanitize/tests/scratch/cache"
  rm -rf "$GLINT_CACHE_DIR"
  ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
    ctest --test-dir "$root/build-sanitize" --output-on-failure -j "$jobs"
fi

if [ "${GLINT_SKIP_FUZZ:-0}" != "1" ]; then
  echo "== the fuzz harnesses (libFuzzer, ASan + UBSan) =="
  bash "$root/scripts/fuzz.sh" --ci
fi
