#!/usr/bin/env bash
# Builds the libFuzzer harnesses (tests/fuzz/fuzz_<name>.cpp; clang-14, ASan + UBSan) in
# build-fuzz/ and runs them (docs/security.md, "Fuzzing").
#
#   scripts/fuzz.sh --ci [harness...]          each harness over its corpus plus a fixed
#                                              number of fresh mutations (-seed=1, -runs=N):
#                                              deterministic; writes nothing in the source tree
#   scripts/fuzz.sh --minutes M [harness...]   each harness for M minutes; new inputs go to
#                                              out/fuzz/<name>/corpus, crashes to
#                                              out/fuzz/<name>/artifacts (both ignored by git)
#   scripts/fuzz.sh --build-only
#
# A harness is named without its prefix (preset, not fuzz_preset); none named = all.
# Environment: GLINT_FUZZ_RUNS (the --ci mutations per harness, default 4000; a harness
# listed in tests/fuzz/ci-runs.txt runs the number given there instead),
# GLINT_FUZZ_RSS_MB (memory limit per harness, default 2048), GLINT_FUZZ_TIMEOUT (seconds
# one input may take, default 10), GLINT_FUZZ_BUILD (the build folder).
# Exit status: 0 when every harness ran clean, 1 when one crashed, hung or ran out of
# memory (its input is named; copy it into tests/fuzz/corpus/<name>/ once fixed).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${GLINT_FUZZ_BUILD:-$root/build-fuzz}"
runs="${GLINT_FUZZ_RUNS:-4000}"
rss="${GLINT_FUZZ_RSS_MB:-2048}"
timeout="${GLINT_FUZZ_TIMEOUT:-10}"

mode=""
minutes=0
names=()
while [ $# -gt 0 ]; do
  case "$1" in
    --ci) mode=ci ;;
    --build-only) mode=build ;;
    --minutes)
      mode=long
      minutes="${2:-}"
      shift
      if ! [[ "$minutes" =~ ^[0-9]+$ ]] || [ "$minutes" -eq 0 ]; then
        echo "fuzz.sh: --minutes needs a whole number of minutes > 0" >&2
        exit 2
      fi
      ;;
    -h|--help) sed -n '2,20p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//'; exit 0 ;;
    -*) echo "fuzz.sh: unknown option $1 (--ci, --minutes M, --build-only)" >&2; exit 2 ;;
    *) names+=("${1#fuzz_}") ;;
  esac
  shift
done
if [ -z "$mode" ]; then
  echo "fuzz.sh: say --ci, --minutes M or --build-only (see --help)" >&2
  exit 2
fi

fuzzdir="$root/tests/fuzz"
if [ ${#names[@]} -eq 0 ]; then
  for src in "$fuzzdir"/fuzz_*.cpp; do
    n="$(basename "$src" .cpp)"
    names+=("${n#fuzz_}")
  done
fi
for n in "${names[@]}"; do
  if [ ! -f "$fuzzdir/fuzz_$n.cpp" ]; then
    echo "fuzz.sh: no harness tests/fuzz/fuzz_$n.cpp" >&2
    exit 2
  fi
done

bash "$root/scripts/setup-deps.sh"
cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
      -DCMAKE_C_COMPILER=clang-14 -DCMAKE_CXX_COMPILER=clang++-14 -DGLINT_FUZZ=ON \
      -DGLINT_BUILD_STUDIO=OFF -DGLINT_BUILD_PLAYER=OFF -DGLINT_BUILD_TESTS=OFF \
      -DGLINT_BUILD_BENCHMARKS=OFF >/dev/null
targets=()
for n in "${names[@]}"; do targets+=("fuzz_$n"); done
cmake --build "$build" -j "$(nproc)" --target "${targets[@]}"
[ "$mode" = build ] && exit 0

# Runs one harness; prints its summary line; returns libFuzzer's status.
run_one() {
  local n="$1" work="$2"
  shift 2
  local bin="$build/tests/fuzz/fuzz_$n" corpus="$fuzzdir/corpus/$n"
  local args=(-rss_limit_mb="$rss" -malloc_limit_mb="$rss" -timeout="$timeout"
              -artifact_prefix="$work/artifacts/" -print_final_stats=1)
  [ -f "$fuzzdir/$n.dict" ] && args+=(-dict="$fuzzdir/$n.dict")
  if [ -f "$fuzzdir/$n.options" ]; then
    while IFS= read -r opt; do
      [[ -z "$opt" || "$opt" == \#* ]] || args+=("$opt")
    done < "$fuzzdir/$n.options"
  fi
  mkdir -p "$work/artifacts" "$work/corpus"
  local dirs=("$work/corpus")   # new inputs are written to the first folder only
  [ -d "$corpus" ] && dirs+=("$corpus")
  local status=0
  # The libraries' chatter on stdout is closed (-close_fd_mask=1); stderr, with the
  # sanitizers' and libFuzzer's reports, goes to the log.
  "$bin" "${args[@]}" "$@" -close_fd_mask=1 "${dirs[@]}" >"$work/log.txt" 2>&1 || status=$?
  local execs
  execs="$(sed -n 's/^stat::number_of_executed_units: *//p' "$work/log.txt" | tail -1)"
  printf 'fuzz_%-12s %s executions, %s seed files, status %s (log %s)\n' "$n" "${execs:-?}" \
         "$(find "$corpus" -type f 2>/dev/null | wc -l)" "$status" "${work#"$root"/}/log.txt"
  if [ "$status" -ne 0 ]; then
    grep -E '^(==[0-9]+==ERROR|SUMMARY|.*runtime error|ALARM|Test unit written|artifact_prefix)' \
         "$work/log.txt" | head -20 >&2 || true
  fi
  return "$status"
}

# OpenImageIO's own leak on damaged images (tests/lsan.supp, as for the unit tests): the
# image and mesh harnesses decode damaged files on purpose.
export LSAN_OPTIONS="suppressions=$root/tests/lsan.supp:print_suppressions=0${LSAN_OPTIONS:+:$LSAN_OPTIONS}"

failed=()
for n in "${names[@]}"; do
  if [ "$mode" = ci ]; then
    work="$build/ci/$n"
    rm -rf "$work"   # start from the committed corpus only: the same run every time
    n_runs="$runs"
    if [ -z "${GLINT_FUZZ_RUNS:-}" ] && [ -f "$fuzzdir/ci-runs.txt" ]; then
      listed="$(awk -v h="$n" '$1 == h { print $2 }' "$fuzzdir/ci-runs.txt")"
      [ -n "$listed" ] && n_runs="$listed"
    fi
    start=$SECONDS
    run_one "$n" "$work" -seed=1 -runs="$n_runs" || failed+=("$n")
    echo "fuzz_$n: $n_runs mutations, $((SECONDS - start)) s"
  else
    work="$root/out/fuzz/$n"
    run_one "$n" "$work" -max_total_time="$((minutes * 60))" || failed+=("$n")
  fi
done

if [ ${#failed[@]} -ne 0 ]; then
  echo "fuzz.sh: failed: ${failed[*]} (the inputs are under the artifacts folders named above;" \
       "once fixed, add each to tests/fuzz/corpus/<name>/ as a regression input)" >&2
  exit 1
fi
echo "fuzz.sh: ${#names[@]} harness(es) clean"
