file(MAKE_DIRECTORY ${OUT_DIR})
macro(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "failed (${rc}): ${ARGN}")
  endif()
endmacro()
run(${EMBED} ${OUT_DIR}/embed.png)
run(${GLOAM} render --width 320 --height 180 --out ${OUT_DIR}/render.exr --png ${OUT_DIR}/render.png)
execute_process(COMMAND ${IDIFF} -v -fail 0.004 -failpercent 0.5 -o ${OUT_DIR}/embed_diff.png
                        ${OUT_DIR}/render.png ${OUT_DIR}/embed.png
                RESULT_VARIABLE rc OUTPUT_VARIABLE log ERROR_VARIABLE log)
message(STATUS "${log}")
if(rc GREATER 1)  # 0 PASS, 1 WARN, 2 FAIL
  message(FATAL_ERROR "embed output differs from gloam render beyond the badge")
endif()
