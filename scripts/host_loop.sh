#!/usr/bin/env bash
# Measures a host application's frame loop (bench/host_loop): record CPU time, objects and
# descriptor writes per frame, bytes, knob-change and resize cost.
#   scripts/host_loop.sh [BUILD_DIR] [-- gloam_host_loop options]
# PROGRAM=gloam_frame_loop runs that program instead (scripts/frame_loop.sh).
# BUILD_DIR (default build/release) is installed into a scratch prefix and the program is
# built against it, so the same program can measure another checkout's build too.
set -euo pipefail
cd "$(dirname "$0")/.."
build="${1:-build/release}"
shift || true
[[ "${1:-}" == "--" ]] && shift
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
cmake --install "$build" --prefix "$work/prefix" >/dev/null
cmake -S bench/host_loop -B "$work/build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_PREFIX_PATH="$work/prefix" >/dev/null
program="${PROGRAM:-gloam_host_loop}"
cmake --build "$work/build" --target "$program" vkcount | grep -v '^\[' || true
[[ -x "$work/build/$program" ]] || { echo "host_loop.sh: build failed" >&2; exit 1; }
export LP_NUM_THREADS="${LP_NUM_THREADS:-2}"
LD_PRELOAD="$work/build/libvkcount.so" "$work/build/$program" "$@"
