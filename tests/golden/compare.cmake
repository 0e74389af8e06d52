# Golden-image test: render with the gloam CLI, compare the EXR (beauty and every AOV
# channel) with the committed golden using OpenImageIO's idiff, keep the diff on failure.
#   -fail 0.01 -failpercent 0.2: at most 0.2 % of pixels may differ by more than 0.01
#     (absorbs llvmpipe's last-bit differences between CPUs: approximate reciprocals,
#     vector width), while a moved edge, a missing light or a darkened border fails;
#   -hardfail 0.5: no pixel may differ by more than 0.5 in any channel.
# Regenerate goldens with scripts/update-goldens.sh after a deliberate change, and look at
# them before committing.
file(MAKE_DIRECTORY ${OUT_DIR})
# Shared scenes live outside the repository (../shared): skip cleanly without them.
if(DEFINED SCENE AND NOT EXISTS "${SCENE}")
  message(STATUS "SKIPPED: shared scene ${SCENE} is absent")
  return()
endif()
if(DEFINED SCENE)
  list(APPEND ARGS --scene ${SCENE})
endif()
set(out ${OUT_DIR}/${NAME}.exr)
execute_process(COMMAND ${GLOAM} render ${ARGS} --out ${out} --png ${OUT_DIR}/${NAME}.png
                RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "gloam render failed (${rc})")
endif()
execute_process(COMMAND ${IDIFF} -v -fail 0.01 -failpercent 0.2 -hardfail 0.5
                        -o ${OUT_DIR}/${NAME}.diff.exr ${GOLDEN} ${out}
                RESULT_VARIABLE rc OUTPUT_VARIABLE log ERROR_VARIABLE log)
message(STATUS "${log}")
# idiff exits 0 for PASS, 1 for WARN, 2 for FAIL, more for errors.
if(rc GREATER 1)
  message(FATAL_ERROR "golden mismatch for ${NAME}: diff kept at ${OUT_DIR}/${NAME}.diff.exr")
endif()
file(REMOVE ${OUT_DIR}/${NAME}.diff.exr)
