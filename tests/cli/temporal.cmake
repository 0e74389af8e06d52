# Temporal reuse through the CLI (docs/temporal.md): a run of frames along a path written
# with --out-pattern (every frame's EXR exists), a path from a JSON file, and
# `bench --temporal`, whose JSON holds one value per frame for every series, and a reference
# traced from a path's last camera.
file(REMOVE_RECURSE ${DIR})
file(MAKE_DIRECTORY ${DIR})
function(run)
  execute_process(COMMAND ${EXE} ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  message(STATUS "${EXE} ${ARGN}\nexit ${rc}\n${out}${err}")
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "exit ${rc}")
  endif()
  if("${out}${err}" MATCHES "VUID|SYNC-HAZARD|validation (error|warning)")
    message(FATAL_ERROR "validation message")
  endif()
  set(OUT "${out}" PARENT_SCOPE)
endfunction()
set(small --width 160 --height 90 --lights 4)
run(render ${small} --temporal on --frames 3 --path orbit --out-pattern ${DIR}/f%02d.exr
    --out ${DIR}/last.exr --png ${DIR}/last.png --aov ao,history)
foreach(f f00.exr f01.exr f02.exr last.exr last.png)
  if(NOT EXISTS ${DIR}/${f})
    message(FATAL_ERROR "${f} was not written")
  endif()
endforeach()
if(NOT OUT MATCHES "3 frames along 'orbit'")
  message(FATAL_ERROR "the run did not say its frames and path")
endif()
file(WRITE ${DIR}/path.json
     "{\"keys\": [{\"time\": 0, \"position\": [0, 3, 9], \"target\": [0, 0, 0]},\n"
     "           {\"time\": 0.1, \"position\": [1, 3, 9], \"target\": [0, 0, 0]}]}")
run(render ${small} --temporal ao --frames 2 --path ${DIR}/path.json --out ${DIR}/file.exr
    --png ${DIR}/file.png)
run(bench --temporal ${small} --frames 3 --presets fast --reference-rays 4 --json ${DIR}/t.json)
file(READ ${DIR}/t.json json)
string(JSON runs LENGTH "${json}" runs)
if(NOT runs EQUAL 3)  # single, temporal, jittered on the static path
  message(FATAL_ERROR "expected 3 runs, got ${runs}")
endif()
foreach(series ao_mae frame_ms ao_ms ssao_ms ao_resolve_ms history_ms)
  string(JSON n LENGTH "${json}" runs 1 ${series})
  if(NOT n EQUAL 3)
    message(FATAL_ERROR "${series}: ${n} values for 3 frames")
  endif()
endforeach()
# The AO reference from the camera of a path's last frame (gloam reference --frames --path).
run(reference --width 32 --height 18 --lights 4 --ao --rays 2 --frames 3 --path orbit
    --out ${DIR}/ref_orbit.exr)
if(NOT EXISTS ${DIR}/ref_orbit.exr)
  message(FATAL_ERROR "ref_orbit.exr was not written")
endif()
