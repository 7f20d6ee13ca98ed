#!/usr/bin/env bash
# tests/engines/three/perf.py at the sizes and on the backends the three.js target is
# measured at (docs/engines/three.md, "Performance"): 640x480 and 1280x720, on llvmpipe
# (ANGLE over EGL) and on SwiftShader, one package exported by GLINT from PRESET's frame 1.
#   tests/engines/three/perf_matrix.sh GLINT PRESET OUT_DIR [--mode direct|baked] [perf.py options]
# Writes OUT_DIR/package and prints perf.py's report of each run. Not a test.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
glint="$1" preset="$2" out="$3"
shift 3
mode=direct
if [[ "${1:-}" == "--mode" ]]; then mode="$2"; shift 2; fi
mkdir -p "$out"
out="$(cd "$out" && pwd)"
"$glint" export "$preset" --target three --mode "$mode" --frames 1 --out "$out/package" --force -q
mesh="$(dirname "$preset")/hair_sample.obj"
cp "$mesh" "$out/hair_sample.obj"
for angle in gl-egl swiftshader; do
    for size in 640x480 1280x720; do
        echo "== $angle $size"
        python3 "$here/perf.py" --root "$out" --three "$here/../web/node_modules/three" --pkg /package/ \
            --obj /hair_sample.obj --angle "$angle" --size "$size" "$@"
    done
done
