# `rockdem run --stop-after-steps N` stops after exactly N steps with exit code 0, writes the outputs as at the
# end and records status "stopped". On examples/bond_tension.toml, whose bond breaks at step 715: after 700
# steps no bond has broken, after 720 exactly one has.
#   cmake -DEXE=<rockdem> -DSCENARIO=<bond_tension.toml> -DOUT=<dir> -P check_stop_after_steps.cmake
foreach(v EXE SCENARIO OUT)
  if(NOT DEFINED ${v})
    message(FATAL_ERROR "check_stop_after_steps.cmake: -D${v}=... is required")
  endif()
endforeach()
foreach(steps_and_broken "700;0" "720;1")
  list(GET steps_and_broken 0 steps)
  list(GET steps_and_broken 1 broken_expected)
  set(out_dir "${OUT}/${steps}")
  file(REMOVE_RECURSE "${out_dir}")
  execute_process(COMMAND "${EXE}" run "${SCENARIO}" --out "${out_dir}" --quiet --stop-after-steps ${steps}
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc STREQUAL "0")
    message(FATAL_ERROR "--stop-after-steps ${steps}: exit code ${rc}\nstderr: ${err}\nstdout: ${out}")
  endif()
  file(READ "${out_dir}/summary.json" summary)
  string(JSON done GET "${summary}" steps)
  string(JSON status GET "${summary}" status)
  string(JSON broken GET "${summary}" bonds_broken)
  if(NOT done EQUAL steps OR NOT status STREQUAL "stopped" OR NOT broken EQUAL broken_expected)
    message(FATAL_ERROR "--stop-after-steps ${steps}: steps = ${done}, status = ${status}, bonds_broken = ${broken}; "
                        "expected ${steps}, stopped, ${broken_expected}")
  endif()
endforeach()
message(STATUS "ok: stopped after 700 steps with no bond broken, after 720 with one")
