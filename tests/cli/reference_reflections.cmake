# gloam reference --reflections: the ray-traced mirror reflections land in the EXR as layer
# reflection_reference (its channel names are plain text in the EXR header), with the
# depth and normal layers beside them; asking for no reference at all is an error.
file(REMOVE_RECURSE ${DIR})
file(MAKE_DIRECTORY ${DIR})
execute_process(COMMAND ${EXE} reference --width 32 --height 18 --reflections
                        --out ${DIR}/refl.exr RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "gloam reference --reflections failed (${rc}): ${out}${err}")
endif()
file(STRINGS ${DIR}/refl.exr names REGEX "reflection_reference\\.[RGB]|depth\\.Z")
foreach(c reflection_reference.R reflection_reference.G reflection_reference.B depth.Z)
  string(FIND "${names}" "${c}" at)
  if(at LESS 0)
    message(FATAL_ERROR "refl.exr has no channel ${c}")
  endif()
endforeach()
execute_process(COMMAND ${EXE} reference --width 32 --height 18 --out ${DIR}/none.exr
                RESULT_VARIABLE rc ERROR_VARIABLE err)
if(rc EQUAL 0 OR NOT err MATCHES "--reflections")
  message(FATAL_ERROR "a reference without a kind must fail naming the kinds (${rc}): ${err}")
endif()
