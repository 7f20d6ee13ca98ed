#!/usr/bin/env bash
# Writes what Glint makes from every bundled and test preset into one folder, so that a
# change meant to keep the outputs can be checked byte for byte against a snapshot taken
# before it:
#
#   scripts/snapshot-outputs.sh BUILD_DIR out/snap-before      # before the change
#   scripts/snapshot-outputs.sh BUILD_DIR out/snap-after       # after it
#   scripts/snapshot-outputs.sh --compare out/snap-before out/snap-after
#
# For each preset (resources/presets, tests/data/presets, tests/data/fixtures, the engine
# shots of tests/engines/data, and the generated ones below):
#   bake/      CPU bakes: an OpenEXR float cube (odd face size, every bit of the floats),
#              the six 8-bit PNG faces, a 16-bit lat-long, at the preset's frames
#              and once with a point light and another camera
#   render/    glint render (EGL, llvmpipe here): cube and direct lookup, highlight and
#              final views, 8-bit PNG
#   export/    glint export for every target, direct and baked mode
# The generated presets (written by this script into SNAP/presets) reach what the
# bundled ones do not: every operation (translate, rotate, scale, split, square) chained
# on several layers with add, screen and over, animated operation parameters, a point
# light, a shape across the u seam, gamma below 1.
# --compare prints every file that differs or is missing on one side (exit 1 if any).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"

if [[ "${1:-}" == "--compare" ]]; then
    a="$2" b="$3"
    status=0
    while IFS= read -r f; do
        if [[ ! -e "$b/$f" ]]; then echo "only in $a: $f"; status=1
        elif ! cmp -s "$a/$f" "$b/$f"; then echo "differs: $f"; status=1; fi
    done < <(cd "$a" && find . -type f ! -name '*.log' ! -path './presets/*' | sort)
    while IFS= read -r f; do
        [[ -e "$a/$f" ]] || { echo "only in $b: $f"; status=1; }
    done < <(cd "$b" && find . -type f ! -name '*.log' ! -path './presets/*' | sort)
    [[ $status == 0 ]] && echo "identical: every file of $a is in $b with the same bytes"
    exit $status
fi

build="$(cd "${1:?usage: snapshot-outputs.sh BUILD_DIR OUT_DIR}" && pwd)"
out="${2:?usage: snapshot-outputs.sh BUILD_DIR OUT_DIR}"
glint="$build/app/glint"
res="$build/resources"
[[ -x "$glint" ]] || { echo "no $glint: build first" >&2; exit 2; }
rm -rf "$out"
mkdir -p "$out/presets"
out="$(cd "$out" && pwd)"
p="$out/presets"

# The presets, copied next to the sample hair so that their meshes resolve.
cp "$res/hair_sample.obj" "$p/"
for f in "$root"/resources/presets/*.json; do cp "$f" "$p/res_$(basename "$f")"; done
for f in minimal two_layers; do cp "$root/tests/data/presets/$f.json" "$p/test_$f.json"; done
for f in "$root"/tests/data/fixtures/pre-operations/*.json; do
    [[ "$(basename "$f")" == expected.json ]] || cp "$f" "$p/fixture_$(basename "$f")"
done
cp "$root/tests/engines/data/engine_shots.json" "$p/engine_shots.json"

# The generated presets: the engine shots with operations on two layers (as the Blender
# test builds them), then every operation on three layers, animated, with a point light.
python3 - "$p" <<'PY'
import copy, json, sys
d = sys.argv[1]
base = json.load(open(d + "/engine_shots.json"))

def ops_preset(gamma, square, point):
    j = copy.deepcopy(base)
    nodes = j["nodes"]
    ring2 = copy.deepcopy(nodes[0]); ring2["id"] = "ring2"
    ring2["params"].update(blend="screen", color=[0.3, 0.55, 1.0], alpha_light=0.3, beta_light=0.25)
    ring2["animation"] = {}
    nodes.append(ring2)
    nodes.append({"id": "turn", "type": "rotate", "params": {"pivot_u": 0.5, "pivot_v": 0.62, "angle": 25},
                  "inputs": {"layer": "ring"},
                  "animation": {"angle": {"keys": [{"time": 1, "value": 25}, {"time": 6, "value": -40}]}}})
    nodes.append({"id": "cut", "type": "split", "params": {"pivot_u": 0.5, "pivot_v": 0.62, "angle": 90, "gap": 0.03},
                  "inputs": {"layer": "turn"}})
    nodes.append({"id": "down", "type": "translate", "params": {"du": 0.03, "dv": -0.12}, "inputs": {"layer": "ring2"}})
    nodes.append({"id": "wide", "type": "scale", "params": {"pivot_u": 0.5, "pivot_v": 0.5, "angle": 10, "scale": 1.3},
                  "inputs": {"layer": "down"},
                  "animation": {"scale": {"keys": [{"time": 1, "value": 0.6}, {"time": 6, "value": 2.5}]}}})
    layers = ["cut", "wide"]
    if square:
        spot = copy.deepcopy(nodes[0]); spot["id"] = "spot"
        spot["params"].update(blend="over", color=[1.0, 0.4, 0.2], intensity=1.5,
                              shape=[{"points": [[0.95, 0.45], [1.08, 0.47], [1.05, 0.58], [0.93, 0.55]]}])
        spot["animation"] = {}
        nodes.append(spot)
        nodes.append({"id": "box", "type": "square", "params": {"amount": 0.8}, "inputs": {"layer": "spot"},
                      "animation": {"amount": {"keys": [{"time": 1, "value": 0.0}, {"time": 6, "value": 1.0}]}}})
        layers.append("box")
    for n in nodes:
        if n["id"] == "sphere": n["inputs"]["layers"] = layers
        if n["id"] == "shade": n["params"]["gamma"] = gamma
    if point:
        j["scene"]["light"] = {"type": "point", "position": [1.5, 3.0, 2.5]}
    return j

json.dump(ops_preset(1.0, False, False), open(d + "/gen_ops.json", "w"), indent=1)
json.dump(ops_preset(0.7, True, True), open(d + "/gen_ops_all.json", "w"), indent=1)
PY

frames_of() {   # the frames each preset is baked and rendered at
    case "$1" in
        res_angel_ring_animated|fixture_angel_ring_animated) echo "1,12,24,37,48" ;;
        engine_shots|gen_ops|gen_ops_all) echo "1-6" ;;
        *) echo "1" ;;
    esac
}

mkdir -p "$out/bake" "$out/render" "$out/export"
for preset in "$p"/*.json; do
    name="$(basename "$preset" .json)"
    fr="$(frames_of "$name")"
    b="$out/bake/$name"
    mkdir -p "$b"
    "$glint" bake "$preset" --size 49 --frames "$fr" --layout exr-cube --format exr --depth float \
        --out "$b/cube.####.exr" -q --threads 2 > "$b/bake.log" 2>&1 || echo "bake $name: exit $?" >> "$b/status"
    "$glint" bake "$preset" --size 32 --frames "$fr" --out "$b/face_{face}.####.png" -q --threads 2 \
        >> "$b/bake.log" 2>&1 || echo "png $name: exit $?" >> "$b/status"
    "$glint" bake "$preset" --size 40 --frames "$fr" --layout latlong --depth 16 --out "$b/latlong.####.png" -q \
        >> "$b/bake.log" 2>&1 || echo "latlong $name: exit $?" >> "$b/status"
    "$glint" bake "$preset" --size 33 --frames "$fr" --layout exr-cube --format exr --depth float \
        --camera 1.2,2.1,-3.4 --light 2,4,-1 --out "$b/moved.####.exr" -q >> "$b/bake.log" 2>&1 \
        || echo "moved $name: exit $?" >> "$b/status"

    r="$out/render/$name"
    mkdir -p "$r"
    mesh=()
    grep -q '"mesh"' "$preset" || mesh=(--mesh "$p/hair_sample.obj" --fit)
    for lookup in cube direct; do
        for view in highlight final; do
            "$glint" render "$preset" --frames "$fr" --size 96x72 --samples 1 --cube-size 64 --lookup "$lookup" \
                --view "$view" "${mesh[@]}" --out "$r/${lookup}_${view}.####.png" -q > "$r/${lookup}_${view}.log" 2>&1 \
                || echo "render $lookup $view: exit $?" >> "$r/status"
        done
    done
done

# Exports: the presets that direct mode takes (every layer's points move with weight 1).
for name in res_angel_ring res_angel_ring_animated engine_shots gen_ops gen_ops_all test_two_layers; do
    preset="$p/$name.json"
    fr="$(frames_of "$name")"
    [[ "$fr" == *,* ]] && fr="1-3"
    for target in glsl hlsl godot blender three; do
        for mode in direct baked; do
            e="$out/export/$name/${target}_$mode"
            mkdir -p "$(dirname "$e")"
            "$glint" export "$preset" --target "$target" --mode "$mode" --frames "$fr" --mask-size 64 --cube-size 24 \
                --out "$e" --force -q > "$e.log" 2>&1 || echo "$target $mode: exit $?" >> "$out/export/$name/status"
        done
    done
done
echo "snapshot in $out: $(find "$out" -type f ! -name '*.log' ! -path '*/presets/*' | wc -l) files"
