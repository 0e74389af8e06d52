#!/usr/bin/env bash
# The contact strip of temporal reuse along the orbit with its error maps (docs/temporal.md):
#   scripts/temporal_strip.sh [OUT_DIR]          (default docs/img; GLOAM_BUILD=build/ci)
# For frames 1, 8 and 16 of `--path orbit` at 320x180 with the fast preset: the ray-traced AO
# of that frame's camera (`gloam reference --frames N --path orbit`, 256 rays), the single
# frame's AO, its error |AO - reference| x 4, the temporal AO (`--temporal ao`) and its error.
# Writes temporal_strip_orbit_errors.png (columns: frames; rows: reference, single, single
# error, temporal, temporal error). Needs oiiotool (Debian: openimageio-tools).
set -euo pipefail
cd "$(dirname "$0")/.."
out="${1:-docs/img}"
gloam="${GLOAM_BUILD:-build/ci}/samples/gloam/gloam"
[[ -x "$gloam" ]] || { echo "temporal_strip.sh: no $gloam (build first)" >&2; exit 2; }
command -v oiiotool >/dev/null || { echo "temporal_strip.sh: oiiotool not found" >&2; exit 2; }
mkdir -p "$out"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
size=(--width 320 --height 180)
frames=(1 8 16)
for n in "${frames[@]}"; do
  "$gloam" reference "${size[@]}" --ao --rays 256 --frames "$n" --path orbit \
    --out "$tmp/ref$n.exr" >/dev/null
  oiiotool "$tmp/ref$n.exr" --ch ao_reference.Y --chnames Y -d uint8 -o "$tmp/ref$n.png"
  for v in single temporal; do
    extra=()
    [[ $v == temporal ]] && extra=(--temporal ao)
    "$gloam" render "${size[@]}" --preset fast --frames "$n" --path orbit "${extra[@]}" \
      --aov ao --out "$tmp/$v$n.exr" >/dev/null 2>&1
    oiiotool "$tmp/$v$n.exr" --ch ao.Y --chnames Y -d uint8 -o "$tmp/$v$n.png"
    oiiotool "$tmp/$v$n.exr" --ch ao.Y --chnames Y "$tmp/ref$n.exr" --ch ao_reference.Y \
      --chnames Y --sub --abs --mulc 4 -d uint8 -o "$tmp/${v}_err$n.png"
  done
done
tiles=()
for row in ref single single_err temporal temporal_err; do
  for n in "${frames[@]}"; do tiles+=("$tmp/$row$n.png"); done
done
oiiotool "${tiles[@]}" --mosaic:pad=4 3x5 -o "$out/temporal_strip_orbit_errors.png"
echo "temporal_strip.sh: wrote $out/temporal_strip_orbit_errors.png"
