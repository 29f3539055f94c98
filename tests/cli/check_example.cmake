# Runs an example scenario, `rockdem run SCENARIO --out OUT --quiet [smoke arguments]`, and checks that it
# exits with 0, that summary.json, history.csv, particles.csv and broken_bonds.csv exist and are not empty,
# and that summary.json says "completed".
# A long example may shorten its smoke run with a comment line `# smoke: <extra arguments>`, e.g.
# `# smoke: --set simulation.steps=200`. Without one, an example that states neither simulation.steps nor
# simulation.duration (an experiment that runs to its stop rule: minutes) is capped at 200 steps, so that
# the smoke test checks the whole pipeline, not the experiment's result.
# With -DBROKEN_BONDS_ROWS=<n>, broken_bonds.csv must hold exactly n rows after its header, and with
# -DBROKEN_BONDS_REGEX=<regex> each of them must match it.
#   cmake -DEXE=<rockdem> -DSCENARIO=<file.toml> -DOUT=<dir> [-DBROKEN_BONDS_ROWS=1 -DBROKEN_BONDS_REGEX=...] -P check_example.cmake
foreach(v EXE SCENARIO OUT)
  if(NOT DEFINED ${v})
    message(FATAL_ERROR "check_example.cmake: -D${v}=... is required")
  endif()
endforeach()

set(extra "")
file(STRINGS "${SCENARIO}" smoke_lines REGEX "^# smoke: ")
if(smoke_lines)
  list(GET smoke_lines 0 smoke_line)
  string(REGEX REPLACE "^# smoke: " "" smoke_args "${smoke_line}")
  separate_arguments(extra UNIX_COMMAND "${smoke_args}")
else()
  file(STRINGS "${SCENARIO}" run_length_lines REGEX "^[ \t]*(steps|duration)[ \t]*=")
  if(NOT run_length_lines)
    set(extra --set simulation.steps=200)
  endif()
endif()

file(REMOVE_RECURSE "${OUT}")
execute_process(COMMAND "${EXE}" run "${SCENARIO}" --out "${OUT}" --quiet ${extra}
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
set(report "command: ${EXE} run ${SCENARIO} --out ${OUT} --quiet ${extra}\nexit code: ${rc}\nstderr: ${err}\nstdout: ${out}")
if(NOT rc STREQUAL "0")
  message(FATAL_ERROR "expected exit code 0\n${report}")
endif()
foreach(f summary.json history.csv particles.csv broken_bonds.csv)
  if(NOT EXISTS "${OUT}/${f}")
    message(FATAL_ERROR "missing output ${OUT}/${f}\n${report}")
  endif()
  file(SIZE "${OUT}/${f}" size)
  if(size EQUAL 0)
    message(FATAL_ERROR "empty output ${OUT}/${f}\n${report}")
  endif()
endforeach()
file(READ "${OUT}/summary.json" summary)
if(NOT summary MATCHES "\"status\": \"completed\"")
  message(FATAL_ERROR "summary.json does not say \"status\": \"completed\"\n${summary}")
endif()

if(DEFINED BROKEN_BONDS_ROWS)
  file(STRINGS "${OUT}/broken_bonds.csv" lines)
  list(LENGTH lines n)
  math(EXPR rows "${n} - 1")
  if(NOT rows EQUAL BROKEN_BONDS_ROWS)
    message(FATAL_ERROR "broken_bonds.csv has ${rows} rows, expected ${BROKEN_BONDS_ROWS}:\n${lines}")
  endif()
  if(DEFINED BROKEN_BONDS_REGEX AND rows GREATER 0)
    foreach(k RANGE 1 ${rows})
      list(GET lines ${k} row)
      if(NOT row MATCHES "${BROKEN_BONDS_REGEX}")
        message(FATAL_ERROR "broken_bonds.csv row ${k} '${row}' does not match '${BROKEN_BONDS_REGEX}'")
      endif()
    endforeach()
  endif()
endif()
message(STATUS "ok: ${SCENARIO}")
