#!/usr/bin/env bash
# Sets up, builds and opens Glint Studio on the bundled hair sample (docs/studio.md).
#   bash scripts/run-studio.sh [FILE]            a preset or mesh to open instead
#   bash scripts/run-studio.sh --screenshot OUT.png
# Without a display (no $DISPLAY / $WAYLAND_DISPLAY), it runs under xvfb-run: useful with
# --screenshot; an interactive session needs a display.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bash "$root/scripts/build.sh" "$root/build" -DGLINT_BUILD_TESTS=OFF -DGLINT_BUILD_BENCHMARKS=OFF
studio="$root/build/app/studio/glint-studio"
if [[ -z "${DISPLAY:-}" && -z "${WAYLAND_DISPLAY:-}" ]]; then
  exec xvfb-run -a -s "-screen 0 1600x1000x24" "$studio" "$@"
fi
exec "$studio" "$@"
