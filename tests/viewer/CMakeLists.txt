# gloam-viewer under Xvfb on lavapipe with validation + synchronization validation (label
# viewer). Each test skips with a clear message when xvfb-run (or a shared scene) is absent.
find_program(GLOAM_XVFB_RUN xvfb-run)
if(NOT GLOAM_XVFB_RUN)
  message(STATUS "xvfb-run not found (Debian: xvfb xauth): the viewer tests will skip")
  set(GLOAM_XVFB_RUN "")
endif()
# Xvfb has no window manager; test_wm is the least one that makes iconify happen.
find_package(X11 QUIET)
if(X11_FOUND)
  add_executable(gloam_test_wm test_wm.cpp)
  target_link_libraries(gloam_test_wm PRIVATE X11::X11 gloam_warnings)
endif()
set(out ${GLOAM_TEST_OUTPUT_DIR}/viewer)
set(viewer_display 300)
function(gloam_viewer_test name)
  cmake_parse_arguments(T "WM" "SCENE;SAVED;UI_SHOT" "ARGS;EXPECT;RENDER_ARGS" ${ARGN})
  math(EXPR display "${viewer_display} + 10")
  set(viewer_display ${display} PARENT_SCOPE)
  set(extra)
  if(T_SCENE)
    list(APPEND extra -DSCENE=${T_SCENE})
  endif()
  if(T_WM)
    list(APPEND extra -DWM=$<TARGET_FILE:gloam_test_wm>)
  endif()
  if(T_UI_SHOT)
    list(APPEND extra -DUI_SHOT=${T_UI_SHOT})
  endif()
  if(T_SAVED)
    list(APPEND extra -DSAVED=${T_SAVED})
  endif()
  add_test(NAME viewer.${name}
    COMMAND ${CMAKE_COMMAND} -DVIEWER=$<TARGET_FILE:gloam_viewer> -DXVFB_RUN=${GLOAM_XVFB_RUN}
            -DDISPLAY_BASE=${display} -DOUT_DIR=${out} -DNAME=${name}
            -DGLOAM=$<TARGET_FILE:gloam_cli> -DIDIFF=${GLOAM_IDIFF}
            "-DARGS=${T_ARGS}" "-DEXPECT=${T_EXPECT}" "-DRENDER_ARGS=${T_RENDER_ARGS}"
            ${extra}
            -P ${CMAKE_CURRENT_SOURCE_DIR}/run_viewer.cmake)
  set_tests_properties(viewer.${name} PROPERTIES LABELS viewer ENVIRONMENT "${GLOAM_GPU_ENV}"
    FAIL_REGULAR_EXPRESSION "VUID;SYNC-HAZARD" SKIP_REGULAR_EXPRESSION "SKIPPED:" TIMEOUT 180)
endfunction()

# (a) A fixed number of frames: exit 0, no validation message, and the screenshot (Gloam's
# image without the panel) matches `gloam render` of the same scene, camera and size; the
# F12/P save path (--save-last) writes the EXR and the same PNG; --screenshot-ui shows the
# panel that --screenshot leaves out.
set(size --width;320;--height;180)
gloam_viewer_test(screenshot_matches_render
  ARGS ${size};--frames;3;--screenshot;${out}/screenshot_matches_render.png;--save-last;${out}/saved;--screenshot-ui;${out}/screenshot_ui.png
  RENDER_ARGS ${size}
  SAVED saved
  UI_SHOT ${out}/screenshot_ui.png
  EXPECT "screenshot .*screenshot_matches_render.png \\(320x180\\)")
# (d) A debug view is what it says: the viewer's normal view matches `gloam render --view
# normal`, whose mapping the GPU test (view_test.cpp) checks against the normal AOV.
gloam_viewer_test(normal_view_matches_render
  ARGS ${size};--view;normal;--frames;2;--screenshot;${out}/normal_view_matches_render.png
  RENDER_ARGS ${size};--view;normal)
# (f) The Shadows section of the panel: its changes (shadows on, 2 cascades of 512^2, the
# shadow-map view, the cascades view), one a frame through the panel's apply path, each
# planned (the log shows the plan's maps), and the last frame's cascades view matches
# `gloam render` with the same settings.
gloam_viewer_test(shadow_panel
  ARGS ${size};--shadow-panel-test;--frames;4;--screenshot;${out}/shadow_panel.png
  RENDER_ARGS ${size};--shadows;--shadow-cascades;2;--shadow-size;512;--view;cascades
  EXPECT "frame 0: shadows off, view beauty, 0 shadow maps"
         "frame 1: shadows on, view beauty, [1-9][0-9]* shadow maps of 512, 2 cascades"
         "frame 2: shadows on, view shadow_map, [1-9][0-9]* shadow maps of 512, 2 cascades"
         "frame 3: shadows on, view cascades, [1-9][0-9]* shadow maps of 512, 2 cascades")
gloam_viewer_test(cycle_views_shadows
  ARGS --width;160;--height;90;--shadows;--depth-layers;2;--ssr-fallback;sky;--cycle-views;--view;cascades;--frames;5
  EXPECT "frame 0: view cascades;frame 1: view shadow_map;frame 2: view depth_back;frame 3: view fallback_weight;frame 4: view beauty")
# (b) Resizes (larger, odd, smaller), an iconify and restore, back to the start size; with
# test_wm the iconify takes effect and the viewer must wait, not present, while minimised.
set(resize_expect "swapchain recreated at 240x135;swapchain recreated at 81x46"
                  "swapchain recreated at 160x90;12 frames")
if(TARGET gloam_test_wm)
  gloam_viewer_test(resize WM
    ARGS --width;160;--height;90;--resize-test
    EXPECT ${resize_expect} "test_wm: iconify" "minimised \\(81x46\\): waiting")
else()
  message(STATUS "libx11-dev not found: viewer.resize runs without a window manager")
  gloam_viewer_test(resize ARGS --width;160;--height;90;--resize-test EXPECT ${resize_expect})
endif()
# (c) Every debug view on the demo scene, then a few frames of each shared glTF scene, each
# starting at another view so the shared scenes together cover all of them.
gloam_viewer_test(cycle_views_demo
  ARGS --width;160;--height;90;--cycle-views;--frames;12
  EXPECT "frame 0: view beauty;frame 11: view emissive")
set(views beauty albedo normal depth roughness metallic ao ao_raw reflection reflection_weight
          lights emissive)
set(i 0)
foreach(model AlphaBlendModeTest BoxTextured Cameras DamagedHelmet LightsPunctualLamp
              MetalRoughSpheresNoTextures NegativeScaleTest NormalTangentMirrorTest
              NormalTangentTest OrientationTest TextureCoordinateTest ToyCar TwoSidedPlane
              WaterBottle)
  math(EXPR first "(${i} * 3) % 12")
  list(GET views ${first} view)
  gloam_viewer_test(cycle_views_${model}
    SCENE ${PROJECT_SOURCE_DIR}/../shared/assets/gltf/${model}/glTF/${model}.gltf
    ARGS --width;160;--height;90;--cycle-views;--view;${view};--frames;3;--hide-ui
    EXPECT "3 frames")
  math(EXPR i "${i} + 1")
endforeach()

# (e) Moving content with two frames in flight: the demo's lights orbit, and the generated
# animated file (tests/corpus/hostile.h, animatedGltf) plays; no validation message.
gloam_viewer_test(orbit_lights
  ARGS --width;160;--height;90;--orbit-lights;--frames;8
  EXPECT "8 frames;lights orbited [0-9.]+ degrees")
gloam_viewer_test(animation_plays
  ARGS --scene;${GLOAM_TEST_OUTPUT_DIR}/animated.gltf;--width;160;--height;90;--frames;8
  EXPECT "8 frames;animation 'spin' at t = [0-9.]+ s of 2.00 \\(playing\\)")
set_tests_properties(viewer.animation_plays PROPERTIES FIXTURES_REQUIRED animated_file)

# Bad input: a message naming the problem, a non-zero exit, no window needed.
function(gloam_viewer_fail name expect)
  add_test(NAME viewer.${name}
    COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:gloam_viewer> -DEXPECT=${expect}
            "-DARGS=${ARGN}" -P ${PROJECT_SOURCE_DIR}/tests/cli/expect_fail.cmake)
  set_tests_properties(viewer.${name} PROPERTIES LABELS viewer ENVIRONMENT "${GLOAM_GPU_ENV}")
endfunction()
gloam_viewer_fail(missing_scene "/nonexistent/x.gltf" --scene;/nonexistent/x.gltf)
gloam_viewer_fail(zero_size "--width 0 is outside 1..16384" --width;0)
gloam_viewer_fail(absurd_size "--width 100000 is outside 1..16384" --width;100000;--height;100000)
gloam_viewer_fail(unknown_view "unknown view 'bogus'" --view;bogus)
gloam_viewer_fail(no_display "GLFW could not open the display" --frames;1)
set_tests_properties(viewer.no_display PROPERTIES ENVIRONMENT "${GLOAM_GPU_ENV};DISPLAY=:4242")
gloam_viewer_fail(unavailable_view "view 'normal' cannot be shown: the forward mode"
                  --mode;forward;--view;normal)
