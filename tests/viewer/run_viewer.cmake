# Runs gloam-viewer under Xvfb (lavapipe, validation on via the test environment) and checks
# its exit code, its log and, when asked, its screenshot against a `gloam render` PNG.
#   VIEWER, XVFB_RUN (may be empty), DISPLAY_BASE (first X display number to try),
#   OUT_DIR, NAME, ARGS (viewer arguments), SCENE (optional: skip when absent),
#   WM (optional: tests/viewer/test_wm, run around the viewer as its window manager),
#   EXPECT (optional: regexes the log must match, ';'-separated),
#   GLOAM + IDIFF + RENDER_ARGS (optional: render a reference PNG and compare the screenshot
#   OUT_DIR/NAME.png with it: -fail 0.004 -failpercent 0.1 -hardfail 0.02, i.e. at most 0.1 %
#   of pixels may differ by more than 1/255 and none by more than 5/255).
#   UI_SHOT (optional): the --screenshot-ui image, which must differ from the screenshot in
#   more than 5 % of its pixels (the panel).
#   SAVED (optional): also compare the --save-last PNG with the screenshot and require its EXR.
if(NOT XVFB_RUN)
  message(STATUS "SKIPPED: xvfb-run not found (Debian: apt-get install xvfb xauth)")
  return()
endif()
if(RENDER_ARGS AND NOT IDIFF)
  message(STATUS "SKIPPED: idiff not found (Debian: openimageio-tools)")
  return()
endif()
if(DEFINED SCENE AND NOT EXISTS "${SCENE}")
  message(STATUS "SKIPPED: shared scene ${SCENE} is absent")
  return()
endif()
if(DEFINED SCENE)
  list(PREPEND ARGS --scene ${SCENE})
endif()
file(MAKE_DIRECTORY ${OUT_DIR})
# A 24-bit screen (xvfb-run's default is 8-bit, which lavapipe's X11 surface cannot use);
# -n gives each test its own first display number so parallel tests do not race for one.
execute_process(
  COMMAND ${XVFB_RUN} -a -n ${DISPLAY_BASE} -s "-screen 0 1024x768x24" ${WM} ${VIEWER} ${ARGS}
  RESULT_VARIABLE rc OUTPUT_VARIABLE log ERROR_VARIABLE log TIMEOUT 120)
message(STATUS "${log}")
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "gloam-viewer exited with ${rc} (3: validation messages)")
endif()
foreach(re IN LISTS EXPECT)
  if(NOT log MATCHES "${re}")
    message(FATAL_ERROR "the log does not show '${re}'")
  endif()
endforeach()
if(log MATCHES "unavailable" AND NOT DEFINED SCENE)
  message(FATAL_ERROR "a debug view was unavailable on the demo scene")
endif()

macro(compare reference image what)
  execute_process(COMMAND ${IDIFF} -v -fail 0.004 -failpercent 0.1 -hardfail 0.02
                          -o ${OUT_DIR}/${NAME}.diff.png ${reference} ${image}
                  RESULT_VARIABLE drc OUTPUT_VARIABLE dlog ERROR_VARIABLE dlog)
  message(STATUS "${what}: ${dlog}")
  if(drc GREATER 1)  # 0 PASS, 1 WARN, 2 FAIL
    message(FATAL_ERROR "${what} differs: diff kept at ${OUT_DIR}/${NAME}.diff.png")
  endif()
  file(REMOVE ${OUT_DIR}/${NAME}.diff.png)
endmacro()

if(RENDER_ARGS)
  execute_process(COMMAND ${GLOAM} render ${RENDER_ARGS} --aov beauty
                          --out ${OUT_DIR}/${NAME}.render.exr --png ${OUT_DIR}/${NAME}.render.png
                  RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "gloam render failed (${rc})")
  endif()
  compare(${OUT_DIR}/${NAME}.render.png ${OUT_DIR}/${NAME}.png "screenshot vs gloam render")
endif()
if(DEFINED UI_SHOT)
  # The panel is drawn (the window differs from Gloam's image) and kept out of --screenshot.
  execute_process(COMMAND ${IDIFF} -fail 0.004 -failpercent 5 ${OUT_DIR}/${NAME}.png ${UI_SHOT}
                  RESULT_VARIABLE drc OUTPUT_QUIET ERROR_QUIET)
  if(NOT drc EQUAL 2)
    message(FATAL_ERROR "the --screenshot-ui image ${UI_SHOT} does not show the panel")
  endif()
endif()
if(DEFINED SAVED)
  if(NOT EXISTS ${OUT_DIR}/${SAVED}.exr)
    message(FATAL_ERROR "the save wrote no ${OUT_DIR}/${SAVED}.exr")
  endif()
  compare(${OUT_DIR}/${NAME}.png ${OUT_DIR}/${SAVED}.png "saved PNG vs screenshot")
endif()
