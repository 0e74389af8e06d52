#!/usr/bin/env bash
# Re-renders the golden EXRs of tests/golden/ with the release build. Look at the PNGs it
# writes next to them (out/goldens/) before committing a changed golden.
set -euo pipefail
cd "$(dirname "$0")/.."
export LP_NUM_THREADS="${LP_NUM_THREADS:-2}"
cmake --preset release >/dev/null
cmake --build --preset release
mkdir -p out/goldens
./build/release/samples/gloam/gloam render --width 320 --height 180 --lights 64 --aov all \
  --out tests/golden/courtyard_320x180.exr --png out/goldens/courtyard_320x180.png
./build/release/samples/gloam/gloam render --demo glass --width 160 --height 90 --lights 16 \
  --ssr-fallback sky --aov all \
  --out tests/golden/glass_160x90.exr --png out/goldens/glass_160x90.png
for model in MetalRoughSpheresNoTextures AlphaBlendModeTest NormalTangentTest OrientationTest \
             TextureCoordinateTest WaterBottle ToyCar LightsPunctualLamp; do
  ./build/release/samples/gloam/gloam render --width 160 --height 90 --aov all \
    --scene ../shared/assets/gltf/$model/glTF/$model.gltf \
    --out tests/golden/${model}_160x90.exr --png out/goldens/${model}_160x90.png
done
echo "updated tests/golden/*.exr"
