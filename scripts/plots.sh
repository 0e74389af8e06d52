#!/usr/bin/env bash
# Plots of the speed/accuracy atlas (docs/tradeoffs.md) from the sweep's CSV, with gnuplot
# (Debian: gnuplot-nox): error against cost for each effect, every run a point, the Pareto
# front (the CSV's `pareto` column, computed by `gloam bench --sweep`) as a line, the presets
# circled; and frame time against light count for forward / deferred / tiled.
#   scripts/plots.sh [CSV] [OUT_DIR]     (defaults: docs/data/atlas_320x180.csv, docs/img)
# PLOT_FORMAT=png writes PNGs instead (pngcairo), e.g. to look at them with an image viewer.
set -euo pipefail
cd "$(dirname "$0")/.."
csv="${1:-docs/data/atlas_320x180.csv}"
out="${2:-docs/img}"
command -v gnuplot >/dev/null || { echo "plots.sh: gnuplot not found (Debian: gnuplot-nox)" >&2; exit 2; }
[[ -f "$csv" ]] || { echo "plots.sh: no CSV '$csv' (run scripts/atlas.sh)" >&2; exit 2; }
mkdir -p "$out"
format="${PLOT_FORMAT:-svg}"
terminal() {  # terminal WIDTH HEIGHT
  if [[ "$format" == png ]]; then
    echo "set terminal pngcairo size $1,$2 font 'sans,8' background rgb 'white'"
  else
    echo "set terminal svg size $1,$2 font 'sans,9' background rgb 'white'"
  fi
}
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT

# One whitespace-separated file per effect and scene: cost error pareto preset label.
awk -F, -v dir="$tmp" '
NR == 1 { for (i = 1; i <= NF; ++i) c[$i] = i; next }
{
  e = $c["effect"]; s = $c["scene"]
  if (e == "ssao") {
    l = ($c["ssao.enabled"] == "false") ? "off" : $c["ssao.rays"] "x" $c["ssao.steps"]
    if ($c["ssao.enabled"] != "false") {
      if ($c["ssao.resolution"] == "half") l = l "/2"
      if ($c["ssao.blur"] == "false") l = l "nb"
      else if ($c["ssao.blur_normals"] == "false") l = l "d"
      if ($c["ssao.noise"] == "false") l = l "nn"
    }
    if (("temporal.ao" in c) && $c["temporal.ao"] == "true") l = l "+T"  # temporal reuse
  } else if (e == "ssr") {
    l = ($c["ssr.mode"] == "hiz") ? "hiz" $c["ssr.iterations"] : "lin" $c["ssr.steps"]
    if (("temporal.ssr" in c) && $c["temporal.ssr"] == "true") l = l "+T"
    if ($c["ssr.recover"] > 0) l = l "r" $c["ssr.recover"]
  } else if (e == "tiles") l = $c["tile_size"] "/" $c["tile_capacity"]
  else if (e == "precision") l = $c["gbuffer"] "+" ($c["hdr32"] == "true" ? "32F" : "16F")
  else if (e == "translucent") l = "K" $c["translucent_lights"]
  else if (e == "lights") {
    print $c["lights"], $c["frame_ms"], $c["mode"] > (dir "/lights_" $c["mode"] ".dat")
    next
  }
  p = ($c["preset"] == "") ? "-" : $c["preset"]
  err = $c["error"]
  if (err == "") next
  print $c["cost_ms"], err, $c["pareto"], p, l > (dir "/" e "__" s ".dat")
}' "$csv"

for f in "$tmp"/*.dat; do
  sort -g -o "$f" "$f"
  awk '$3 == 1' "$f" >"${f%.dat}.front"
  awk '$4 != "-"' "$f" >"${f%.dat}.presets"
done

# plot_effect EFFECT "Y axis label" LOGY(0/1) SVG [all]: "all" labels every point, not only
# the front's.
plot_effect() {
  local effect="$1" ylabel="$2" logy="$3" svg="$4" labels="${5:-front}"
  local files=() scene
  for scene in $(awk -F, 'NR > 1 && !seen[$1]++ { print $1 }' "$csv"); do
    [[ -f "$tmp/${effect}__$scene.dat" ]] && files+=("$tmp/${effect}__$scene.dat")
  done
  ((${#files[@]})) || { echo "plots.sh: no '$effect' runs in $csv" >&2; return; }
  local n=${#files[@]} w=$(( ${#files[@]} * 300 ))
  {
    terminal "$w" 300
    echo "set output '$out/${svg%.svg}.$format'"
    echo "set multiplot layout 1,$n"
    echo "set key off; set grid lc rgb '#dddddd'"
    echo "set xlabel 'GPU ms (median)'; set ylabel '$ylabel'"
    echo "set xtics rotate by -30 left; set format x '%g'; set offsets 0, graph 0.25, 0, 0"
    [[ "$logy" == 1 ]] && echo "set logscale y; set format y '%.0e'"
    for f in "${files[@]}"; do
      local scene="${f##*__}"; scene="${scene%.dat}"
      echo "set title '$scene'"
      local front="${f%.dat}.front" presets="${f%.dat}.presets"
      local labelled="$front"
      [[ "$labels" == all ]] && labelled="$f"
      echo "plot '$f' u 1:2 w p pt 7 ps 0.4 lc rgb '#999999', \\"
      echo "  '$front' u 1:2 w lp pt 7 ps 0.5 lw 1.5 lc rgb '#1f77b4', \\"
      echo "  '$labelled' u 1:2:5 w labels font ',6' offset 0.6,0.5 left tc rgb '#1f77b4'\\"
      if [[ -s "$presets" ]]; then
        echo "  , '$presets' u 1:2 w p pt 6 ps 1.6 lw 1.5 lc rgb '#d62728', \\"
        echo "  '$presets' u 1:2:4 w labels font ',7' offset 0,-1.1 tc rgb '#d62728'"
      else
        echo ""
      fi
    done
    echo "unset multiplot"
  } | gnuplot
  echo "plots.sh: $out/${svg%.svg}.$format"
}

plot_effect ssao "AO MAE vs ray-traced" 0 tradeoff_ssao.svg
plot_effect ssr "SSR error (1 - F1 of hits)" 0 tradeoff_ssr.svg
plot_effect tiles "relative RMSE vs forward" 1 tradeoff_tiles.svg
plot_effect precision "relative RMSE vs forward (unquantized, RGBA32F)" 1 tradeoff_precision.svg all
plot_effect translucent "translucent relative RMSE vs all lights" 0 tradeoff_translucent.svg

if compgen -G "$tmp/lights_*.dat" >/dev/null; then
  {
    terminal 480 320
    echo "set output '$out/lights.$format'"
    echo "set logscale xy; set grid lc rgb '#dddddd'; set key top left"
    echo "set xlabel 'lights'; set ylabel 'frame GPU ms (median)'"
    echo "set title 'courtyard: forward / deferred / tiled'"
    sep="plot"
    for m in forward deferred tiled; do
      [[ -f "$tmp/lights_$m.dat" ]] || continue
      echo "$sep '$tmp/lights_$m.dat' u 1:2 w lp pt 7 ps 0.6 lw 1.5 t '$m' \\"
      sep=","
    done
    echo ""
  } | gnuplot
  echo "plots.sh: $out/lights.$format"
fi
