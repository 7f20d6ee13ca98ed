#!/usr/bin/env bash
# Regenerates the seed paper's Figure 1 on the bundled hair sample with `glint render`:
#   docs/images/figure1_viewpoints.png  the angel ring from three viewpoints around the
#       head with (alpha_v, alpha_l, beta_v, beta_l, gamma) = (1, 0, 1, 0, 1): the
#       highlight follows the view;
#   docs/images/figure1_gamma.png  one view with gamma = 0, 0.9 and 1 side by side (true
#       normal detail versus the simplified, sphere-like highlight).
# Usage: bash scripts/make-figure.sh [BUILD_DIR]   (default: build/, built if needed)
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${1:-$root/build}"
if [ ! -x "$build/app/glint" ]; then
  bash "$root/scripts/build.sh" "$build" -DGLINT_BUILD_TESTS=OFF
fi
glint="$build/app/glint"
preset="$build/resources/angel_ring.json"
out="$root/out/figure"
mkdir -p "$out" "$root/docs/images"
common=(--size 480x420 --cube-size 512 -q)

# Three viewpoints around the head: left, front, right, a little from above.
"$glint" render "$preset" "${common[@]}" --orbit -55,18,5.6 --out "$out/view_left.png"
"$glint" render "$preset" "${common[@]}" --orbit 0,18,5.6 --out "$out/view_front.png"
"$glint" render "$preset" "${common[@]}" --orbit 55,18,5.6 --out "$out/view_right.png"

# One view, three gammas.
for g in 0 0.9 1; do
  "$glint" render "$preset" "${common[@]}" --orbit 30,18,5.6 --gamma "$g" --out "$out/gamma_$g.png"
done

oiiotool "$out/view_left.png" "$out/view_front.png" "$out/view_right.png" --mosaic:pad=6 3x1 \
  -d uint8 -o "$root/docs/images/figure1_viewpoints.png"
oiiotool "$out/gamma_0.png" "$out/gamma_0.9.png" "$out/gamma_1.png" --mosaic:pad=6 3x1 \
  -d uint8 -o "$root/docs/images/figure1_gamma.png"
echo "wrote $root/docs/images/figure1_viewpoints.png and $root/docs/images/figure1_gamma.png"
