# ctest: outputs never destroy (docs/robustness.md). MODE is one of
#   failed_write     a write that fails (file-size limit) leaves the previous files identical
#   checked_first    a --stats that cannot be written fails before the frame: EXR and PNG
#                    untouched
#   same_file        --png naming the --out file (directly, via ./ or a link) is an error
#   non_regular      a FIFO or /dev/null as --png is refused, and stays what it was
# EXE, DIR, MODE, PRLIMIT (failed_write only). Never /dev/full: before the fix a failed PNG
# write removed its target, and these tests run as root in CI.
cmake_policy(VERSION 3.25)
file(REMOVE_RECURSE ${DIR})
file(MAKE_DIRECTORY ${DIR})
get_filename_component(DIR_NAME ${DIR} NAME)
set(common --no-ssao --lights 4)

# Runs gloam render with ARGN; sets rc and log in the caller.
macro(render)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE o ERROR_VARIABLE e
                  TIMEOUT 60)
  set(log "${o}${e}")
  message(STATUS "exit ${rc}: ${log}")
  if(log MATCHES "VUID|SYNC-HAZARD|validation (error|warning)")
    message(FATAL_ERROR "validation message")
  endif()
endmacro()
macro(expect_failure text)
  if(NOT rc MATCHES "^[0-9]+$" OR rc GREATER 127)
    message(FATAL_ERROR "abnormal exit (crash, signal or timeout): ${rc}")
  endif()
  if(rc EQUAL 0)
    message(FATAL_ERROR "expected a non-zero exit")
  endif()
  string(FIND "${log}" "${text}" at)
  if(at EQUAL -1)
    message(FATAL_ERROR "expected the message to contain: ${text}")
  endif()
endmacro()
# The good outputs of a first run, and their hashes.
macro(first_run)
  render(${EXE} render --width 32 --height 18 ${common} --out ${DIR}/o.exr --png ${DIR}/o.png
         --stats ${DIR}/o.json)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "the first render failed")
  endif()
  foreach(f o.exr o.png o.json)
    file(SHA256 ${DIR}/${f} before_${f})
  endforeach()
endmacro()
macro(expect_unchanged)
  foreach(f ${ARGN})
    if(NOT EXISTS ${DIR}/${f})
      message(FATAL_ERROR "${f} was removed")
    endif()
    file(SHA256 ${DIR}/${f} now)
    if(NOT now STREQUAL before_${f})
      message(FATAL_ERROR "${f} changed")
    endif()
  endforeach()
  file(GLOB leftovers ${DIR}/.*tmp-*)
  if(leftovers)
    message(FATAL_ERROR "temporary files left behind: ${leftovers}")
  endif()
endmacro()

if(MODE STREQUAL "failed_write")
  first_run()
  # A larger frame under a 2 KiB file-size limit: the EXR write fails (EFBIG; gloam ignores
  # SIGXFSZ). Mesa's shader cache is off so that only gloam's own outputs meet the limit.
  render(${CMAKE_COMMAND} -E env MESA_SHADER_CACHE_DISABLE=true ${PRLIMIT} --fsize=2048
         ${EXE} render --width 64 --height 36 ${common} --out ${DIR}/o.exr --png ${DIR}/o.png
         --stats ${DIR}/o.json)
  expect_failure("the previous file is untouched")
  expect_unchanged(o.exr o.png o.json)
elseif(MODE STREQUAL "checked_first")
  first_run()
  # A folder that exists but cannot take the file: the old check looked at the folder only,
  # so the frame ran and the EXR and PNG were replaced before --stats failed.
  file(MAKE_DIRECTORY ${DIR}/taken.json)
  render(${EXE} render --width 64 --height 36 ${common} --out ${DIR}/o.exr --png ${DIR}/o.png
         --stats ${DIR}/taken.json)
  expect_failure("--stats: cannot write '${DIR}/taken.json': it is a directory")
  expect_unchanged(o.exr o.png)
  render(${EXE} render --width 64 --height 36 ${common} --out ${DIR}/o.exr --png ${DIR}/o.png
         --stats ${DIR}/missing/s.json)
  expect_failure("--stats: cannot write '${DIR}/missing/s.json'")
  expect_unchanged(o.exr o.png)
elseif(MODE STREQUAL "same_file")
  first_run()
  file(CREATE_LINK o.exr ${DIR}/link.png SYMBOLIC)
  foreach(png ${DIR}/o.exr ${DIR}/./o.exr ${DIR}/link.png)
    render(${EXE} render --width 64 --height 36 ${common} --out ${DIR}/o.exr --png ${png})
    expect_failure("is the same file as --out")
  endforeach()
  render(${EXE} render --width 64 --height 36 ${common} --out ${DIR}/o.exr --png ${DIR}/o.png
         --stats ${DIR}/../${DIR_NAME}/o.png)
  expect_failure("--stats '${DIR}/../${DIR_NAME}/o.png' is the same file as --png")
  expect_unchanged(o.exr o.png)
elseif(MODE STREQUAL "non_regular")
  execute_process(COMMAND mkfifo ${DIR}/fifo.png RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "mkfifo failed")
  endif()
  foreach(png ${DIR}/fifo.png /dev/null)
    render(${EXE} render --width 32 --height 18 ${common} --out ${DIR}/o.exr --png ${png})
    expect_failure("not a regular file")
  endforeach()
  execute_process(COMMAND test -p ${DIR}/fifo.png RESULT_VARIABLE fifo)
  execute_process(COMMAND test -c /dev/null RESULT_VARIABLE null)
  if(NOT fifo EQUAL 0 OR NOT null EQUAL 0)
    message(FATAL_ERROR "the FIFO or /dev/null is no longer what it was")
  endif()
  if(EXISTS ${DIR}/o.exr)
    message(FATAL_ERROR "the EXR was written although --png was refused")
  endif()
else()
  message(FATAL_ERROR "unknown MODE ${MODE}")
endif()
