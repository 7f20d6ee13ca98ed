#!/usr/bin/env bash
# The farm tests (CTest label `farm`, tests/farm/CMakeLists.txt): `glint farm` plans,
# submitted as job arrays to the one-node Slurm cluster of scripts/slurm-local.sh
# (started by the CTest fixture), verified, and compared byte for byte with a
# single-process `glint bake`.
#
#   farm_tests.sh TEST      with GLINT (the glint binary), PRESETS (the built resources
#                           folder), WORK (a scratch folder) and SLURM_CONF set
set -euo pipefail

test_name="${1:?usage: farm_tests.sh TEST}"
: "${GLINT:?}" "${PRESETS:?}" "${WORK:?}" "${SLURM_CONF:?}"
export SLURM_CONF
work="$WORK/$test_name"
rm -rf "$work"
mkdir -p "$work"
cd "$work"
# However the test ends (a failure, CTest's timeout), no job of it is left on the cluster
# to hold its CPUs for the next test; the cluster itself is private to this test run.
cleanup_hooks=()
cleanup() {
  local hook
  for hook in "${cleanup_hooks[@]}"; do eval "$hook" || true; done
  scancel --quiet --user="$(id -un)" 2>/dev/null || true
}
trap cleanup EXIT

fail() { echo "FAIL: $*" >&2; exit 1; }
expect_code() {   # expect_code CODE COMMAND...: runs it, output to $work/last.txt
  local want="$1"; shift
  local got=0
  "$@" >"$work/last.txt" 2>&1 || got=$?
  [ "$got" -eq "$want" ] || { cat "$work/last.txt" >&2; fail "expected exit $want, got $got: $*"; }
}
expect_text() { grep -qF -- "$1" "$work/last.txt" || { cat "$work/last.txt" >&2; fail "expected '$1' in the output"; }; }
# The task ids named on --wait's COMPLETED lines for JOB ("task 5", "tasks 0,1", "tasks 2-11"),
# sorted and without repeats.
completed_tasks() {
  sed -n "s/^glint farm: job $1: tasks\? \([0-9,-]*\) (.*: COMPLETED\$/\1/p" "$work/last.txt" | tr ',' '\n' |
    while IFS=- read -r from to; do seq "$from" "${to:-$from}"; done | sort -n | uniq | tr '\n' ' ' | sed 's/ $//'
}
jobs_now() { squeue -h -o %i | wc -l; }

# Waits until the Slurm job has no task pending or running (no time limit: CTest's own
# timeout stops a hung test).
wait_job() { while [ -n "$(squeue -h -j "$1" -o %i 2>/dev/null)" ]; do sleep 1; done; }

# Every image of folder A equals the same file in B, and both have COUNT images.
same_images() {
  local a="$1" b="$2" count="$3" n=0 f
  for f in "$a"/*.exr "$a"/*.png; do
    [ -e "$f" ] || continue
    cmp -s "$f" "$b/$(basename "$f")" || fail "$(basename "$f") differs between $a and $b"
    n=$((n + 1))
  done
  [ "$n" -eq "$count" ] || fail "expected $count images in $a, found $n"
  n=$(find "$b" -maxdepth 1 \( -name '*.exr' -o -name '*.png' \) | wc -l)
  [ "$n" -eq "$count" ] || fail "expected $count images in $b, found $n"
}

animated="$PRESETS/angel_ring_animated.json"
bake_opts=(--size 32 --layout exr-cube --threads 1)

case "$test_name" in

# 240 frames of the animated sample in 12 chunks through Slurm == one glint bake.
slurm_bake)
  "$GLINT" farm plan "$animated" --frames 1-240 --chunk 20 --name ring "${bake_opts[@]}" \
      --out "$work/farm/ring.####.exr" --plan "$work/ring.json" >/dev/null
  expect_code 0 "$GLINT" farm submit "$work/ring.json" --scheduler slurm --cpus-per-task 1 --time-limit 10 --wait
  job="$(head -n 1 "$work/last.txt")"
  # --wait shows the tasks' states as they change, one line each (not a terminal here).
  grep -q "^glint farm: job $job: tasks\? [0-9,-]* (frames [0-9,-]*): PENDING" "$work/last.txt" ||
    { cat "$work/last.txt" >&2; fail "no PENDING line"; }
  # Tasks that change state between two polls share a line ("tasks 10,11 (frames 201-240)"),
  # and a short task may go from PENDING to COMPLETED unseen running: every task must be
  # named on some COMPLETED line, however they were grouped.
  [ "$(completed_tasks "$job")" = "0 1 2 3 4 5 6 7 8 9 10 11" ] ||
    { cat "$work/last.txt" >&2; fail "expected tasks 0-11 on COMPLETED lines, found '$(completed_tasks "$job")'"; }
  expect_text "glint farm: job $job: all 12 tasks completed"
  [ -n "$(scontrol show job "$job" | grep -c 'JobState=COMPLETED')" ] || fail "job $job did not complete"
  [ "$(scontrol show job "$job" | grep -c 'JobState=COMPLETED')" -eq 12 ] || { scontrol show job "$job" >&2; fail "expected 12 completed array tasks"; }
  grep -q '"event":"done"' "$work"/logs/ring-"$job"_11.log || fail "task 11's log has no --progress json done event"
  expect_code 0 "$GLINT" farm verify "$work/ring.json"
  expect_text "ring: 240 of 240 frames complete"
  [ "$(ls "$work"/farm/ring.*.manifest.json | wc -l)" -eq 12 ] || fail "expected 12 manifests"
  "$GLINT" bake "$animated" --frames 1-240 --size 32 --layout exr-cube --threads 2 -q --out "$work/single/ring.####.exr"
  same_images "$work/single" "$work/farm" 240
  ;;

# One array task cancelled (held job, task 5 scancelled while pending, then released):
# verify reports exactly its frames, a resubmission of that range completes the shot.
slurm_cancel)
  "$GLINT" farm plan "$animated" --frames 1-240 --chunk 20 --name ring "${bake_opts[@]}" \
      --out "$work/farm/ring.####.exr" --plan "$work/ring.json" >/dev/null
  expect_code 0 "$GLINT" farm submit "$work/ring.json" --scheduler slurm --cpus-per-task 1 --hold
  job="$(head -n 1 "$work/last.txt")"
  scancel "${job}_5"
  # Cancelled while pending, task 5 leaves the array: squeue lists the other 11, held.
  [ "$(squeue -h -j "$job" -r -o %K | sort -n | tr '\n' ' ')" = "0 1 2 3 4 6 7 8 9 10 11 " ] ||
    { squeue -j "$job" -r >&2; fail "task 5 is still in the array"; }
  scontrol release "$job"
  wait_job "$job"
  [ "$(scontrol show job "$job" | grep -c 'JobState=COMPLETED')" -eq 11 ] || { scontrol show job "$job" >&2; fail "the other 11 tasks should complete"; }
  scontrol show job "$job" | grep -q 'ArrayTaskId=5 ' && fail "task 5 ran"
  expect_code 1 "$GLINT" farm verify "$work/ring.json"
  expect_text "ring: 220 of 240 frames complete"
  expect_text "missing: 101-120"
  expect_text "resubmit: 101-120"
  "$GLINT" farm verify "$work/ring.json" --json >"$work/report.json" || true
  grep -q '"resubmit": "101-120"' "$work/report.json" || { cat "$work/report.json" >&2; fail "the JSON report's resubmit range"; }
  expect_code 0 "$GLINT" farm submit "$work/ring.json" --scheduler slurm --frames 101-120 --wait
  expect_code 0 "$GLINT" farm verify "$work/ring.json"
  "$GLINT" bake "$animated" --frames 1-240 --size 32 --layout exr-cube --threads 2 -q --out "$work/single/ring.####.exr"
  same_images "$work/single" "$work/farm" 240
  ;;

# One array task killed while it runs (scancel mid-chunk, after its first frames are
# written): verify reports the chunk's frames (the finished ones are unproven without the
# chunk's manifest), the resubmission completes the shot to the same bytes.
slurm_kill_running)
  "$GLINT" farm plan "$animated" --frames 1-240 --chunk 120 --name ring --size 96 --layout exr-cube --threads 1 \
      --out "$work/farm/ring.####.exr" --plan "$work/ring.json" >/dev/null
  expect_code 0 "$GLINT" farm submit "$work/ring.json" --scheduler slurm --cpus-per-task 1 --max-running 1
  job="$(head -n 1 "$work/last.txt")"
  log="$work/logs/ring-${job}_0.log"
  # Task 0 runs alone (--max-running 1): wait for its third frame, then kill it.
  until [ -f "$log" ] && [ "$(grep -c '"event":"frame"' "$log")" -ge 3 ]; do
    scontrol show job "${job}_0" | grep -q 'JobState=COMPLETED' && fail "task 0 finished before it could be killed"
    sleep 0.1
  done
  scancel "${job}_0"
  wait_job "$job"
  scontrol show job "${job}_0" | grep -q 'JobState=CANCELLED' || { scontrol show job "${job}_0" >&2; fail "task 0 was not cancelled"; }
  scontrol show job "${job}_1" | grep -q 'JobState=COMPLETED' || { scontrol show job "${job}_1" >&2; fail "task 1 should complete"; }
  [ ! -e "$work/farm/ring.1-120.manifest.json" ] || fail "the killed chunk wrote its manifest"
  written="$(ls "$work"/farm/ring.0*.exr | wc -l)"
  [ "$written" -lt 240 ] || fail "the killed task wrote every frame"
  # No file of the killed chunk is broken under its final name.
  for f in "$work"/farm/ring.0*.exr; do exrheader "$f" >/dev/null 2>&1 || fail "$f is not a complete EXR"; done
  expect_code 1 "$GLINT" farm verify "$work/ring.json"
  expect_text "ring: 120 of 240 frames complete"
  expect_text "unverified (chunk without manifest): 1-"
  expect_text "resubmit: 1-120"
  expect_code 0 "$GLINT" farm submit "$work/ring.json" --scheduler slurm --frames 1-120 --wait
  expect_code 0 "$GLINT" farm verify "$work/ring.json"
  "$GLINT" bake "$animated" --frames 1-240 --size 96 --layout exr-cube --threads 2 -q --out "$work/single/ring.####.exr"
  same_images "$work/single" "$work/farm" 240
  ;;

# A render planned in chunks (a turntable: each chunk turns as the whole shot does) through
# Slurm, verified, and byte-identical to one glint render; a render's manifest is not a bake's.
slurm_render)
  render_opts=(--size 96x54 --samples 1 --cube-size 64 --turntable)
  expect_code 0 "$GLINT" farm plan render "$animated" --frames 1-12 --chunk 4 --name turn "${render_opts[@]}" \
      --out "$work/farm/turn.####.png" --plan "$work/turn.json"
  expect_text "chunk 2: frames 9-12 (4 files)"
  expect_text "render $animated --out '$work/farm/turn.####.png'"
  expect_text "--turntable-frames 1-12 --frames 9-12 --resume --progress json --manifest $work/farm/turn.9-12.manifest.json"
  grep -q '"command": "render"' "$work/turn.json" || fail "the plan's command is render"
  expect_code 0 "$GLINT" farm submit "$work/turn.json" --scheduler slurm --cpus-per-task 1 --wait
  expect_code 0 "$GLINT" farm verify "$work/turn.json"
  expect_text "turn: 12 of 12 frames complete"
  "$GLINT" render "$animated" --frames 1-12 "${render_opts[@]}" -q --out "$work/single/turn.####.png"
  same_images "$work/single" "$work/farm" 12
  # A frame rendered at another size is caught; so is a chunk whose manifest is a bake's.
  "$GLINT" render "$animated" --frame 6 --size 64x36 --samples 1 --cube-size 64 -q --out "$work/other/turn.####.png"
  cp "$work/other/turn.0006.png" "$work/farm/turn.0006.png"
  expect_code 1 "$GLINT" farm verify "$work/turn.json"
  expect_text "turn.0006.png: frame 6: is 64x36, expected 96x54"
  expect_text "bad: 6"
  # Usage errors of the render options exit 2 and write no plan.
  expect_code 2 "$GLINT" farm plan render "$animated" --frames 1-12 --chunk 4 --size 96 --out "$work/bad/t.####.png" --plan "$work/bad.json"
  expect_text "--size"
  expect_code 2 "$GLINT" farm plan render "$animated" --frames 1-12 --chunk 4 --out "$work/bad/t.####.exr" --plan "$work/bad.json"
  expect_text ".png or .tif"
  expect_code 2 "$GLINT" farm plan render "$animated" --frames 1-12 --out "$work/bad/t.####.png" --plan "$work/bad.json"
  expect_text "--chunk"
  [ ! -e "$work/bad.json" ] || fail "a refused plan wrote a file"
  ;;

# verify catches a missing frame, a truncated file and a frame of another preset; the
# range it reports, resubmitted after --delete-bad, completes the shot.
verify_catches)
  "$GLINT" farm plan "$animated" --frames 1-24 --chunk 8 --name ring "${bake_opts[@]}" \
      --out "$work/farm/ring.####.exr" --plan "$work/ring.json" >/dev/null
  expect_code 0 "$GLINT" farm submit "$work/ring.json" --scheduler slurm --wait
  expect_code 0 "$GLINT" farm verify "$work/ring.json"
  "$GLINT" bake "$PRESETS/angel_ring.json" --frames 20 --size 32 --layout exr-cube -q --out "$work/other/ring.####.exr"
  rm "$work/farm/ring.0007.exr"
  head -c 300 "$work/farm/ring.0012.exr" >"$work/cut.exr" && mv "$work/cut.exr" "$work/farm/ring.0012.exr"
  cp "$work/other/ring.0020.exr" "$work/farm/ring.0020.exr"
  expect_code 1 "$GLINT" farm verify "$work/ring.json"
  expect_text "ring: 21 of 24 frames complete"
  expect_text "missing: 7"
  expect_text "bad: 12,20"
  expect_text "ring.0012.exr: frame 12: not a complete image"
  expect_text "ring.0020.exr: frame 20: its SHA-256 differs from the manifest's"
  expect_text "resubmit: 7,12,20"
  expect_code 1 "$GLINT" farm verify "$work/ring.json" --delete-bad
  expect_text "deleted 2 bad files"
  expect_code 0 "$GLINT" farm submit "$work/ring.json" --scheduler slurm --frames 7,12,20 --wait
  expect_code 0 "$GLINT" farm verify "$work/ring.json"
  "$GLINT" bake "$animated" --frames 1-24 --size 32 --layout exr-cube -q --out "$work/single/ring.####.exr"
  same_images "$work/single" "$work/farm" 24
  # A stale chunk: its manifest says another preset baked it.
  sed -i 's/"sha256": "[0-9a-f]*"/"sha256": "0000"/' "$work/farm/ring.9-16.manifest.json"
  expect_code 1 "$GLINT" farm verify "$work/ring.json"
  expect_text "baked from another preset"
  expect_text "bad: 9-16"
  ;;

# Plans are deterministic; bad ranges, chunk sizes and scheduler options exit 2 with a
# clear message and submit nothing; the OpenCue and Flamenco files hold every chunk.
plan_checks)
  plan=("$GLINT" farm plan "$animated" --frames 1-100 --chunk 30 "${bake_opts[@]}" --out "$work/out/ring.####.exr")
  "${plan[@]}" --plan "$work/a.json" >/dev/null
  "${plan[@]}" --plan "$work/b.json" >/dev/null
  cmp -s "$work/a.json" "$work/b.json" || fail "two plans of the same bake differ"
  expect_code 0 "${plan[@]}" --json
  cmp -s "$work/last.txt" "$work/a.json" || fail "--json prints the plan file"
  grep -q '"frames": "91-100"' "$work/a.json" || fail "the last chunk is 91-100"
  [ "$(grep -c '"manifest":' "$work/a.json")" -eq 4 ] || fail "4 chunks of 30, 30, 30, 10 frames"
  expect_code 0 "${plan[@]}"
  expect_text "chunk 3: frames 91-100 (10 files)"
  expect_text "--frames 91-100 --resume --progress json --manifest $work/out/angel_ring_animated.91-100.manifest.json"

  before="$(jobs_now)"
  expect_code 2 "$GLINT" farm plan "$animated" --frames 1-100 --chunk 0 "${bake_opts[@]}" --out "$work/bad/x.####.exr"
  expect_text "--chunk"
  expect_code 2 "$GLINT" farm plan "$animated" --frames 10-1 --chunk 5 "${bake_opts[@]}" --out "$work/bad/x.####.exr"
  expect_text "--frames"
  expect_code 2 "$GLINT" farm plan "$animated" --frames 1-10 --chunk 5 "${bake_opts[@]}" --out "$work/bad/x.exr"
  expect_text "frame number token"
  expect_code 2 "$GLINT" farm plan "$animated" --frames 1-10 --chunk 5 --name 'a b' "${bake_opts[@]}" --out "$work/bad/x.####.exr"
  expect_text "--name"
  [ ! -e "$work/bad/x.json" ] || fail "a refused plan wrote a file"
  expect_code 2 "$GLINT" farm submit "$work/a.json" --scheduler pbs
  expect_text "unknown scheduler 'pbs'"
  expect_code 2 "$GLINT" farm submit "$work/a.json" --scheduler slurm --partition 'two words'
  expect_text "--partition"
  expect_code 2 "$GLINT" farm submit "$work/a.json" --scheduler slurm --time-limit soon
  expect_text "--time-limit"
  expect_code 2 "$GLINT" farm submit "$work/a.json" --scheduler slurm --dependency last
  expect_text "--dependency"
  expect_code 2 "$GLINT" farm submit "$work/a.json" --scheduler slurm --cpus-per-task 0
  expect_code 2 "$GLINT" farm submit "$work/a.json" --scheduler slurm --frames 101-120
  expect_text "frame 101 is not in the plan (frames 1-100)"
  expect_code 2 "$GLINT" farm submit "$work/a.json" --scheduler opencue --partition gpu
  expect_text "--partition is a Slurm option"
  echo '{"format": "glint-farm-plan", "version": 1, "name": "x"}' >"$work/broken.json"
  expect_code 2 "$GLINT" farm submit "$work/broken.json" --scheduler slurm
  expect_text "broken.json: frames: expected a string"
  expect_code 2 "$GLINT" farm verify "$work/broken.json"
  [ "$(jobs_now)" -eq "$before" ] || fail "a refused submit reached Slurm"
  [ ! -e "$work/a.slurm.sh" ] || fail "a refused submit wrote its script"

  expect_code 0 "$GLINT" farm submit "$work/a.json" --scheduler slurm --dry-run --partition glint \
      --cpus-per-task 2 --time-limit 0:30:00 --dependency 41 --max-running 2
  for line in "#SBATCH --array=0,1,2,3%2" "#SBATCH --partition=glint" "#SBATCH --cpus-per-task=2" \
              "#SBATCH --time=0:30:00" "#SBATCH --dependency=afterok:41" "#SBATCH --requeue"; do expect_text "$line"; done
  expect_text "--frames 31-60 --resume --progress json"
  [ ! -e "$work/a.slurm.sh" ] || fail "--dry-run wrote the script"
  expect_code 0 "$GLINT" farm submit "$work/a.json" --scheduler slurm --dry-run --frames 45,95
  expect_text "#SBATCH --array=1,3"
  expect_code 0 "$GLINT" farm submit "$work/a.json" --scheduler opencue
  expect_text "$work/a.opencue.py"
  expect_code 0 "$GLINT" farm submit "$work/a.json" --scheduler flamenco
  for f in "$work/a.opencue.py" "$work/a.flamenco.js"; do
    [ "$(grep -c '"--frames","[0-9-]*","--resume"' "$f")" -eq 4 ] || fail "$f does not hold the 4 chunks"
    grep -qF '"--frames","61-90","--resume","--progress","json","--manifest"' "$f" || fail "$f: chunk 61-90"
  done
  [ "$(jobs_now)" -eq "$before" ] || fail "opencue/flamenco/--dry-run reached Slurm"
  ;;

# glint farm submit --wait never waits silently on a job that cannot finish: a job whose
# pending tasks are held (here by the admin, as Slurm holds tasks whose launch failed) stops
# the wait with the tasks and the reason; failed tasks end it with exit 1 and their logs;
# tasks pending longer than --max-pending stop it; on a terminal one status line is
# updated in place.
wait_stops)
  "$GLINT" farm plan "$animated" --frames 1-240 --chunk 20 --name ring --size 96 --layout exr-cube --threads 1 \
      --out "$work/farm/ring.####.exr" --plan "$work/ring.json" >/dev/null
  "$GLINT" farm submit "$work/ring.json" --scheduler slurm --cpus-per-task 1 --max-running 1 --wait >"$work/held.txt" 2>&1 &
  waiter=$!
  until [ -s "$work/held.txt" ]; do sleep 0.1; done
  job="$(head -n 1 "$work/held.txt")"
  until squeue -h -j "$job" -t PENDING -o %i | grep -q .; do sleep 0.1; done
  scontrol hold "$job"
  got=0
  wait "$waiter" || got=$?
  [ "$got" -eq 1 ] || { cat "$work/held.txt" >&2; fail "--wait on a held job exited $got, expected 1"; }
  grep -q "glint farm: job $job: cannot finish: tasks .*): held: JobHeldAdmin" "$work/held.txt" ||
    { cat "$work/held.txt" >&2; fail "the wait did not name the held tasks"; }
  grep -q "release it (scontrol release $job) or cancel it (scancel $job)" "$work/held.txt" || fail "no way out named"
  scancel "$job"
  wait_job "$job"

  # Tasks that fail (the preset was broken after the plan was made): exit 1, each named with its log.
  cp "$animated" "$work/broken.json"
  cp "$PRESETS/hair_sample.obj" "$work/"   # the mesh beside the preset (docs/security.md)
  "$GLINT" farm plan "$work/broken.json" --frames 1-6 --chunk 2 --name broken --size 16 --layout exr-cube \
      --out "$work/farm2/b.####.exr" --plan "$work/broken.plan.json" >/dev/null
  echo '{ "format": "glint-preset", ' >"$work/broken.json"
  expect_code 1 "$GLINT" farm submit "$work/broken.plan.json" --scheduler slurm --wait
  job="$(head -n 1 "$work/last.txt")"
  expect_text "glint farm: job $job: task 0 (frames 1,2): FAILED (NonZeroExitCode), exit 2; log $work/logs/broken-${job}_0.log"
  expect_text "glint farm: job $job: 0 of 3 tasks completed; tasks 0-2 (frames 1-6) did not"

  # Pending for longer than --max-pending (a dependency on a job that is held).
  other="$(sbatch --parsable --hold --wrap true)"
  cp "$animated" "$work/dep.json"
  "$GLINT" farm plan "$work/dep.json" --frames 1-4 --chunk 2 --name dep --size 16 --layout exr-cube \
      --out "$work/farm3/d.####.exr" --plan "$work/dep.plan.json" >/dev/null
  expect_code 1 "$GLINT" farm submit "$work/dep.plan.json" --scheduler slurm --dependency "$other" --wait --max-pending 3s
  job="$(head -n 1 "$work/last.txt")"
  expect_text "glint farm: job $job: cannot finish: tasks 0,1 (frames 1-4): PENDING (Dependency) for more than 3s (--max-pending)"
  expect_code 2 "$GLINT" farm submit "$work/dep.plan.json" --scheduler slurm --max-pending soon --wait
  expect_text "--max-pending"
  expect_code 2 "$GLINT" farm submit "$work/dep.plan.json" --scheduler slurm --max-pending 5m
  expect_text "needs --wait"
  scancel "$job" "$other"

  # On a terminal: one line updated in place ("\r" and erase-line), no line per change.
  script -qec "'$GLINT' farm submit '$work/dep.plan.json' --scheduler slurm --wait" /dev/null >"$work/tty.txt" 2>&1 || true
  grep -q $'\r\033\[K' "$work/tty.txt" || { cat -v "$work/tty.txt" >&2; fail "no line updated in place on a terminal"; }
  grep -q "all 2 tasks completed" "$work/tty.txt" || { cat -v "$work/tty.txt" >&2; fail "the terminal's wait did not end"; }
  ;;

# A second cluster beside the fixture's: its folder's path is long (the step sockets live
# in a short folder of their own, so tasks still launch), it picks ports of its own, and
# jobs on both clusters at once complete. Its watcher stops it when the watched process ends.
two_clusters)
  : "${SLURM_LOCAL:?}"
  second="$work/a-folder-name-long-enough-that-slurmd-could-never-create-its-step-sockets-under-it/slurm"
  sleep 100000 &
  watched=$!
  cleanup_hooks+=("kill $watched 2>/dev/null; GLINT_SLURM_DIR='$second' bash '$SLURM_LOCAL' stop >/dev/null 2>&1")
  GLINT_SLURM_DIR="$second" bash "$SLURM_LOCAL" start --watch "$watched" >"$work/start.txt" 2>&1 ||
    { cat "$work/start.txt" >&2; fail "the second cluster did not start"; }
  conf2="$second/slurm.conf"
  port1="$(sed -n 's/^SlurmctldPort=//p' "$SLURM_CONF")"
  port2="$(sed -n 's/^SlurmctldPort=//p' "$conf2")"
  [ -n "$port1" ] && [ -n "$port2" ] && [ "$port1" != "$port2" ] || fail "the clusters share port $port1"
  [ ${#second} -gt 100 ] || fail "the second cluster's folder is not long"
  for c in 1 2; do
    "$GLINT" farm plan "$animated" --frames 1-24 --chunk 8 --name "ring$c" "${bake_opts[@]}" \
        --out "$work/farm$c/ring.####.exr" --plan "$work/ring$c.json" >/dev/null
  done
  "$GLINT" farm submit "$work/ring1.json" --scheduler slurm --wait >"$work/one.txt" 2>&1 & one=$!
  SLURM_CONF="$conf2" "$GLINT" farm submit "$work/ring2.json" --scheduler slurm --wait >"$work/two.txt" 2>&1 & two=$!
  wait "$one" || { cat "$work/one.txt" >&2; fail "the job on the first cluster failed"; }
  wait "$two" || { cat "$work/two.txt" "$second/log/slurmd.log" >&2; fail "the job on the second cluster failed"; }
  expect_code 0 "$GLINT" farm verify "$work/ring1.json"
  expect_code 0 "$GLINT" farm verify "$work/ring2.json"
  same_images "$work/farm1" "$work/farm2" 24
  # The watched process ends: the watcher stops the cluster and removes its folders.
  runtime="$(cat "$second/runtime")"
  daemons="$(cat "$second/slurmctld.pid" "$second/slurmd.pid" "$runtime/munge/munged.pid")"
  kill "$watched"
  while [ -e "$second" ] || [ -e "$runtime" ]; do sleep 0.5; done
  for pid in $daemons; do kill -0 "$pid" 2>/dev/null && fail "daemon $pid of the second cluster still runs"; done
  ;;

*) fail "unknown test $test_name" ;;
esac
echo "ok: $test_name"
