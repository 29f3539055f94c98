# The OpenMP wait policy (core/threads.hpp): rockdem's choice when the user sets neither OMP_WAIT_POLICY nor
# GOMP_SPINCOUNT (passive when its threads and the tasks running at start would share a core, which --threads
# 64 always does; else the runtime's spinning default), the user's when set, as summary.json reports it and as
# libgomp itself reads it (OMP_DISPLAY_ENV=verbose prints the runtime's settings; the last block printed is
# that of the process that ran). libgomp's spin count tells the policies apart: 300000 when nothing is set,
# 0 for passive, 3e10 for active.
#   cmake -DEXE=<rockdem> -DSCENARIO=<small run.toml> -DOUT=<dir> -P check_wait_policy.cmake
foreach(v EXE SCENARIO OUT)
  if(NOT DEFINED ${v})
    message(FATAL_ERROR "check_wait_policy.cmake: -D${v}=... is required")
  endif()
endforeach()

# run_with(<name> <expected summary regex> <expected GOMP_SPINCOUNT seen by libgomp> <threads> [VAR=value...])
# An expected regex of "either" takes rockdem's choice as it fell (the machine's load at the start varies),
# and checks that libgomp read the policy summary.json names.
function(run_with name want_policy want_spin threads)
  set(dir "${OUT}/${name}")
  file(REMOVE_RECURSE "${dir}")
  execute_process(COMMAND ${CMAKE_COMMAND} -E env --unset=OMP_WAIT_POLICY --unset=GOMP_SPINCOUNT
                          --unset=ROCKDEM_DEFAULT_WAIT_POLICY OMP_DISPLAY_ENV=verbose ${ARGN}
                          "${EXE}" run "${SCENARIO}" --out "${dir}" --quiet --threads ${threads} --set simulation.steps=5
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  set(report "${name}: exit code ${rc}\nstderr: ${err}\nstdout: ${out}")
  if(NOT rc STREQUAL "0")
    message(FATAL_ERROR "${report}")
  endif()
  file(READ "${dir}/summary.json" summary)
  string(JSON policy GET "${summary}" omp_wait_policy)
  if(want_policy STREQUAL "either")
    if(policy MATCHES "^OMP_WAIT_POLICY=passive \\(rockdem's choice: [0-9]+ other task\\(s\\) running at start\\)$")
      set(want_policy "passive")
      set(want_spin 0)
    else()
      set(want_policy "^the OpenMP runtime's default, spinning \\(rockdem's choice: the machine was idle at start\\)$")
      set(want_spin 300000)
    endif()
  endif()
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

run_with(unset either 0 2)
run_with(busy "^OMP_WAIT_POLICY=passive \\(rockdem's choice: [0-9]+ other task\\(s\\) running at start\\)$" 0 64)
run_with(passive "^OMP_WAIT_POLICY=passive \\(set by the user\\)$" 0 2 OMP_WAIT_POLICY=passive)
run_with(active "^OMP_WAIT_POLICY=active \\(set by the user\\)$" 30000000000 2 OMP_WAIT_POLICY=active)
run_with(spincount "^GOMP_SPINCOUNT=2500 \\(set by the user\\)$" 2500 2 GOMP_SPINCOUNT=2500)
