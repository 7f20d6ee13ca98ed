#!/usr/bin/env bash
# Installs Glint's build and test dependencies from Debian 12's apt repositories.
# Idempotent: packages already present are skipped, apt is only touched when needed.
set -euo pipefail

PACKAGES=(
  build-essential cmake ninja-build pkg-config git
  libglm-dev libopenmesh-dev libopenimageio-dev openimageio-tools libassimp-dev openexr libopenexr-dev libpng-dev zlib1g-dev
  nlohmann-json3-dev libcli11-dev
  libgtest-dev libgmock-dev libbenchmark-dev assimp-testmodels libcgal-demo
  libepoxy-dev libegl-dev libegl-mesa0 libgl1-mesa-dri libgl-dev libglfw3-dev
  qt6-base-dev libqt6opengl6-dev fonts-dejavu-core xvfb xauth
  clang-14 libclang-rt-14-dev libfuzzer-14-dev
  slurm-wlm munge
  glslang-tools spirv-cross
  # The real clients of glint export's tests (label engines, docs/engines.md).
  godot3 blender chromium
)

missing=()
for p in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

# three.js for the three.js target's tests, and MToon (@pixiv/three-vrm-materials-mtoon)
# for its benchmark, from npm at the versions package-lock.json pins.
web="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)/tests/engines/web"
install_web() {
  if [ ! -f "$web/node_modules/three/package.json" ] ||
     [ ! -f "$web/node_modules/@pixiv/three-vrm-materials-mtoon/package.json" ]; then
    echo "setup-deps: installing three.js and MToon into tests/engines/web (npm ci)"
    (cd "$web" && npm ci --no-audit --no-fund --loglevel=error)
  fi
}

if [ ${#missing[@]} -eq 0 ]; then
  echo "setup-deps: all ${#PACKAGES[@]} packages present"
  install_web
  exit 0
fi

SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
echo "setup-deps: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
install_web
