# `rockdem run` on a file that does not exist: exit code 2 and a message naming the file.
file(REMOVE_RECURSE "${OUT}")
execute_process(COMMAND "${EXE}" run "${SCENARIO}" --out "${OUT}" --quiet
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc STREQUAL "2" OR NOT err MATCHES "no_such_file\\.toml: cannot open the scenario file")
  message(FATAL_ERROR "exit code ${rc}, stderr: ${err}")
endif()
