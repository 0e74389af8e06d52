# gloam render --shadows --stats: the JSON names the lights with shadow maps and the cascades'
# far view distances (the demo's sun is light 0; balanced has 2 cascades, ascending, the last
# the farthest drawn point, and the notes print the same distances).
file(REMOVE_RECURSE ${DIR})
file(MAKE_DIRECTORY ${DIR})
execute_process(COMMAND ${EXE} render --width 160 --height 90 --shadows --aov beauty
                        --out ${DIR}/s.exr --png ${DIR}/s.png --stats ${DIR}/s.json
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0 OR err MATCHES "validation|VUID|SYNC-HAZARD")
  message(FATAL_ERROR "gloam render --shadows failed (${rc}):\n${out}\n${err}")
endif()
file(READ ${DIR}/s.json json)
string(JSON lights LENGTH "${json}" shadowed_lights)
if(lights LESS 1)
  message(FATAL_ERROR "no shadowed_lights in ${DIR}/s.json")
endif()
string(JSON first GET "${json}" shadowed_lights 0)
if(NOT first EQUAL 0)
  message(FATAL_ERROR "the sun (light 0) should come first, got ${first}")
endif()
string(JSON n LENGTH "${json}" shadow_cascade_splits)
if(NOT n EQUAL 2)
  message(FATAL_ERROR "balanced has 2 cascades, the JSON lists ${n} splits")
endif()
string(JSON a GET "${json}" shadow_cascade_splits 0)
string(JSON b GET "${json}" shadow_cascade_splits 1)
if(NOT a LESS b OR NOT a GREATER 0)
  message(FATAL_ERROR "splits not ascending and positive: ${a}, ${b}")
endif()
