#!/usr/bin/env bash
# Plots of temporal reuse (docs/temporal.md) from `gloam bench --temporal --json` files, with
# gnuplot (Debian: gnuplot-nox) and python3 (to read the JSON):
#   scripts/temporal_plots.sh STATIC.json ORBIT.json [OUT_DIR]     (default OUT_DIR docs/img)
# writes temporal_convergence.svg (AO MAE against the frame index, static camera and orbit,
# each preset single / temporal) and temporal_disocclusion.svg (AO MAE over pixels visible
# for k frames, orbit). PLOT_FORMAT=png writes PNGs instead (pngcairo).
set -euo pipefail
cd "$(dirname "$0")/.."
static="${1:?static run JSON}"
orbit="${2:?orbit run JSON}"
out="${3:-docs/img}"
command -v gnuplot >/dev/null || { echo "temporal_plots.sh: gnuplot not found" >&2; exit 2; }
mkdir -p "$out"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
python3 - "$static" "$orbit" "$tmp" <<'PY'
import json, sys
static, orbit, tmp = sys.argv[1:4]
for tag, path in (("static", static), ("orbit", orbit)):
    for r in json.load(open(path))["runs"]:
        name = f"{tmp}/{tag}_{r['preset']}_{r['variant']}"
        with open(name + ".mae", "w") as f:
            for i, v in enumerate(r["ao_mae"]):
                f.write(f"{i + 1} {v}\n")
        with open(name + ".dis", "w") as f:
            for k, v in enumerate(r["ao_mae_by_frames_visible"]):
                if v >= 0:
                    f.write(f"{k} {v}\n")
PY
plot_lines() {  # plot_lines TAG SUFFIX
  local sep="" cmd=""
  for p in fast balanced quality; do
    for v in single temporal; do
      local f="$tmp/$1_${p}_${v}.$2"
      [[ -f "$f" ]] || continue
      local dash=$([[ $v == single ]] && echo 2 || echo 1)
      cmd+="$sep'$f' using 1:2 with linespoints dt $dash title '$p $v'"
      sep=", "
    done
  done
  echo "$cmd"
}
ext="${PLOT_FORMAT:-svg}"
term() { [[ $ext == png ]] && echo "pngcairo size $1,$2 font 'sans,8'" || echo "svg size $1,$2 font 'sans,9'"; }
gnuplot <<GP
set terminal $(term 900 360) background rgb 'white'
set output '$out/temporal_convergence.$ext'
set multiplot layout 1,2
set xlabel 'frame'
set ylabel 'AO MAE vs ray-traced'
set key top right
set title 'static camera'
plot $(plot_lines static mae)
set title 'orbit, 30 deg/s'
plot $(plot_lines orbit mae)
unset multiplot
set terminal $(term 480 360) background rgb 'white'
set output '$out/temporal_disocclusion.$ext'
set title 'orbit: AO MAE over pixels visible for k frames'
set xlabel 'k (0: became visible this frame)'
plot $(plot_lines orbit dis)
GP
echo "temporal_plots.sh: wrote $out/temporal_convergence.$ext, $out/temporal_disocclusion.$ext"
