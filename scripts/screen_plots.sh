#!/usr/bin/env bash
# Plots of "what the screen lacks" (docs/ssao.md, docs/ssr.md, docs/tradeoffs.md) with gnuplot:
#   - AO MAE in the border band against the guard band, per scene (atlas_screen sweep);
#   - AO MAE in the halo band with one and two depth layers, per scene (same sweep);
#   - the share of SSR mirror pixels within 0.1 of the reference per case, for no fallback, the
#     sky and the probe (docs/data/ssr_fallback_cases_640x360.dat).
#   scripts/screen_plots.sh [CSV] [OUT_DIR]  (defaults: docs/data/atlas_screen_320x180.csv, docs/img)
set -euo pipefail
cd "$(dirname "$0")/.."
csv="${1:-docs/data/atlas_screen_320x180.csv}"
out="${2:-docs/img}"
cases=docs/data/ssr_fallback_cases_640x360.dat
command -v gnuplot >/dev/null || { echo "screen_plots.sh: gnuplot not found (Debian: gnuplot-nox)" >&2; exit 2; }
[[ -f "$csv" ]] || { echo "screen_plots.sh: no CSV '$csv' (run scripts/atlas.sh)" >&2; exit 2; }
mkdir -p "$out"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT

# The SSAO group's runs: scene band layers border halo (the balanced preset is band 0, 1 layer).
awk -F, -v dir="$tmp" '
NR == 1 { for (i = 1; i <= NF; ++i) c[$i] = i; next }
$c["group"] == "ssao_screen" && ($c["preset"] == "" || $c["preset"] == "balanced") {
  s = substr($c["scene"], 1, 12)
  if ($c["depth_layers"] == 1) print $c["guard_band"], $c["ao_mae_border"] > (dir "/band_" s ".dat")
  if ($c["guard_band"] == 0) print $c["depth_layers"], $c["ao_mae_halo"] > (dir "/layers_" s ".dat")
}' "$csv"
for f in "$tmp"/band_*.dat "$tmp"/layers_*.dat; do sort -g -u -o "$f" "$f"; done

plots=""
for f in "$tmp"/band_*.dat; do
  s="$(basename "$f" .dat)"; s="${s#band_}"
  plots+="${plots:+, }'$f' using 1:2 with linespoints lw 2 title '$s'"
done
gnuplot <<GP
set terminal svg size 560,340 font 'sans,9' background rgb 'white'
set output '$out/guard_band_border.svg'
set title 'AO error in the border band against the guard band (balanced, 320x180)'
set xlabel 'guard band (px per side)'
set ylabel 'AO MAE, border band'
set xtics (0, 16, 32)
set key outside right
set grid
plot $plots
GP

# Halo band, one and two layers: one row per scene.
for f in "$tmp"/layers_*.dat; do
  s="$(basename "$f" .dat)"; s="${s#layers_}"
  awk -v s="$s" 'NR == 1 { a = $2 } NR == 2 { b = $2 } END { print s, a, b }' "$f"
done >"$tmp/halo.dat"
gnuplot <<GP
set terminal svg size 560,340 font 'sans,9' background rgb 'white'
set output '$out/depth_layers_halo.svg'
set title 'AO error in the halo band, one and two depth layers (balanced, 320x180)'
set ylabel 'AO MAE, halo band'
set yrange [0:*]
set style data histograms
set style histogram clustered gap 1
set style fill solid 0.8 border -1
set key outside right
set grid ytics
plot '$tmp/halo.dat' using 2:xtic(1) title '1 layer', '' using 3 title '2 layers'
GP

gnuplot <<GP
set terminal svg size 760,360 font 'sans,9' background rgb 'white'
set output '$out/ssr_fallback_cases.svg'
set title 'SSR mirror pixels within 0.1 of the reference, by case (balanced, 640x360)'
set ylabel 'share within 0.1'
set yrange [0:1.05]
set style data histograms
set style histogram clustered gap 1
set style fill solid 0.8 border -1
set xtics rotate by -35
set key outside right
set grid ytics
plot '$cases' using 2:xtic(1) title 'none', '' using 3 title 'sky', \
     '' using 4 title 'probe at the camera', '' using 5 title 'probe at the centre'
GP
echo "screen_plots.sh: $out/guard_band_border.svg, depth_layers_halo.svg, ssr_fallback_cases.svg"
