#!/usr/bin/env bash
# A host frame loop with frames in flight and a moving scene (bench/host_loop/frame_loop.cpp):
# frames per second, record and host CPU ms, bytes uploaded per frame.
#   scripts/frame_loop.sh [BUILD_DIR] [-- gloam_frame_loop options]
PROGRAM=gloam_frame_loop exec "$(dirname "$0")/host_loop.sh" "$@"
