# Test labels: unit (no GPU), gpu (lavapipe + validation + sync validation), cli, consumer.
set(GLOAM_TEST_OUTPUT_DIR ${CMAKE_BINARY_DIR}/test-output)
file(MAKE_DIRECTORY ${GLOAM_TEST_OUTPUT_DIR})
include(GoogleTest)

# Every GPU test runs with the Khronos validation layer and synchronization validation;
# lavapipe's thread count is pinned so CI timings and behaviour do not depend on the host.
set(GLOAM_GPU_ENV
  GLOAM_VALIDATION=1
  LP_NUM_THREADS=2
  GLOAM_TEST_OUTPUT_DIR=${GLOAM_TEST_OUTPUT_DIR}
  GLOAM_SHARED_DIR=${PROJECT_SOURCE_DIR}/../shared)

# The hostile-file corpus (tests/corpus/hostile.h): generated, never committed as files.
add_library(gloam_hostile_corpus STATIC corpus/hostile.cpp)
target_include_directories(gloam_hostile_corpus PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(gloam_hostile_corpus PRIVATE gloam_warnings)
add_executable(gloam_make_corpus corpus/make_corpus.cpp)
target_link_libraries(gloam_make_corpus PRIVATE gloam_hostile_corpus gloam_warnings)

add_executable(gloam_unit_tests
  unit/octahedral_test.cpp
  unit/depth_test.cpp
  unit/sync_test.cpp
  unit/frame_plan_test.cpp
  unit/temporal_plan_test.cpp
  unit/guard_band_plan_test.cpp
  unit/shadow_plan_test.cpp
  unit/shadow_reference_test.cpp
  unit/settings_test.cpp
  unit/readback_test.cpp
  unit/scene_test.cpp
  unit/material_plan_test.cpp
  unit/layout_test.cpp
  unit/exr_test.cpp
  unit/brdf_test.cpp
  unit/ao_reference_test.cpp
  unit/reflection_reference_test.cpp
  unit/refraction_reference_test.cpp
  unit/gltf_test.cpp
  unit/gltf_hostile_test.cpp
  unit/animation_test.cpp
  unit/output_test.cpp
  unit/view_plan_test.cpp
  unit/depth_layers_plan_test.cpp
  unit/sweep_test.cpp
  unit/graph_test.cpp
  unit/memory_test.cpp
  unit/shader_bindings_test.cpp
  unit/texture_mips_test.cpp
  unit/culling_metrics_test.cpp
  # The sweep file's parser, for its knob and field checks (unit/sweep_test.cpp).
  ${PROJECT_SOURCE_DIR}/samples/gloam/sweep_spec.cpp
  ${PROJECT_SOURCE_DIR}/samples/gloam/camera_path.cpp)
target_include_directories(gloam_unit_tests PRIVATE
  ${PROJECT_SOURCE_DIR}/engine/src ${PROJECT_SOURCE_DIR}/shaders ${PROJECT_SOURCE_DIR}/samples/gloam)
target_compile_definitions(gloam_unit_tests PRIVATE
  GLOAM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
find_package(nlohmann_json 3 REQUIRED)
# SPIRV-Cross reflects the embedded shaders to check every pass's declared bindings.
find_package(spirv_cross_c_shared REQUIRED)
target_link_libraries(gloam_unit_tests PRIVATE gloam gloam_reference gloam_shaders GTest::gtest_main
                      gloam_sample_common nlohmann_json::nlohmann_json
                      TinyGLTF::TinyGLTF spirv-cross-c-shared gloam_hostile_corpus
                      gloam_warnings)
# GoogleTest's header is most of each test file's compile time; CI builds from scratch.
target_precompile_headers(gloam_unit_tests PRIVATE <gtest/gtest.h> <vulkan/vulkan.h>
                          <glm/glm.hpp> <string> <vector> <map>)
gtest_discover_tests(gloam_unit_tests PROPERTIES LABELS unit
  ENVIRONMENT GLOAM_TEST_OUTPUT_DIR=${GLOAM_TEST_OUTPUT_DIR}
  DISCOVERY_TIMEOUT 60)

add_executable(gloam_gpu_tests
  gpu/gpu_fixture.cpp
  gpu/context_test.cpp
  gpu/gbuffer_test.cpp
  gpu/material_uv_test.cpp
  gpu/render_test.cpp
  gpu/pyramid_test.cpp
  gpu/lighting_test.cpp
  gpu/culling_test.cpp
  gpu/ssao_test.cpp
  gpu/ssao_nan_test.cpp
  gpu/translucent_test.cpp
  gpu/transmission_test.cpp
  gpu/shared_scenes_test.cpp
  gpu/ssr_test.cpp
  gpu/depth_layers_test.cpp
  gpu/view_test.cpp
  gpu/guard_band_test.cpp
  gpu/ssr_probe_test.cpp
  gpu/precision_knobs_test.cpp
  gpu/frame_graph_test.cpp
  gpu/host_target_test.cpp
  gpu/moving_scene_test.cpp
  gpu/temporal_test.cpp
  gpu/hostile_render_test.cpp
  gpu/minification_test.cpp
  gpu/shadow_test.cpp
  gpu/shadow_view_test.cpp
  gpu/floor_test.cpp)
target_include_directories(gloam_gpu_tests PRIVATE
  ${PROJECT_SOURCE_DIR}/engine/src ${PROJECT_SOURCE_DIR}/shaders)
target_compile_definitions(gloam_gpu_tests PRIVATE GLOAM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(gloam_gpu_tests PRIVATE gloam gloam_reference gloam_shaders GTest::gtest_main
                      gloam_hostile_corpus gloam_warnings)
target_precompile_headers(gloam_gpu_tests PRIVATE <gtest/gtest.h> <vulkan/vulkan.h> <glm/glm.hpp>
                          <string> <vector> <map>)
gtest_discover_tests(gloam_gpu_tests PROPERTIES LABELS gpu ENVIRONMENT GLOAM_VALIDATION=1
  TIMEOUT 600 DISCOVERY_TIMEOUT 60)

# The extremes matrix (issue: speed/accuracy atlas): sizes, planes, offsets, light counts,
# intensities, materials and cameras at their limits; no Inf/NaN, no validation message.
add_executable(gloam_extremes_tests extremes/extremes_test.cpp extremes/precision_test.cpp
                                    gpu/gpu_fixture.cpp)
target_include_directories(gloam_extremes_tests PRIVATE ${PROJECT_SOURCE_DIR}/engine/src
                           ${PROJECT_SOURCE_DIR}/shaders ${CMAKE_CURRENT_SOURCE_DIR}/gpu)
target_link_libraries(gloam_extremes_tests PRIVATE gloam gloam_reference gloam_shaders GTest::gtest_main
                      gloam_warnings)
gtest_discover_tests(gloam_extremes_tests PROPERTIES LABELS extremes ENVIRONMENT GLOAM_VALIDATION=1
  TIMEOUT 600 DISCOVERY_TIMEOUT 60)

# A 2,000-frame soak (own label: too long to repeat under the sanitizers).
add_executable(gloam_soak_tests gpu/soak_test.cpp gpu/gpu_fixture.cpp)
target_include_directories(gloam_soak_tests PRIVATE ${PROJECT_SOURCE_DIR}/engine/src
                           ${PROJECT_SOURCE_DIR}/shaders ${CMAKE_CURRENT_SOURCE_DIR}/gpu)
target_link_libraries(gloam_soak_tests PRIVATE gloam GTest::gtest_main gloam_warnings)
gtest_discover_tests(gloam_soak_tests PROPERTIES LABELS soak ENVIRONMENT GLOAM_VALIDATION=1
  TIMEOUT 900 DISCOVERY_TIMEOUT 60)
# gtest_discover_tests hands only the first entry of an ENVIRONMENT list to each test (its
# generated script splits the list), so discovered tests get one variable each and the GPU
# fixture supplies the rest of GLOAM_GPU_ENV itself: lavapipe's two threads, this output
# directory (below), and ../shared (a compiled-in fallback, GLOAM_SOURCE_DIR).
foreach(t gloam_gpu_tests gloam_extremes_tests gloam_soak_tests)
  target_compile_definitions(${t} PRIVATE GLOAM_TEST_OUTPUT_DEFAULT="${GLOAM_TEST_OUTPUT_DIR}")
endforeach()

# CLI on bad input: a message naming the problem, exit != 0, no crash, no validation message.
function(gloam_cli_fail name expect)
  add_test(NAME cli.${name}
    COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:gloam_cli> -DEXPECT=${expect}
            "-DARGS=${ARGN}" -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/expect_fail.cmake)
  set_tests_properties(cli.${name} PROPERTIES LABELS cli ENVIRONMENT "${GLOAM_GPU_ENV}")
endfunction()
set(small --width;32;--height;18)
gloam_cli_fail(width_zero "--width 0 is outside 1..16384" render;--width;0)
gloam_cli_fail(time_without_animation "has no animations" render;--time;1)
gloam_cli_fail(time_not_finite "--time nan must be a finite number" render;--time;nan)
gloam_cli_fail(absurd_size "--width 100000 is outside 1..16384" render;--width;100000;--height;100000)
gloam_cli_fail(unknown_preset "unknown preset 'ultra'" render;--preset;ultra)
gloam_cli_fail(unknown_temporal "unknown --temporal 'sometimes'" render;--temporal;sometimes)
gloam_cli_fail(reference_frames_zero "--frames 0 is outside 1..100000"
               reference;--ao;--frames;0)
gloam_cli_fail(reference_bad_path "no_such_path.json" reference;--ao;--frames;2;--path;no_such_path.json)
gloam_cli_fail(history_zero "--history 0 is outside 1..256" render;--history;0)
gloam_cli_fail(frames_zero "--frames 0 is outside 1..100000" render;--frames;0)
gloam_cli_fail(unknown_path "camera path 'spiral': cannot be read" render;--frames;2;--path;spiral)
gloam_cli_fail(path_not_json "not JSON" render;--frames;2;--path;${CMAKE_CURRENT_SOURCE_DIR}/CMakeLists.txt)
gloam_cli_fail(bad_out_pattern "needs exactly one %d" render;--frames;2;--out-pattern;/tmp/gloam_f.exr)
gloam_cli_fail(bad_out_pattern_conversion "only %d, %0Nd (N 1..9) and %% are allowed"
               render;--frames;2;--out-pattern;/tmp/gloam_%s.exr)
gloam_cli_fail(unknown_specular_aa "unknown --specular-aa 'lean'" render;--specular-aa;lean)
gloam_cli_fail(unknown_coverage_mips "unknown --coverage-mips 'yes'" render;--coverage-mips;yes)
gloam_cli_fail(unknown_ssr_fallback "unknown --ssr-fallback 'cube'" render;--ssr-fallback;cube)
gloam_cli_fail(bad_ssr_probe "--ssr-probe '1,2': camera, centre or X,Y,Z" render;--ssr-fallback;probe;--ssr-probe;1,2)
gloam_cli_fail(bad_ssr_probe_size "SSR probe size must be 8..1024"
               render;--ssr-fallback;probe;--ssr-probe-size;4)
gloam_cli_fail(bad_depth_layers "--depth-layers 3 is not supported" render;--depth-layers;3)
gloam_cli_fail(bad_depth_layers_bench "--depth-layers 0 is not supported" bench;--depth-layers;0)
gloam_cli_fail(bound_refraction_levels "--refraction-levels 13 is outside 0..12"
               render;--refraction-levels;13)
gloam_cli_fail(unknown_aov "unknown AOV 'bogus'" render;--aov;albedo,bogus)
gloam_cli_fail(unavailable_aov "AOV 'reflection' cannot be produced: the forward mode has no SSR"
               render;--mode;forward;--aov;reflection;${small})
gloam_cli_fail(unwritable_out "/nonexistent-dir/x.exr" render;--out;/nonexistent-dir/x.exr)
gloam_cli_fail(unwritable_png "/etc/passwd/x.png" render;--png;/etc/passwd/x.png)
gloam_cli_fail(unknown_demo "unknown demo scene 'nowhere'" render;--demo;nowhere;${small})
gloam_cli_fail(bad_camera "--camera 7 out of range" render;--camera;7;${small})
gloam_cli_fail(bad_repeats "--repeats 0 is outside 1..1000" bench;--repeats;0)
gloam_cli_fail(bad_number "--width" render;--width;abc)
# Every bounded option rejects its bound + 1 (and the values that used to fall back to a
# default: NaN, 0, negative), naming the option, before anything is built or rendered.
gloam_cli_fail(bound_width "--width 16385 is outside 1..16384" render;--width;16385)
gloam_cli_fail(bound_height "--height 16385 is outside 1..16384" render;--height;16385)
gloam_cli_fail(bound_lights "--lights 65537 is outside 0..65536" render;--lights;65537)
gloam_cli_fail(bound_lights_max "--lights 4294967295 is outside 0..65536"
               render;--lights;4294967295)
gloam_cli_fail(bound_bench_lights "--lights 65537 is outside 0..65536" bench;--lights;1,65537)
gloam_cli_fail(bound_repeats "--repeats 1001 is outside 1..1000" bench;--repeats;1001)
gloam_cli_fail(bound_reference_rays "--reference-rays 65537 is outside 1..65536"
               bench;--reference-rays;65537)
gloam_cli_fail(bound_rays "--rays 65537 is outside 1..65536" reference;--ao;--rays;65537)
gloam_cli_fail(bound_rays_zero "--rays 0 is outside 1..65536" reference;--ao;--rays;0)
gloam_cli_fail(bound_reference_width "--width 16385 is outside 1..16384"
               reference;--ao;--width;16385)
gloam_cli_fail(bound_tile_capacity "--tile-capacity 65537 is outside 1..65536"
               render;--tile-capacity;65537)
gloam_cli_fail(bound_tile_size "--tile-size 64 must be 8, 16 or 32" render;--tile-size;64)
gloam_cli_fail(bound_ssao_rays "--ssao-rays 65 is outside 1..64" render;--ssao-rays;65)
gloam_cli_fail(bound_ssao_rays_zero "--ssao-rays 0 is outside 1..64" render;--ssao-rays;0)
gloam_cli_fail(bound_ssao_steps "--ssao-steps 33 is outside 1..32" render;--ssao-steps;33)
# A guard band whose enlarged image exceeds the image limit, one past the CLI's bound, a list
# for render, and the floors (sized for the view) with a band: errors naming the cause.
gloam_cli_fail(bound_guard_band "--guard-band 16385 is outside 0..16384" render;--guard-band;16385)
gloam_cli_fail(oversized_guard_band "needs 18320x18180, over the maximum 16384 per side"
               render;--guard-band;9000;--width;320;--height;180)
gloam_cli_fail(guard_band_list "render takes one --guard-band" render;--guard-band;0,32)
gloam_cli_fail(guard_band_floor "--floor with --guard-band" bench;--floor;--guard-band;0,8)
gloam_cli_fail(bound_exposure "--exposure 1e+30 must be a finite number > 0" render;--exposure;1e30)
gloam_cli_fail(bound_exposure_nan "--exposure nan must be a finite number > 0" render;--exposure;nan)
foreach(v nan inf 0 -1 1e30)
  gloam_cli_fail(bound_ao_radius_${v} "--ao-radius" render;--ao-radius;${v})
  gloam_cli_fail(bound_reference_ao_radius_${v} "--ao-radius" reference;--ao;--ao-radius;${v})
endforeach()
gloam_cli_fail(demo_with_scene "--demo excludes --scene"
               render;--demo;courtyard;--scene;${CMAKE_CURRENT_SOURCE_DIR}/x.gltf)
gloam_cli_fail(lights_with_scene "excludes --lights"
               render;--lights;8;--scene;${CMAKE_CURRENT_SOURCE_DIR}/x.gltf)
gloam_cli_fail(bench_lights_with_scene "excludes --lights"
               bench;--lights;8;--scene;${CMAKE_CURRENT_SOURCE_DIR}/x.gltf)
gloam_cli_fail(budget_unknown "unknown load budget 'bogus'"
               render;--scene;${CMAKE_CURRENT_SOURCE_DIR}/x.gltf;--budget;bogus=1)
gloam_cli_fail(budget_zero "load budget 'vertices' must be at least 1"
               render;--scene;${CMAKE_CURRENT_SOURCE_DIR}/x.gltf;--budget;vertices=0)
gloam_cli_fail(budget_not_a_count "--budget vertices: '12Q' is not a count"
               render;--scene;${CMAKE_CURRENT_SOURCE_DIR}/x.gltf;--budget;vertices=12Q)
gloam_cli_fail(allow_path_missing "--allow-path '/nonexistent-dir' is not a directory"
               render;--scene;${CMAKE_CURRENT_SOURCE_DIR}/x.gltf;--allow-path;/nonexistent-dir)
# gloam bench --sweep on bad sweep files (tests/cli/sweeps/): each names the problem.
set(sweeps ${CMAKE_CURRENT_SOURCE_DIR}/cli/sweeps)
gloam_cli_fail(sweep_missing_file "cannot open the file" bench;--sweep;${sweeps}/none.json)
gloam_cli_fail(sweep_malformed "not valid JSON" bench;--sweep;${sweeps}/malformed.json)
gloam_cli_fail(sweep_unknown_knob "unknown knob 'ssao.raise'"
               bench;--sweep;${sweeps}/unknown_knob.json)
gloam_cli_fail(sweep_bad_type "knob 'ssao.rays' wants a non-negative integer, got \"many\""
               bench;--sweep;${sweeps}/bad_type.json)
gloam_cli_fail(sweep_bad_range "SSAO rays must be 1..64" bench;--sweep;${sweeps}/bad_range.json)
gloam_cli_fail(sweep_bad_choice "knob 'ssao.resolution': unknown value \"quarter\""
               bench;--sweep;${sweeps}/bad_choice.json)
gloam_cli_fail(sweep_unknown_effect "unknown effect 'bloom'"
               bench;--sweep;${sweeps}/unknown_effect.json)
gloam_cli_fail(sweep_half_without_blur "SSAO at half resolution needs the blur"
               bench;--sweep;${sweeps}/half_without_blur.json)
gloam_cli_fail(sweep_missing_scene "not found" bench;--sweep;${sweeps}/missing_scene.json)
gloam_cli_fail(sweep_bad_front_check "--front-check '10%'"
               bench;--sweep;${sweeps}/bad_range.json;--front-check;10%)
gloam_cli_fail(sweep_with_list_option "excludes" bench;--sweep;${sweeps}/bad_range.json;--lights;4)
gloam_cli_fail(sweep_temporal_bad_history "knob 'temporal.history' must be 1..256 frames, got 300"
               bench;--sweep;${sweeps}/temporal_bad_history.json)
gloam_cli_fail(sweep_temporal_bad_frames "'frames' must be an integer in 2..1000, got 1"
               bench;--sweep;${sweeps}/temporal_bad_frames.json)
# A temporal sweep runs (tests/cli/sweep_temporal.cmake): 64x36, five runs of three frames.
add_test(NAME cli.sweep_temporal
  COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:gloam_cli> -DSPEC=${sweeps}/temporal_ok.json
          -DDIR=${GLOAM_TEST_OUTPUT_DIR}/sweep_temporal
          -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/sweep_temporal.cmake)
set_tests_properties(cli.sweep_temporal PROPERTIES LABELS cli ENVIRONMENT "${GLOAM_GPU_ENV}"
  TIMEOUT 300)

# Outputs never destroy (tests/cli/outputs.cmake): a failed write keeps the previous files,
# all outputs are checked before the frame, no two outputs are one file, non-regular targets
# are refused and left as they were.
find_program(GLOAM_PRLIMIT prlimit)
foreach(mode failed_write checked_first same_file non_regular)
  add_test(NAME cli.outputs_${mode}
    COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:gloam_cli> -DMODE=${mode}
            -DDIR=${GLOAM_TEST_OUTPUT_DIR}/outputs_${mode} -DPRLIMIT=${GLOAM_PRLIMIT}
            -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/outputs.cmake)
  set_tests_properties(cli.outputs_${mode} PROPERTIES LABELS cli ENVIRONMENT "${GLOAM_GPU_ENV}"
    TIMEOUT 300)
endforeach()
if(NOT GLOAM_PRLIMIT)
  set_tests_properties(cli.outputs_failed_write PROPERTIES DISABLED TRUE)
endif()

# The hostile-file corpus through the CLI (tests/corpus/run_corpus.cmake): every class of
# bad file gives its message, tiny files asking for gigabytes stop within one CPU second and
# 100 MiB, no message describes a file outside the model's folder.
add_test(NAME cli.hostile_corpus
  COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:gloam_cli> -DMAKE=$<TARGET_FILE:gloam_make_corpus>
          -DDIR=${GLOAM_TEST_OUTPUT_DIR}/hostile_corpus -DPRLIMIT=${GLOAM_PRLIMIT}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/corpus/run_corpus.cmake)
set_tests_properties(cli.hostile_corpus PROPERTIES LABELS cli ENVIRONMENT "${GLOAM_GPU_ENV}"
  TIMEOUT 600)

# A successful CLI render with validation on: writes the EXR + PNG + stats, exit 0.
add_test(NAME cli.render_small
  COMMAND gloam_cli render --width 160 --height 90 --lights 8
          --out ${GLOAM_TEST_OUTPUT_DIR}/cli_render.exr --png ${GLOAM_TEST_OUTPUT_DIR}/cli_render.png
          --stats ${GLOAM_TEST_OUTPUT_DIR}/cli_render.json)
set_tests_properties(cli.render_small PROPERTIES LABELS cli ENVIRONMENT "${GLOAM_GPU_ENV}"
  FAIL_REGULAR_EXPRESSION "validation;VUID;SYNC-HAZARD")
# gloam reference --reflections (tests/cli/reference_reflections.cmake).
add_test(NAME cli.reference_reflections
  COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:gloam_cli>
          -DDIR=${GLOAM_TEST_OUTPUT_DIR}/reference_reflections
          -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/reference_reflections.cmake)
set_tests_properties(cli.reference_reflections PROPERTIES LABELS cli ENVIRONMENT "${GLOAM_GPU_ENV}")
# gloam render --shadows --stats: shadowed lights and cascade splits (tests/cli/shadow_stats.cmake).
add_test(NAME cli.shadow_stats
  COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:gloam_cli> -DDIR=${GLOAM_TEST_OUTPUT_DIR}/shadow_stats
          -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/shadow_stats.cmake)
set_tests_properties(cli.shadow_stats PROPERTIES LABELS cli ENVIRONMENT "${GLOAM_GPU_ENV}"
  TIMEOUT 300)
# gloam bench --floor: floor_ms and ratio per timed pass (tests/cli/floor.cmake).
add_test(NAME cli.bench_floor
  COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:gloam_cli> -DDIR=${GLOAM_TEST_OUTPUT_DIR}/floor
          -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/floor.cmake)
set_tests_properties(cli.bench_floor PROPERTIES LABELS cli ENVIRONMENT "${GLOAM_GPU_ENV}"
  TIMEOUT 300)
gloam_cli_fail(floor_with_sweep "excludes" bench;--floor;--sweep;${sweeps}/bad_range.json)
gloam_cli_fail(floor_with_temporal "excludes" bench;--floor;--temporal)
# The frame graph's picture and the pipeline cache file (tests/cli/graph.cmake).
add_test(NAME cli.graph_and_pipeline_cache
  COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:gloam_cli> -DDIR=${GLOAM_TEST_OUTPUT_DIR}/graph
          -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/graph.cmake)
set_tests_properties(cli.graph_and_pipeline_cache PROPERTIES LABELS cli
  ENVIRONMENT "${GLOAM_GPU_ENV}" TIMEOUT 300)
# glTF animation through the CLI: the generated animated file posed with --time.
add_test(NAME cli.animated_file_setup
  COMMAND gloam_make_corpus --animated ${GLOAM_TEST_OUTPUT_DIR}/animated.gltf)
set_tests_properties(cli.animated_file_setup PROPERTIES LABELS cli FIXTURES_SETUP animated_file)
add_test(NAME cli.render_animated
  COMMAND gloam_cli render --scene ${GLOAM_TEST_OUTPUT_DIR}/animated.gltf --time 1.25
          --width 160 --height 90 --out ${GLOAM_TEST_OUTPUT_DIR}/cli_animated.exr
          --png ${GLOAM_TEST_OUTPUT_DIR}/cli_animated.png)
set_tests_properties(cli.render_animated PROPERTIES LABELS cli ENVIRONMENT "${GLOAM_GPU_ENV}"
  FIXTURES_REQUIRED animated_file FAIL_REGULAR_EXPRESSION "validation;VUID;SYNC-HAZARD")
add_test(NAME cli.animation_out_of_range
  COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:gloam_cli> "-DEXPECT=has 1 animations"
          "-DARGS=render;--scene;${GLOAM_TEST_OUTPUT_DIR}/animated.gltf;--time;1;--animation;3"
          -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/expect_fail.cmake)
set_tests_properties(cli.animation_out_of_range PROPERTIES LABELS cli
  ENVIRONMENT "${GLOAM_GPU_ENV}" FIXTURES_REQUIRED animated_file)
add_test(NAME cli.temporal_runs
  COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:gloam_cli> -DDIR=${GLOAM_TEST_OUTPUT_DIR}/temporal
          -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/temporal.cmake)
set_tests_properties(cli.temporal_runs PROPERTIES LABELS cli ENVIRONMENT "${GLOAM_GPU_ENV}"
  TIMEOUT 300)
add_test(NAME cli.bench_small
  COMMAND gloam_cli bench --width 160 --height 90 --lights 1,16 --repeats 2
          --json ${GLOAM_TEST_OUTPUT_DIR}/cli_bench.json)
set_tests_properties(cli.bench_small PROPERTIES LABELS cli ENVIRONMENT "${GLOAM_GPU_ENV}"
  FAIL_REGULAR_EXPRESSION "validation;VUID;SYNC-HAZARD")

# No test compares measured times: a busy machine made such checks fail through nobody's fault.
# The presets-against-the-front check (it compares GPU times) is in scripts/bench_checks.sh,
# which CI runs and reports without failing on it.

# A host project: install Gloam into a temporary prefix, build tests/consumer against it
# with find_package(Gloam), run it (it creates its own device and borrows it to Gloam).
add_test(NAME consumer.find_package
  COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${CMAKE_BINARY_DIR}
          -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/consumer
          -DWORK_DIR=${CMAKE_BINARY_DIR}/consumer-test
          -DGENERATOR=${CMAKE_GENERATOR}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run_consumer.cmake)
set_tests_properties(consumer.find_package PROPERTIES LABELS consumer
  ENVIRONMENT "${GLOAM_GPU_ENV}" TIMEOUT 900)

# Golden images (idiff from openimageio-tools; thresholds in golden/compare.cmake).
find_program(GLOAM_IDIFF idiff)
if(GLOAM_IDIFF)
  add_test(NAME golden.courtyard_320x180
    COMMAND ${CMAKE_COMMAND} -DGLOAM=$<TARGET_FILE:gloam_cli> -DIDIFF=${GLOAM_IDIFF}
            -DNAME=courtyard_320x180 -DOUT_DIR=${GLOAM_TEST_OUTPUT_DIR}/golden
            -DGOLDEN=${CMAKE_CURRENT_SOURCE_DIR}/golden/courtyard_320x180.exr
            "-DARGS=--width;320;--height;180;--lights;64;--aov;all"
            -P ${CMAKE_CURRENT_SOURCE_DIR}/golden/compare.cmake)
  set_tests_properties(golden.courtyard_320x180 PROPERTIES LABELS golden
    ENVIRONMENT "${GLOAM_GPU_ENV}" FAIL_REGULAR_EXPRESSION "VUID;SYNC-HAZARD")
  # Glass (screen-space refraction, docs/transmission.md) with the SSR sky fallback.
  add_test(NAME golden.glass_160x90
    COMMAND ${CMAKE_COMMAND} -DGLOAM=$<TARGET_FILE:gloam_cli> -DIDIFF=${GLOAM_IDIFF}
            -DNAME=glass_160x90 -DOUT_DIR=${GLOAM_TEST_OUTPUT_DIR}/golden
            -DGOLDEN=${CMAKE_CURRENT_SOURCE_DIR}/golden/glass_160x90.exr
            "-DARGS=--demo;glass;--width;160;--height;90;--lights;16;--ssr-fallback;sky;--aov;all"
            -P ${CMAKE_CURRENT_SOURCE_DIR}/golden/compare.cmake)
  set_tests_properties(golden.glass_160x90 PROPERTIES LABELS golden
    ENVIRONMENT "${GLOAM_GPU_ENV}" FAIL_REGULAR_EXPRESSION "VUID;SYNC-HAZARD")
  # Shared glTF scenes (CC0 / CC-BY 4.0, tests/golden/README.md), 160x90, default camera.
  set(GLOAM_SHARED_GLTF ${PROJECT_SOURCE_DIR}/../shared/assets/gltf)
  foreach(model MetalRoughSpheresNoTextures AlphaBlendModeTest NormalTangentTest OrientationTest
                TextureCoordinateTest WaterBottle ToyCar LightsPunctualLamp)
    add_test(NAME golden.${model}
      COMMAND ${CMAKE_COMMAND} -DGLOAM=$<TARGET_FILE:gloam_cli> -DIDIFF=${GLOAM_IDIFF}
              -DNAME=${model} -DOUT_DIR=${GLOAM_TEST_OUTPUT_DIR}/golden
              -DGOLDEN=${CMAKE_CURRENT_SOURCE_DIR}/golden/${model}_160x90.exr
              -DSCENE=${GLOAM_SHARED_GLTF}/${model}/glTF/${model}.gltf
              "-DARGS=--width;160;--height;90;--aov;all"
              -P ${CMAKE_CURRENT_SOURCE_DIR}/golden/compare.cmake)
    set_tests_properties(golden.${model} PROPERTIES LABELS golden ENVIRONMENT "${GLOAM_GPU_ENV}"
      FAIL_REGULAR_EXPRESSION "VUID;SYNC-HAZARD" SKIP_REGULAR_EXPRESSION "SKIPPED:")
  endforeach()
else()
  message(WARNING "idiff not found (Debian: openimageio-tools): golden tests are not built")
endif()

# The glTF loader under libFuzzer (clang; a short fixed run: crashes, sanitizer findings and
# leaks fail it). Seeds: two small files and .glb files made from ../shared, at test time.
find_program(GLOAM_CLANGXX NAMES clang++-14 clang++)
if(GLOAM_CLANGXX)
  add_test(NAME fuzz.gltf_loader
    COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/fuzz
            -DWORK_DIR=${CMAKE_BINARY_DIR}/fuzz -DGENERATOR=${CMAKE_GENERATOR}
            -DCLANG=${GLOAM_CLANGXX} -DRUNS=20000
            -DSHARED_GLTF=${PROJECT_SOURCE_DIR}/../shared/assets/gltf
            -P ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/run_fuzz.cmake)
  set_tests_properties(fuzz.gltf_loader PROPERTIES LABELS fuzz TIMEOUT 900)
else()
  message(WARNING "clang++ not found (Debian: clang-14 libclang-rt-14-dev): no fuzz test")
endif()

# samples/embed: a host application records Gloam's frame into its own command buffer and
# adds a 16x16 badge. Its PNG must match `gloam render` of the same camera everywhere but
# the badge (0.44 % of the pixels; idiff -failpercent 0.5 at 1/255), with validation on.
if(GLOAM_IDIFF)
  add_test(NAME embed.matches_render
    COMMAND ${CMAKE_COMMAND} -DEMBED=$<TARGET_FILE:gloam_embed> -DGLOAM=$<TARGET_FILE:gloam_cli>
            -DIDIFF=${GLOAM_IDIFF} -DOUT_DIR=${GLOAM_TEST_OUTPUT_DIR}/embed
            -P ${CMAKE_CURRENT_SOURCE_DIR}/embed/compare_embed.cmake)
  set_tests_properties(embed.matches_render PROPERTIES LABELS embed ENVIRONMENT "${GLOAM_GPU_ENV}"
    FAIL_REGULAR_EXPRESSION "VUID;SYNC-HAZARD")
endif()

# gloam-viewer under Xvfb (built when GLFW and ImGui are installed).
if(TARGET gloam_viewer)
  add_subdirectory(viewer)
endif()
