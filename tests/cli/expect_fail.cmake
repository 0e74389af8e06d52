# Runs EXE with ARGS; passes only if it exits non-zero, prints EXPECT, shows no sign of a
# crash (signal exit) and no validation message.
execute_process(COMMAND ${EXE} ${ARGS} RESULT_VARIABLE rc OUTPUT_VARIABLE out
                ERROR_VARIABLE err)
set(all "${out}${err}")
message(STATUS "exit: ${rc}\n${all}")
if(rc EQUAL 0)
  message(FATAL_ERROR "expected a non-zero exit")
endif()
if(NOT rc MATCHES "^[0-9]+$" OR rc GREATER 127)
  message(FATAL_ERROR "abnormal exit (crash?): ${rc}")
endif()
string(FIND "${all}" "${EXPECT}" found)
if(found EQUAL -1)
  message(FATAL_ERROR "expected the message to contain: ${EXPECT}")
endif()
if(all MATCHES "VUID|SYNC-HAZARD|validation (error|warning)")
  message(FATAL_ERROR "validation message on bad input")
endif()
