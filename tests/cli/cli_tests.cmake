# Command-line tests (included from tests/CMakeLists.txt).
#  - cli.bad_input.<name>: every tests/io/bad_input/*.toml is refused with exit code 2 and the message its
#    first line `# expect: <regex>` describes (label cli).
#  - smoke.example.<name>: every examples/*.toml runs to completion and writes its four outputs (label smoke).
#  - smoke.bond_tension_crack_log: the single-bond example breaks exactly once, in tension, at step 715.
#  - cli.stop_after_steps: `run --stop-after-steps N` makes exactly N steps and ends with status "stopped".
set(_cli_dir ${CMAKE_CURRENT_LIST_DIR})
set(_cli_out ${PROJECT_BINARY_DIR}/test_runs)

file(GLOB _bad_inputs CONFIGURE_DEPENDS ${_cli_dir}/../io/bad_input/*.toml)
foreach(_file IN LISTS _bad_inputs)
  get_filename_component(_name ${_file} NAME_WE)
  add_test(NAME cli.bad_input.${_name}
           COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:rockdem> -DSCENARIO=${_file} -DOUT=${_cli_out}/bad_${_name}
                   -P ${_cli_dir}/check_bad_input.cmake)
  set_tests_properties(cli.bad_input.${_name} PROPERTIES LABELS cli TIMEOUT 60)
endforeach()

# The program's own argument errors are bad input too (exit code 2).
add_test(NAME cli.missing_scenario_file
         COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:rockdem> -DSCENARIO=${_cli_dir}/no_such_file.toml
                 -DOUT=${_cli_out}/missing -P ${_cli_dir}/check_missing_file.cmake)
set_tests_properties(cli.missing_scenario_file PROPERTIES LABELS cli TIMEOUT 60)

file(GLOB _examples CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/examples/*.toml)
foreach(_file IN LISTS _examples)
  get_filename_component(_name ${_file} NAME_WE)
  add_test(NAME smoke.example.${_name}
           COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:rockdem> -DSCENARIO=${_file} -DOUT=${_cli_out}/example_${_name}
                   -P ${_cli_dir}/check_example.cmake)
  set_tests_properties(smoke.example.${_name} PROPERTIES LABELS smoke TIMEOUT 900)
endforeach()

# time [s],step,particle_i,particle_j,x,y,mode,normal_force,shear_force: step 715, pair (0, 1), at
# x = r + opening/2 = 1.0025 mm, tensile, with the trial force k_n * 715 * 7 nm = 1.001e5 N/m.
add_test(NAME smoke.bond_tension_crack_log
         COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:rockdem> -DSCENARIO=${PROJECT_SOURCE_DIR}/examples/bond_tension.toml
                 -DOUT=${_cli_out}/bond_tension_crack_log -DBROKEN_BONDS_ROWS=1
                 "-DBROKEN_BONDS_REGEX=^7\\.15e-06,715,0,1,0\\.001002[45][0-9]*,0,tensile,100[01][0-9][0-9](\\.[0-9]+)?,0$"
                 -P ${_cli_dir}/check_example.cmake)
set_tests_properties(smoke.bond_tension_crack_log PROPERTIES LABELS smoke TIMEOUT 120)

# `rockdem sweep`: a table, its JSON and a plot of force against the swept rake angle.
add_test(NAME cli.sweep_cutting
         COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:rockdem> -DSCENARIO=${PROJECT_SOURCE_DIR}/examples/cutting_2d.toml
                 -DOUT=${_cli_out}/sweep_cutting -P ${_cli_dir}/check_sweep.cmake)
set_tests_properties(cli.sweep_cutting PROPERTIES LABELS cli TIMEOUT 300)

# `rockdem sweep --vary scenario.depth=...`: the depth study's columns and plots; a depth beyond the specimen
# refused (exit 2) before any run.
foreach(_mode good beyond)
  add_test(NAME cli.sweep_depth_${_mode}
           COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:rockdem> -DSCENARIO=${PROJECT_SOURCE_DIR}/examples/cutting_2d.toml
                   -DOUT=${_cli_out}/sweep_depth_${_mode} -DMODE=${_mode} -P ${_cli_dir}/check_sweep_depth.cmake)
  set_tests_properties(cli.sweep_depth_${_mode} PROPERTIES LABELS cli TIMEOUT 300)
endforeach()

# --set and sweep --vary on one table of an array of tables: materials[0].density, interactions[0].*.
add_test(NAME cli.set_array_of_tables
         COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:rockdem> -DSCENARIO=${PROJECT_SOURCE_DIR}/examples/bond_tension.toml
                 -DOUT=${_cli_out}/set_array_of_tables -P ${_cli_dir}/check_set_array_of_tables.cmake)
set_tests_properties(cli.set_array_of_tables PROPERTIES LABELS cli TIMEOUT 120)

# summary.json's stepping time without the first step (bench/peers reads it), after 300 steps and after 1.
foreach(_steps 300 1)
  add_test(NAME cli.stepping_time_${_steps}
           COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:rockdem> -DSCENARIO=${PROJECT_SOURCE_DIR}/examples/bond_tension.toml
                   -DOUT=${_cli_out}/stepping_time_${_steps} -DSTEPS=${_steps} -P ${_cli_dir}/check_stepping_time.cmake)
  set_tests_properties(cli.stepping_time_${_steps} PROPERTIES LABELS cli TIMEOUT 60)
endforeach()

# bench/peers' inputs for the moment-carrying bonds (esys-rotbond, rockdem-pbond) against numbers worked out by
# hand, and rockdem reading them (bench/peers/test_peers_inputs.py; Debian's python3, ROCKDEM_VTK_PYTHON).
add_test(NAME cli.bench_peers_inputs
         COMMAND ${ROCKDEM_VTK_PYTHON} ${PROJECT_SOURCE_DIR}/bench/peers/test_peers_inputs.py $<TARGET_FILE:rockdem>
                 ${_cli_out}/bench_peers_inputs)
set_tests_properties(cli.bench_peers_inputs PROPERTIES LABELS cli TIMEOUT 60)

# An unusable --out and output files that cannot be written (tests/cli/check_output_folder.cmake).
add_test(NAME cli.output_folder
         COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:rockdem> -DSCENARIO=${PROJECT_SOURCE_DIR}/examples/bond_tension.toml
                 -DCUT=${_cli_dir}/restart_cutting.toml -DSPECIMEN_ERROR=${_cli_dir}/../io/bad_input/specimen_too_small.toml
                 -DOUT=${_cli_out}/output_folder -P ${_cli_dir}/check_output_folder.cmake)
set_tests_properties(cli.output_folder PROPERTIES LABELS cli TIMEOUT 120)

# The OpenMP wait policy in effect: rockdem's choice (by the load at start) unless the user sets one (libgomp builds only).
if(ROCKDEM_OPENMP AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_SYSTEM_NAME STREQUAL "Linux")
  add_test(NAME cli.wait_policy
           COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:rockdem> -DSCENARIO=${PROJECT_SOURCE_DIR}/examples/bond_tension.toml
                   -DOUT=${_cli_out}/wait_policy -P ${_cli_dir}/check_wait_policy.cmake)
  set_tests_properties(cli.wait_policy PROPERTIES LABELS cli TIMEOUT 60)
endif()

# `rockdem calibrate --seeds`: auto or an integer in [1, 100]; 0 is refused (exit code 2) before anything runs.
add_test(NAME cli.calibrate_seeds_refused
         COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:rockdem> -DOUT=${_cli_out}/calibrate_seeds_refused
                 -P ${_cli_dir}/check_calibrate_seeds_refused.cmake)
set_tests_properties(cli.calibrate_seeds_refused PROPERTIES LABELS cli TIMEOUT 60)

# `rockdem run --stop-after-steps N`: exactly N steps, exit code 0, status "stopped".
add_test(NAME cli.stop_after_steps
         COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:rockdem> -DSCENARIO=${PROJECT_SOURCE_DIR}/examples/bond_tension.toml
                 -DOUT=${_cli_out}/stop_after_steps -P ${_cli_dir}/check_stop_after_steps.cmake)
set_tests_properties(cli.stop_after_steps PROPERTIES LABELS cli TIMEOUT 60)

# `rockdem strength-envelope`: a small biaxial envelope (two confinements) with its fits and plot; a negative
# confinement, a single one and an unconfined scenario are refused (exit code 2).
foreach(_mode run negative single unconfined)
  add_test(NAME cli.strength_envelope_${_mode}
           COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:rockdem> -DOUT=${_cli_out}/strength_envelope_${_mode} -DMODE=${_mode}
                   -P ${_cli_dir}/check_strength_envelope.cmake)
  set_tests_properties(cli.strength_envelope_${_mode} PROPERTIES LABELS cli TIMEOUT 300)
endforeach()
