# --set and sweep --vary reach one table of an array of tables by its index, as summary.json names the keys:
# materials[0].density, interactions[0].bond_tensile_strength. On the single-bond example (the bond breaks at
# step 715 at R_n = 1e5 N/m, its trial force growing by k_n * 7 nm per step), half the bond strength breaks it
# at step 358; an index beyond the tables is bad input (exit code 2) that says how many there are.
#   cmake -DEXE=<rockdem> -DSCENARIO=<bond_tension.toml> -DOUT=<dir> -P check_set_array_of_tables.cmake
foreach(v EXE SCENARIO OUT)
  if(NOT DEFINED ${v})
    message(FATAL_ERROR "check_set_array_of_tables.cmake: -D${v}=... is required")
  endif()
endforeach()
file(REMOVE_RECURSE "${OUT}")

function(rockdem expected_rc)
  execute_process(COMMAND "${EXE}" ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  set(err "${err}" PARENT_SCOPE)
  if(NOT rc STREQUAL "${expected_rc}")
    message(FATAL_ERROR "command: ${EXE} ${ARGN}\nexit code ${rc}, expected ${expected_rc}\nstderr: ${err}\nstdout: ${out}")
  endif()
endfunction()

function(expect_input summary_file key expected)
  file(READ "${summary_file}" summary)
  string(JSON value GET "${summary}" inputs "${key}")
  if(NOT value EQUAL expected)
    message(FATAL_ERROR "${summary_file}: inputs.${key} = ${value}, expected ${expected}")
  endif()
endfunction()

# run --set
rockdem(0 run "${SCENARIO}" --quiet --out "${OUT}/run" --set simulation.steps=400
        --set materials[0].density=2700 --set interactions[0].bond_tensile_strength=5e4)
expect_input("${OUT}/run/summary.json" "materials[0].density" 2700)
expect_input("${OUT}/run/summary.json" "interactions[0].bond_tensile_strength" 50000)
file(STRINGS "${OUT}/run/broken_bonds.csv" lines)
list(LENGTH lines n)
if(NOT n EQUAL 2)
  message(FATAL_ERROR "broken_bonds.csv: ${n} lines, expected a header and one row:\n${lines}")
endif()
list(GET lines 1 row)
if(NOT row MATCHES "^3\\.58e-06,358,0,1,")
  message(FATAL_ERROR "the bond of half the strength should break at step 358: '${row}'")
endif()

# sweep --vary (and sweep --set)
rockdem(0 sweep "${SCENARIO}" --quiet --out "${OUT}/sweep" --set simulation.steps=20
        --vary interactions[0].friction_coefficient=0.3,0.5)
file(STRINGS "${OUT}/sweep/sweep.csv" lines)
list(LENGTH lines n)
if(NOT n EQUAL 3)
  message(FATAL_ERROR "sweep.csv has ${n} lines, expected a header and 2 rows:\n${lines}")
endif()
list(GET lines 0 header)
if(NOT header MATCHES "^interactions\\[0\\]\\.friction_coefficient,status")
  message(FATAL_ERROR "sweep.csv header: ${header}")
endif()
expect_input("${OUT}/sweep/run_000/summary.json" "interactions[0].friction_coefficient" 0.3)
expect_input("${OUT}/sweep/run_001/summary.json" "interactions[0].friction_coefficient" 0.5)

# an index out of range
rockdem(2 run "${SCENARIO}" --quiet --out "${OUT}/bad" --set materials[1].density=2700)
if(NOT err MATCHES "^error: --set: materials\\[1\\]\\.density: index 1 is out of range: the scenario has 1 \\[\\[materials\\]\\] table")
  message(FATAL_ERROR "unexpected message: ${err}")
endif()
rockdem(2 sweep "${SCENARIO}" --quiet --out "${OUT}/bad_sweep" --vary interactions[2].friction_coefficient=0.3,0.5)
if(NOT err MATCHES "index 2 is out of range: the scenario has 1 \\[\\[interactions\\]\\] table")
  message(FATAL_ERROR "unexpected message: ${err}")
endif()
message(STATUS "ok: --set and --vary on arrays of tables")
