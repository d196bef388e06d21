# cmake -DCOMMAND="prog|arg|..." -DEXPECTED=FILE -DACTUAL=FILE -DREGENERATE="how" -P THIS:
# runs COMMAND ("|" separates the arguments), writes its standard output to ACTUAL and fails
# unless it equals the committed file EXPECTED, saying how to regenerate it.
string(REPLACE "|" ";" command "${COMMAND}")
execute_process(COMMAND ${command} OUTPUT_VARIABLE generated RESULT_VARIABLE status
                ERROR_VARIABLE errors)
if(NOT status EQUAL 0)
  message(FATAL_ERROR "the generator failed (${status}): ${command}\n${errors}")
endif()
file(WRITE "${ACTUAL}" "${generated}")
if(NOT EXISTS "${EXPECTED}")
  message(FATAL_ERROR "${EXPECTED} is missing; generate it with: ${REGENERATE}")
endif()
file(READ "${EXPECTED}" committed)
if(NOT generated STREQUAL committed)
  message(FATAL_ERROR "${EXPECTED} is stale: it differs from what the code generates "
                      "(diff -u ${EXPECTED} ${ACTUAL}). Regenerate it from the source "
                      "directory with: ${REGENERATE}")
endif()
