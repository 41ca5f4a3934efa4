# Runs `dyson check` on one file and checks what a user sees: exit status 1 for a fail_ file
# (never a crash), 0 otherwise; errors as `file:line:col: error: message`, then the source line,
# then a caret.
execute_process(COMMAND ${DYSON} check ${FILE} WORKING_DIRECTORY ${SOURCE_DIR}
                RESULT_VARIABLE status ERROR_VARIABLE err OUTPUT_VARIABLE out)
get_filename_component(name ${FILE} NAME)
if(name MATCHES "^fail_")
  if(NOT status EQUAL 1)
    message(FATAL_ERROR "dyson check ${FILE}: exit status '${status}', expected 1\n${err}")
  endif()
  string(REGEX REPLACE "\n.*" "" first_line "${err}")
  string(REGEX MATCH "^[^:\n]+\\.dnd:[0-9]+:[0-9]+: error: .+" located "${first_line}")
  if(NOT located)
    message(FATAL_ERROR "dyson check ${FILE}: first line is not 'file:line:col: error: message':\n${err}")
  endif()
  string(REGEX MATCH "^[^\n]*\n[^\n]*\n[ \t]*\\^" caret "${err}")
  if(NOT caret)
    message(FATAL_ERROR "dyson check ${FILE}: no source line and caret after the error:\n${err}")
  endif()
else()
  if(NOT status EQUAL 0)
    message(FATAL_ERROR "dyson check ${FILE}: exit status '${status}', expected 0\n${err}")
  endif()
endif()
