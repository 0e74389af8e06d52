#!/usr/bin/env bash
# A host frame loop with frames in flight and a moving scene (bench/host_loop/frame_loop.cpp):
# frames per second, record and host CPU ms, bytes uploaded per frame.
#   scripts/frame_loop.sh [BUILD_DIR] [-- gloam_frame_loop options]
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
cmake --build "$work/build" --target gloam_frame_loop | grep -v '^\[' || true
[[ -x "$work/build/gloam_frame_loop" ]] || { echo "frame_loop.sh: build failed" >&2; exit 1; }
export LP_NUM_THREADS="${LP_NUM_THREADS:-2}"
"$work/build/gloam_frame_loop" "$@"
