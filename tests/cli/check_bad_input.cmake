# Runs `rockdem run SCENARIO --out OUT --quiet` on a malformed scenario and checks that it fails the way the
# file says: exit code 2 (bad input) and a message on stderr that matches the regular expression on the
# file's first line, written `# expect: <regex>` (CMake regex syntax).
#   cmake -DEXE=<rockdem> -DSCENARIO=<file.toml> -DOUT=<dir> -P check_bad_input.cmake
foreach(v EXE SCENARIO OUT)
  if(NOT DEFINED ${v})
    message(FATAL_ERROR "check_bad_input.cmake: -D${v}=... is required")
  endif()
endforeach()

file(STRINGS "${SCENARIO}" first_line LIMIT_COUNT 1)
if(NOT first_line MATCHES "^# expect: (.+)$")
  message(FATAL_ERROR "${SCENARIO}: the first line must be '# expect: <regex>', found '${first_line}'")
endif()
set(expected "${CMAKE_MATCH_1}")

file(REMOVE_RECURSE "${OUT}")
execute_process(COMMAND "${EXE}" run "${SCENARIO}" --out "${OUT}" --quiet
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
set(report "exit code: ${rc}\nstderr: ${err}\nstdout: ${out}")
if(NOT rc STREQUAL "2")
  message(FATAL_ERROR "expected exit code 2 (bad input)\n${report}")
endif()
if(NOT err MATCHES "${expected}")
  message(FATAL_ERROR "stderr does not match '${expected}'\n${report}")
endif()
if(NOT err MATCHES "^error: ")
  message(FATAL_ERROR "stderr should start with 'error: '\n${report}")
endif()
if(EXISTS "${OUT}/summary.json")
  message(FATAL_ERROR "a refused scenario must not write outputs, found ${OUT}/summary.json")
endif()
message(STATUS "ok: exit code 2, ${err}")
