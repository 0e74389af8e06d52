#!/usr/bin/env bash
# The README's two commands, for a fresh Debian 12 machine (root, or a user with sudo):
#   scripts/dev.sh demo   install missing packages, build, render the demo scene to
#                         out/demo.exr + out/demo.png
#   scripts/dev.sh test   install missing packages, build (warnings are errors), run ctest
set -euo pipefail
cd "$(dirname "$0")/.."

PACKAGES=(cmake ninja-build g++ pkg-config
  libvulkan-dev mesa-vulkan-drivers vulkan-validationlayers glslang-tools
  libglm-dev libtinygltf-dev libopenexr-dev libpng-dev libgtest-dev libcli11-dev nlohmann-json3-dev
  openimageio-tools libembree-dev clang-14 libclang-rt-14-dev libspirv-cross-c-shared-dev graphviz
  libglfw3-dev libimgui-dev xvfb xauth libx11-dev
  gnuplot-nox)  # gnuplot: scripts/atlas.sh's plots (docs/tradeoffs.md), no test needs it

install_missing() {
  local missing=()
  for p in "${PACKAGES[@]}"; do
    if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
      missing+=("$p")
    fi
  done
  if ((${#missing[@]} == 0)); then return; fi
  echo "dev.sh: installing Debian packages: ${missing[*]}"
  local sudo=()
  if [[ $(id -u) -ne 0 ]]; then sudo=(sudo); fi
  "${sudo[@]}" apt-get update -q
  DEBIAN_FRONTEND=noninteractive "${sudo[@]}" apt-get install -y -q --no-install-recommends \
    "${missing[@]}"
}

# lavapipe uses every core by default; pin it so runs behave the same on shared machines.
export LP_NUM_THREADS="${LP_NUM_THREADS:-2}"
jobs="$(nproc)"

case "${1:-}" in
  demo)
    install_missing
    cmake --preset release >/dev/null
    cmake --build --preset release -j "$jobs"
    mkdir -p out
    ./build/release/samples/gloam/gloam render --out out/demo.exr --png out/demo.png \
      --stats out/demo.json "${@:2}"
    ;;
  test)
    install_missing
    cmake --preset ci >/dev/null
    cmake --build --preset ci -j "$jobs"
    ctest --preset ci -j "$jobs" "${@:2}"
    ;;
  *)
    echo "usage: scripts/dev.sh demo|test [extra arguments]" >&2
    exit 2
    ;;
esac
