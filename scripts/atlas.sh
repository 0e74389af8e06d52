#!/usr/bin/env bash
# The speed/accuracy atlas (docs/tradeoffs.md), regenerated in one command:
#   scripts/atlas.sh
# 1. builds the release preset and runs `gloam bench --sweep bench/atlas.json` (320x180, the
#    courtyard + three shared glTF scenes) -> docs/data/atlas_320x180.{json,csv,txt}, and
#    bench/atlas_screen.json (guard band x depth layers) -> docs/data/atlas_screen_320x180.*,
#    plotted by scripts/screen_plots.sh;
# 2. plots the CSV (scripts/plots.sh, gnuplot) -> docs/img/tradeoff_*.svg, docs/img/lights.svg;
# 3. contact sheets with oiiotool (openimageio-tools) -> docs/img/contact_<scene>_{ao,ssr}.png:
#    reference | fast | balanced | quality | |quality - reference| x 4 (reflections x 3).
# About 8 minutes on the 2-vCPU machine (lavapipe), plus the build. Needs ../shared/assets/gltf.
# GLOAM_BUILD=build/ci uses an existing build directory instead of the release preset's.
set -euo pipefail
cd "$(dirname "$0")/.."
export LP_NUM_THREADS="${LP_NUM_THREADS:-2}"
for tool in gnuplot oiiotool; do
  command -v "$tool" >/dev/null ||
    { echo "atlas.sh: $tool not found (Debian: gnuplot-nox, openimageio-tools)" >&2; exit 2; }
done
start=$(date +%s)
build="${GLOAM_BUILD:-build/release}"
if [[ ! -f "$build/CMakeCache.txt" ]]; then cmake --preset release >/dev/null; fi
cmake --build "$build" --target gloam_cli
gloam="$build/samples/gloam/gloam"
images=out/atlas
rm -rf "$images"
mkdir -p "$images" docs/data docs/img
"$gloam" bench --sweep bench/atlas.json --json docs/data/atlas_320x180.json \
  --images "$images" | tee docs/data/atlas_320x180.txt
scripts/plots.sh docs/data/atlas_320x180.csv docs/img
# What the screen lacks (docs/tradeoffs.md): guard band and second depth layer as knobs.
"$gloam" bench --sweep bench/atlas_screen.json --json docs/data/atlas_screen_320x180.json |
  tee docs/data/atlas_screen_320x180.txt
scripts/screen_plots.sh docs/data/atlas_screen_320x180.csv docs/img

# Contact sheets: one row per scene and effect, each tile labelled when a font is at hand.
font=/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf
args=()
tile() {  # tile TEXT FILE CHANNELS...: append one labelled tile to `args`
  local text="$1"
  shift
  args+=("$@" --clamp:min=0:max=1)
  [[ -f "$font" ]] && args+=("--text:x=4:y=14:size=12:color=1,0.2,0.2:font=$font" "$text")
  return 0
}
sheet() {  # sheet SCENE KIND CHANNELS REFERENCE_FILE PRESET_PREFIX [GAIN]
  local scene="$1" kind="$2" ch="$3" ref="$4" prefix="$5" gain="${6:-1}"
  [[ -f "$ref" && -f "${prefix}_quality.exr" ]] || return 0
  local out="docs/img/contact_${scene}_${kind}.png" refch="$ch"
  [[ "$kind" == ssr ]] && refch="reflection.R,reflection.G,reflection.B"
  args=()
  tile reference "$ref" --ch "$refch" --chnames R,G,B --mulc "$gain"
  for p in fast balanced quality; do
    tile "$p" "${prefix}_$p.exr" --ch "$ch" --chnames R,G,B --mulc "$gain"
  done
  tile "|quality - reference| x 4" "${prefix}_quality.exr" --ch "$ch" --chnames R,G,B \
    "$ref" --ch "$refch" --chnames R,G,B --absdiff --mulc 4
  oiiotool "${args[@]}" --mosaic:pad=2 5x1 -d uint8 -o "$out"
  echo "atlas.sh: $out"
}
for ref in "$images"/*_ao_reference.exr; do
  scene="$(basename "$ref" _ao_reference.exr)"
  sheet "$scene" ao "ao.Y,ao.Y,ao.Y" "$ref" "$images/${scene}_ssao"
done
for ref in "$images"/*_ssr_reference.exr; do
  scene="$(basename "$ref" _ssr_reference.exr)"
  sheet "$scene" ssr "reflection.R,reflection.G,reflection.B" "$ref" "$images/${scene}_ssr_hiz" 3
done
echo "atlas.sh: done in $(( $(date +%s) - start )) s"
