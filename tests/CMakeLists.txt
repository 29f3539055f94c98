find_package(GTest REQUIRED)
include(GoogleTest)

# One test program, mirroring src/. Each file holds the exact-answer tests of one part of the method.
add_executable(rockdem_tests
  core/test_vec.cpp
  core/test_threads.cpp
  engine/test_integrator.cpp          # P1
  contact/test_collisions.cpp         # P2, P4
  engine/test_friction_rolling.cpp    # P5, P6
  engine/test_time_step.cpp           # P7, A6
  engine/test_lattice_elasticity.cpp  # A1, A3
  engine/test_conservation.cpp        # P12, P13
  engine/test_damping.cpp             # P14, P15
  engine/test_determinism.cpp         # bitwise identical for any thread count
  engine/test_mesh_contact.cpp        # spheres on triangle meshes: shared edges and vertices
  engine/test_tool_wear.cpp           # Archard wear of a tool element: exact answers
  engine/test_bond_pairs.cpp          # explicit bonds in one merge: the contact list of bonding one by one
  engine/test_interaction_range.cpp   # bonds within gamma (r_i + r_j): counted, kept, broken at R_n, in the time step
  engine/test_renumbering.cpp         # space-filling-curve renumbering is a relabelling
  engine/test_simd_lanes.cpp          # the 3D pair loop in SIMD lanes gives the scalar bits
  engine/test_contact_models.cpp      # a parallel-bond specimen: 1 vs 2 threads, never in the brittle lanes
  engine/test_confining_pressure.cpp  # the confining pressure on the exposed surface
  engine/test_parallel_bond_engine.cpp  # the parallel bond in the engine: period, cantilever, energy, threads, kernel
  contact/test_bond_breakage.cpp      # P8, P9
  contact/test_contact_law.cpp
  model/test_contact_list.cpp         # the contact list's fields declared once: resize, copy, swap, groups
  contact/test_parallel_bond.cpp     # the parallel bond (PC2004), kernel by kernel: exact answers
  neighbour/test_cell_grid.cpp        # P16
  neighbour/test_space_filling_curve.cpp
  geometry/test_wall.cpp
  geometry/test_stl.cpp
  io/test_scenario_file.cpp
  io/test_checkpoint.cpp
  io/test_fuzz_scenarios.cpp
  io/test_input_limits.cpp
  analysis/test_analytical.cpp
  analysis/test_fragments.cpp
  analysis/test_strength_envelope.cpp  # Mohr-Coulomb and Hoek-Brown fits: exact on synthetic points
  io/test_vtk_writer.cpp
  io/test_picture.cpp
  scenario/test_lab_test.cpp
  scenario/test_cutting.cpp
  scenario/test_cutting_wear.cpp
  scenario/test_quasi_static.cpp      # A11
  scenario/test_confined.cpp          # biaxial and triaxial: the servo holds sigma_3, elastic response, envelope
  scenario/test_calibration.cpp
  scenario/test_calibrated_rocks.cpp  # the shipped calibrated rocks give their stated figures
  scenario/test_unstable_run.cpp
  scenario/test_run_length.cpp        # the expected step count and simulation.max_steps
  scenario/test_simulation.cpp        # the steppable run: pieces, views by input id, edits, callback, restart
  specimen/test_bond_strength_spread.cpp
  specimen/test_residual_stress.cpp
)
# io/test_picture.cpp reads the pictures back with Cairo.
target_link_libraries(rockdem_tests PRIVATE rockdem::core GTest::gtest_main PkgConfig::CAIRO)
target_include_directories(rockdem_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
# io/test_fuzz_scenarios.cpp mutates the examples.
target_compile_definitions(rockdem_tests PRIVATE ROCKDEM_EXAMPLES_DIR="${PROJECT_SOURCE_DIR}/examples")
rockdem_set_warnings(rockdem_tests)
gtest_discover_tests(rockdem_tests PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)

# ParaView output read back with VTK's own reader: VtkWriter.SampleForReadback writes a sample series,
# io/vtk_readback.py checks it. VTK's Python module is Debian's python3-vtk9, for /usr/bin/python3 (found
# first). A missing module or interpreter fails the test; it is never skipped.
find_program(ROCKDEM_VTK_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
find_program(ROCKDEM_VTK_PYTHON NAMES python3)
set(vtk_sample_dir ${CMAKE_CURRENT_BINARY_DIR}/vtk_readback)
add_test(NAME vtk_readback_files COMMAND ${CMAKE_COMMAND} -E env ROCKDEM_VTK_OUT=${vtk_sample_dir}
         $<TARGET_FILE:rockdem_tests> --gtest_filter=VtkWriter.SampleForReadback)
if(ROCKDEM_VTK_PYTHON)
  add_test(NAME vtk_readback COMMAND ${ROCKDEM_VTK_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/io/vtk_readback.py ${vtk_sample_dir})
else()
  message(WARNING "python3 not found: the vtk_readback test will fail")
  add_test(NAME vtk_readback COMMAND ${CMAKE_COMMAND} -E false)
endif()
set_tests_properties(vtk_readback_files PROPERTIES FIXTURES_SETUP vtk_sample LABELS io)
set_tests_properties(vtk_readback PROPERTIES FIXTURES_REQUIRED vtk_sample LABELS io)

# The Python module's tests (label python): tests/python/CMakeLists.txt.
if(ROCKDEM_PYTHON)
  add_subdirectory(python)
endif()

# The layers run one way (tests/layering/check_layers.cmake): the tree's includes; a fixture tree whose three
# violations the check must name; and the engine's archive, which holds no toml++, nlohmann-json or Cairo code.
add_test(NAME layering.includes
         COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/layering/check_layers.cmake)
add_test(NAME layering.detects_violations
         COMMAND ${CMAKE_COMMAND} -DROOT=${CMAKE_CURRENT_SOURCE_DIR}/layering/bad_tree -P ${CMAKE_CURRENT_SOURCE_DIR}/layering/check_layers.cmake)
set_tests_properties(layering.detects_violations PROPERTIES PASS_REGULAR_EXPRESSION
  "src/engine/reader.cpp \\(layer engine\\) includes a file-format or plotting library: #include <toml\\+\\+/toml.h>.*src/gui/window.hpp: the folder src/gui belongs to no layer.*src/io/writer.hpp \\(layer io\\) includes a higher layer's header \\(scenario\\): #include \"scenario/experiment.hpp\".*3 violation")
add_test(NAME layering.engine_symbols
         COMMAND ${CMAKE_COMMAND} -DNM=${CMAKE_NM} -DARCHIVE=$<TARGET_FILE:rockdem_engine> -P ${CMAKE_CURRENT_SOURCE_DIR}/layering/check_engine_symbols.cmake)
set_tests_properties(layering.includes layering.detects_violations layering.engine_symbols PROPERTIES LABELS layering)

# Command-line tests (bad input files, examples): tests/cli/cli_tests.cmake.
include(cli/cli_tests.cmake OPTIONAL)

# Checkpoint and restart, and an unstable run, through the command line (label cli).
add_test(NAME cli.checkpoint_restart
         COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:rockdem> -DSCENARIO=${CMAKE_CURRENT_SOURCE_DIR}/cli/restart_cutting.toml
                 -DOUT=${PROJECT_BINARY_DIR}/test_runs/checkpoint_restart -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/check_restart.cmake)
add_test(NAME cli.checkpoint_restart_wear
         COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:rockdem> -DSCENARIO=${CMAKE_CURRENT_SOURCE_DIR}/cli/restart_cutting_wear.toml
                 -DEXTRA_FILES=wear.csv -DOUT=${PROJECT_BINARY_DIR}/test_runs/checkpoint_restart_wear
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/check_restart.cmake)
add_test(NAME cli.checkpoint_restart_blunt
         COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:rockdem> -DSCENARIO=${CMAKE_CURRENT_SOURCE_DIR}/cli/restart_cutting_blunt.toml
                 -DEXTRA_FILES=wear.csv -DOUT=${PROJECT_BINARY_DIR}/test_runs/checkpoint_restart_blunt
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/check_restart.cmake)
add_test(NAME cli.unstable_run
         COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:rockdem> -DSCENARIO=${CMAKE_CURRENT_SOURCE_DIR}/cli/unstable_time_step.toml
                 -DOUT=${PROJECT_BINARY_DIR}/test_runs/unstable_run -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/check_unstable.cmake)
add_test(NAME cli.restart_setup
         COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:rockdem> -DSCENARIO=${CMAKE_CURRENT_SOURCE_DIR}/cli/restart_prescribed.toml
                 -DOUT=${PROJECT_BINARY_DIR}/test_runs/restart_setup -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/check_restart_setup.cmake)
set_tests_properties(cli.checkpoint_restart cli.checkpoint_restart_wear cli.checkpoint_restart_blunt cli.unstable_run cli.restart_setup PROPERTIES LABELS cli TIMEOUT 120)

# The fuzzer of every input rockdem reads (tests/fuzz/fuzz_inputs.py): 1000 seeded mutations of scenario, specimen
# CSV, STL and checkpoint files, each run by the program; no crash, no hang over 20 s, no escaped exception, and
# every input made invalid refused with exit code 2 (label fuzz).
add_test(NAME fuzz.inputs
         COMMAND ${ROCKDEM_VTK_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/fuzz_inputs.py --rockdem $<TARGET_FILE:rockdem>
                 --examples ${PROJECT_SOURCE_DIR}/examples --seed 1 --cases 1000 --timeout 20 --jobs 2)
set_tests_properties(fuzz.inputs PROPERTIES LABELS fuzz TIMEOUT 1200)
