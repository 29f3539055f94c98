find_package(GTest REQUIRED)
include(GoogleTest)

# One test program, mirroring src/. Each file holds the exact-answer tests of one part of the method.
add_executable(rockdem_tests
  core/test_vec.cpp
  engine/test_integrator.cpp          # P1
  contact/test_collisions.cpp         # P2, P4
  engine/test_friction_rolling.cpp    # P5, P6
  engine/test_time_step.cpp           # P7, A6
  engine/test_lattice_elasticity.cpp  # A1, A3
  engine/test_conservation.cpp        # P12, P13
  engine/test_damping.cpp             # P14, P15
  contact/test_bond_breakage.cpp      # P8, P9
  neighbour/test_cell_grid.cpp        # P16
  geometry/test_wall.cpp
  io/test_scenario_file.cpp
  analysis/test_analytical.cpp
  analysis/test_fragments.cpp
)
target_link_libraries(rockdem_tests PRIVATE rockdem::core GTest::gtest_main)
target_include_directories(rockdem_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
rockdem_set_warnings(rockdem_tests)
gtest_discover_tests(rockdem_tests PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)

# Command-line tests (bad input files, examples): tests/cli/cli_tests.cmake.
include(cli/cli_tests.cmake OPTIONAL)
