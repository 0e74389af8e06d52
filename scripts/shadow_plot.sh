#!/usr/bin/env bash
# docs/shadows.md's plot: shadow visibility MAE against the courtyard's ray-traced truth per
# map size, for PCF 1 and PCF 2 (balanced's sweep rows, docs/data/shadows_*.json), with
# gnuplot (Debian: gnuplot-nox).   scripts/shadow_plot.sh [OUT.png]
set -euo pipefail
cd "$(dirname "$0")/.."
out="${1:-docs/img/shadows_mae_vs_size.png}"
command -v gnuplot >/dev/null || { echo "shadow_plot.sh: gnuplot not found (Debian: gnuplot-nox)" >&2; exit 2; }
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
mae() {  # the first run's shadow_mae and shadows ms in a bench JSON
  python3 -c 'import json,sys; r=json.load(open(sys.argv[1]))["runs"][0]
print(r["error"]["shadow_mae"], r["passes"]["shadows"]["median_ms"])' "$1"
}
{
  echo "256 $(mae docs/data/shadows_size256.json)"
  echo "512 $(mae docs/data/shadows_size512.json)"
  echo "1024 $(mae docs/data/shadows_balanced_plain.json)"
  echo "2048 $(mae docs/data/shadows_size2048.json)"
} > "$tmp/pcf2"
{
  echo "512 $(mae docs/data/shadows_size512_pcf1.json)"
  echo "1024 $(mae docs/data/shadows_pcf1.json)"
  echo "2048 $(mae docs/data/shadows_size2048_pcf1.json)"
  python3 -c 'import json; r=[x for x in json.load(open("docs/data/shadows_presets.json"))["runs"] if x["preset"]=="reference"][0]
print(4096, r["error"]["shadow_mae"], r["passes"]["shadows"]["median_ms"])'
} > "$tmp/pcf1"
gnuplot <<GP
set terminal pngcairo size 640,400 font 'sans,9' background rgb 'white'
set output '$out'
set title "Shadow MAE against ray-traced visibility, courtyard 640x360 (3 cascades)"
set logscale xy
set xlabel "shadow map size (texels per side)"
set ylabel "visibility MAE"
set xtics (256, 512, 1024, 2048, 4096)
set grid
set key top right
plot '$tmp/pcf2' using 1:2 with linespoints pt 7 title "PCF 2 (balanced before)", \
     '$tmp/pcf1' using 1:2 with linespoints pt 5 title "PCF 1 (the presets now; 4096: reference, 4 cascades)"
GP
echo "shadow_plot.sh: wrote $out"
