# The OpenMP wait policy (core/threads.hpp): rockdem's own default (OMP_WAIT_POLICY=passive) when the user
# sets neither OMP_WAIT_POLICY nor GOMP_SPINCOUNT, the user's when set, as summary.json reports it and as
# libgomp itself reads it (OMP_DISPLAY_ENV=verbose prints the runtime's settings; the last block printed is
# that of the process that ran). libgomp's spin count tells the policies apart: 300000 when nothing is set,
# 0 for passive, 3e10 for active.
#   cmake -DEXE=<rockdem> -DSCENARIO=<small run.toml> -DOUT=<dir> -P check_wait_policy.cmake
foreach(v EXE SCENARIO OUT)
  if(NOT DEFINED ${v})
    message(FATAL_ERROR "check_wait_policy.cmake: -D${v}=... is required")
  endif()
endforeach()

# run_with(<name> <expected summary regex> <expected GOMP_SPINCOUNT seen by libgomp> [VAR=value...])
function(run_with name want_policy want_spin)
  set(dir "${OUT}/${name}")
  file(REMOVE_RECURSE "${dir}")
  execute_process(COMMAND ${CMAKE_COMMAND} -E env --unset=OMP_WAIT_POLICY --unset=GOMP_SPINCOUNT
                          --unset=ROCKDEM_DEFAULT_WAIT_POLICY OMP_DISPLAY_ENV=verbose ${ARGN}
                          "${EXE}" run "${SCENARIO}" --out "${dir}" --quiet --set simulation.steps=5
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  set(report "${name}: exit code ${rc}\nstderr: ${err}\nstdout: ${out}")
  if(NOT rc STREQUAL "0")
    message(FATAL_ERROR "${report}")
  endif()
  file(READ "${dir}/summary.json" summary)
  string(JSON policy GET "${summary}" omp_wait_policy)
  if(NOT policy MATCHES "${want_policy}")
    message(FATAL_ERROR "${name}: summary.json omp_wait_policy = '${policy}', expected '${want_policy}'")
  endif()
  string(REGEX MATCHALL "GOMP_SPINCOUNT = '[0-9]+'" seen "${out}${err}")
  list(POP_BACK seen last)
  if(NOT last STREQUAL "GOMP_SPINCOUNT = '${want_spin}'")
    message(FATAL_ERROR "${name}: libgomp read ${last}, expected GOMP_SPINCOUNT = '${want_spin}'\n${report}")
  endif()
  message(STATUS "ok: ${name}: '${policy}', libgomp: ${last}")
endfunction()

run_with(unset "^OMP_WAIT_POLICY=passive \\(rockdem's default\\)$" 0)
run_with(passive "^OMP_WAIT_POLICY=passive \\(set by the user\\)$" 0 OMP_WAIT_POLICY=passive)
run_with(active "^OMP_WAIT_POLICY=active \\(set by the user\\)$" 30000000000 OMP_WAIT_POLICY=active)
run_with(spincount "^GOMP_SPINCOUNT=2500 \\(set by the user\\)$" 2500 GOMP_SPINCOUNT=2500)
