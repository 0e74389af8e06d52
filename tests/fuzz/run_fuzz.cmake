# ctest: build the fuzz target with clang, make the seed corpus, run a fixed number of
# iterations (seeds: make_seeds writes them). Any crash, sanitizer report, leak, timeout or
# oversized allocation makes libFuzzer exit non-zero.
set(build ${WORK_DIR}/build)
set(corpus ${WORK_DIR}/corpus)
file(REMOVE_RECURSE ${corpus})
file(MAKE_DIRECTORY ${corpus})
macro(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "failed (${rc}): ${ARGN}")
  endif()
endmacro()
run(${CMAKE_COMMAND} -S ${SOURCE_DIR} -B ${build} -G ${GENERATOR} -DCMAKE_CXX_COMPILER=${CLANG}
    -DCMAKE_BUILD_TYPE=RelWithDebInfo)
run(${CMAKE_COMMAND} --build ${build})
run(${build}/make_seeds ${SHARED_GLTF} ${corpus})
# -malloc_limit_mb: the target's budget keeps every allocation far below it (gltf_fuzz.cpp),
# so a larger one is a way around the budget and fails the run.
run(${build}/gltf_fuzz -runs=${RUNS} -max_len=65536 -timeout=20 -rss_limit_mb=2048
    -malloc_limit_mb=256 ${corpus})
