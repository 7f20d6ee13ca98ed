#!/usr/bin/env bash
# Configures and builds Glint. Usage: scripts/build.sh [BUILD_DIR] [extra cmake args...]
# Installs the dependencies first (scripts/setup-deps.sh, idempotent).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${1:-$root/build}"
shift || true
bash "$root/scripts/setup-deps.sh"
cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo "$@" >/dev/null
cmake --build "$build" -j "$(nproc)"
