#!/usr/bin/env bash
# Roofline-style plot of `gloam bench --floor` (docs/benchmarks.md, "Floors"): per pass, its
# floor kernel's operations per byte (texel fetches + stores + light or sphere evaluations,
# over the bytes it reads and writes once) on x, operations per nanosecond on y, for the floor
# (the attainable point at that intensity) and the real pass (below it by the ratio), joined
# by a segment, and the floors' median throughput as a line (on a CPU device the floors sit
# near one level whatever their intensity: the roof is flat, instruction-bound). gnuplot (Debian: gnuplot-nox) and python3 (to read the JSON).
#   scripts/floor_plot.sh [JSON] [OUT.png]  (defaults: docs/data/floors_1280x720.json,
#                                            docs/img/floors_roofline.png)
set -euo pipefail
cd "$(dirname "$0")/.."
json="${1:-docs/data/floors_1280x720.json}"
out="${2:-docs/img/floors_roofline.png}"
command -v gnuplot >/dev/null || { echo "floor_plot.sh: gnuplot not found" >&2; exit 2; }
[[ -f "$json" ]] || { echo "floor_plot.sh: no JSON '$json' (gloam bench --floor --json)" >&2; exit 2; }
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
python3 - "$json" "$tmp/points.dat" <<'PY'
import json, sys
doc = json.load(open(sys.argv[1]))
run = doc["runs"][0]
with open(sys.argv[2], "w") as f:
    for name, p in run["passes"].items():
        if p.get("floor_ms") is None:
            continue
        ops, nbytes = p["floor_operations"], p["floor_bytes"]
        # x: operations per byte; y: operations per ns of the floor and of the pass.
        f.write(f"{name} {ops / nbytes:.6g} {ops / (p['floor_ms'] * 1e6):.6g} "
                f"{ops / (p['median_ms'] * 1e6):.6g} {p['ratio']:.3g}\n")
floors = sorted(p["floor_operations"] / (p["floor_ms"] * 1e6) for p in run["passes"].values()
                if p.get("floor_ms") is not None)
open(sys.argv[2] + ".roof", "w").write(f"{floors[len(floors) // 2]:.6g}")
title = f"{run['scene']} {run['width']}x{run['height']} {run['preset']}, {doc['device']}"
open(sys.argv[2] + ".title", "w").write(title)
PY
gnuplot <<GP
set terminal pngcairo size 900,560 font 'sans,9' background rgb 'white' noenhanced
set output '$out'
set title "Passes and their floors (roofline-style): $(cat "$tmp/points.dat.title")"
set logscale xy
set xlabel "floor operations per byte (fetches + stores + light/sphere tests, over bytes moved once)"
set ylabel "operations per ns"
set grid
set key top left
set yrange [0.01:5]
set offsets graph 0.08, graph 0.25, graph 0.1, graph 0.1
roof = $(cat "$tmp/points.dat.roof")
plot roof with lines dt 2 lc rgb '#1a7f37' title sprintf('floors median %.2f ops/ns (flat: no bandwidth slope on this CPU device)', roof), \
     '$tmp/points.dat' using 2:3:(0):(\$4-\$3) with vectors nohead lc rgb '#999999' notitle, \
     '' using 2:3 with points pt 7 ps 1.3 lc rgb '#1a7f37' title 'floor kernel', \
     '' using 2:4 with points pt 5 ps 1.3 lc rgb '#c0392b' title 'real pass', \
     '' using 2:4:(sprintf("%s %sx", stringcolumn(1), stringcolumn(5))) with labels offset char 1,-0.8 left font 'sans,8' notitle
GP
echo "floor_plot.sh: wrote $out"
