# What may change on restart, through the command line. Runs SCENARIO (a checkpoint at step 200 of 300), then
# restarts it from that checkpoint:
# - with a set-up value changed (a particle's prescribed velocity, a wall's velocity, a material's damping, the
#   gravity): each refused with exit code 2 and a message naming what differs;
# - with the run control changed (simulation.steps = 500): it must end with the same bits as a straight run
#   of 500 steps (particles.csv, history.csv, broken_bonds.csv, the energies in summary.json).
#   cmake -DEXE=<rockdem> -DSCENARIO=<file.toml> -DOUT=<dir> -P check_restart_setup.cmake
foreach(v EXE SCENARIO OUT)
  if(NOT DEFINED ${v})
    message(FATAL_ERROR "check_restart_setup.cmake: -D${v}=... is required")
  endif()
endforeach()
file(REMOVE_RECURSE "${OUT}")
file(MAKE_DIRECTORY "${OUT}")

function(run_rockdem expected_rc)
  execute_process(COMMAND "${EXE}" run ${ARGN} --quiet RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc STREQUAL "${expected_rc}")
    message(FATAL_ERROR "expected exit code ${expected_rc}, got ${rc}\ncommand: ${EXE} run ${ARGN}\nstderr: ${err}\nstdout: ${out}")
  endif()
  set(last_err "${err}" PARENT_SCOPE)
endfunction()

run_rockdem(0 "${SCENARIO}" --out "${OUT}/a")
set(checkpoint "${OUT}/a/checkpoint.bin")

# A set-up value changed in the scenario file: refused, naming the part or key that differs.
file(READ "${SCENARIO}" text)
function(refused_with from to expect)
  string(FIND "${text}" "${from}" at)
  if(at LESS 0)
    message(FATAL_ERROR "'${from}' is not in ${SCENARIO}")
  endif()
  string(REPLACE "${from}" "${to}" changed "${text}")
  string(MAKE_C_IDENTIFIER "${to}" name)
  file(WRITE "${OUT}/${name}.toml" "${changed}")
  run_rockdem(2 "${OUT}/${name}.toml" --restart "${checkpoint}" --out "${OUT}/${name}")
  if(NOT last_err MATCHES "^error: .*checkpoint.bin: the checkpoint belongs to another scenario: the set-up differs in ${expect}")
    message(FATAL_ERROR "'${from}' changed to '${to}': the message should name ${expect}:\n${last_err}")
  endif()
endfunction()
refused_with("velocity = [5.0, 0.0]" "velocity = [4.0, 0.0]" ".*particles' initial and prescribed velocities")
refused_with("velocity = [0.0, 0.1]" "velocity = [0.0, 0.2]"
             ".*walls\\[0\\]\\.velocity \\(\\[0\\.0,0\\.1\\] in the checkpoint, \\[0\\.0,0\\.2\\] in the scenario\\)")
refused_with("translational_damping = 0.1" "translational_damping = 0.2"
             ".*materials\\[0\\]\\.translational_damping \\(0\\.1 in the checkpoint, 0\\.2 in the scenario\\)")
run_rockdem(2 "${SCENARIO}" --set "simulation.gravity=[0.0, -9.81]" --restart "${checkpoint}" --out "${OUT}/gravity")
if(NOT last_err MATCHES "simulation\\.gravity \\(\\[0\\.0,0\\.0\\] in the checkpoint, \\[0\\.0,-9\\.81\\] in the scenario\\)")
  message(FATAL_ERROR "a changed gravity: the message should name simulation.gravity:\n${last_err}")
endif()

# The run control applied on restart: a longer run continues with the same bits as a straight one.
run_rockdem(0 "${SCENARIO}" --set simulation.steps=500 --checkpoint-every 0 --out "${OUT}/straight")
run_rockdem(0 "${SCENARIO}" --set simulation.steps=500 --checkpoint-every 0 --restart "${checkpoint}" --out "${OUT}/longer")
foreach(f particles.csv history.csv broken_bonds.csv)
  file(READ "${OUT}/straight/${f}" straight)
  file(READ "${OUT}/longer/${f}" longer)
  if(NOT longer STREQUAL straight)
    message(FATAL_ERROR "${f} of the run restarted at step 200 and extended to 500 steps differs from the straight run's")
  endif()
endforeach()
file(READ "${OUT}/straight/summary.json" straight)
file(READ "${OUT}/longer/summary.json" longer)
foreach(k steps kinetic_energy elastic_energy bonds_broken neighbour_rebuilds)
  string(JSON a GET "${straight}" ${k})
  string(JSON b GET "${longer}" ${k})
  if(NOT a STREQUAL b)
    message(FATAL_ERROR "summary.json ${k}: ${a} straight, ${b} restarted and extended")
  endif()
endforeach()
string(JSON steps GET "${longer}" steps)
string(JSON from GET "${longer}" restarted_from step)
if(NOT steps EQUAL 500 OR NOT from EQUAL 200)
  message(FATAL_ERROR "the extended run should go from step 200 to 500: ${from} to ${steps}")
endif()
message(STATUS "ok: set-up changes refused and a longer run continued bit for bit (${SCENARIO})")
