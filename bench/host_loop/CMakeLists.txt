# A host application's frame loop, measured (docs/benchmarks.md, "Host loop"): CPU time of
# Renderer::record, Vulkan objects created and descriptors written per frame (counted by the
# vkcount interposer below, loaded with LD_PRELOAD), the time from a knob change or a resize
# to the next frame, and the frame's bytes. Built against an installed Gloam like
# tests/consumer, so the same program measures two versions (scripts/host_loop.sh).
cmake_minimum_required(VERSION 3.25)
project(GloamHostLoop LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(Gloam 0.1 REQUIRED)
add_executable(gloam_host_loop host_loop.cpp)
target_link_libraries(gloam_host_loop PRIVATE Gloam::gloam)
add_library(vkcount SHARED vkcount.cpp)
target_link_libraries(vkcount PRIVATE ${CMAKE_DL_LIBS})
# Frames in flight and moving scenes (scripts/frame_loop.sh): the current API only.
add_executable(gloam_frame_loop frame_loop.cpp)
target_link_libraries(gloam_frame_loop PRIVATE Gloam::gloam)
