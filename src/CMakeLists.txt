# The library in three layers, each a static archive built position-independent (a Python module links them);
# src/ is the include root. A layer includes only its own and lower layers' headers (tests/layering checks it):
#   rockdem_engine    the method: core, model, contact, engine, neighbour, geometry, specimen, analysis. No file
#                     format, no plotting: it links fmt (messages) and OpenMP (the time step's threads) only.
#   rockdem_io        file formats: toml_text, input_file, stl, output, checkpoint, vtk_writer, picture (Cairo).
#   rockdem_scenario  scenario files, the experiments, the run loop, calibration, sweeps, built-ins.
# rockdem_core (rockdem::core) is all of them, for the program, the tests and the benchmarks.
add_library(rockdem_engine STATIC
  analysis/analytical.cpp
  core/limits.cpp
  core/threads.cpp
  analysis/fragments.cpp
  analysis/stress_strain.cpp
  analysis/strength_envelope.cpp
  geometry/triangle_mesh.cpp
  geometry/wall.cpp
  neighbour/cell_grid.cpp
  specimen/packing.cpp
  specimen/bond_strength_spread.cpp
  engine/world.cpp
  engine/world_building.cpp
  engine/world_neighbours.cpp
  engine/world_numbering.cpp
  engine/world_observables.cpp
  engine/world_walls.cpp
  engine/confining_pressure.cpp
  engine/simd_lanes.cpp
  engine/tool_wear.cpp
)
target_include_directories(rockdem_engine PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(rockdem_engine PUBLIC ROCKDEM_VERSION="${PROJECT_VERSION}")
target_link_libraries(rockdem_engine PRIVATE fmt::fmt)
if(ROCKDEM_OPENMP)
  target_link_libraries(rockdem_engine PRIVATE OpenMP::OpenMP_CXX)
endif()

add_library(rockdem_io STATIC
  io/input_file.cpp
  io/toml_text.cpp
  io/stl.cpp
  io/output.cpp
  io/checkpoint.cpp
  io/vtk_writer.cpp
  io/picture.cpp
)
# toml++ (io/toml_text.hpp) and nlohmann-json (io/checkpoint.hpp) are in io's headers; Cairo is not.
target_link_libraries(rockdem_io PUBLIC rockdem_engine tomlplusplus::tomlplusplus nlohmann_json::nlohmann_json
                                 PRIVATE fmt::fmt PkgConfig::CAIRO)

add_library(rockdem_scenario STATIC
  scenario/table_reader.cpp
  scenario/scenario_file.cpp
  scenario/read_world.cpp
  scenario/read_specimen.cpp
  scenario/read_experiment.cpp
  scenario/run.cpp
  scenario/simulation.cpp
  scenario/run_length.cpp
  scenario/lab_test.cpp
  scenario/cutting.cpp
  scenario/builtin.cpp
  scenario/calibration.cpp
  scenario/sweep.cpp
  scenario/strength_envelope.cpp
  scenario/pictures.cpp
)
target_link_libraries(rockdem_scenario PUBLIC rockdem_io PRIVATE fmt::fmt)

foreach(layer rockdem_engine rockdem_io rockdem_scenario)
  set_target_properties(${layer} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  rockdem_set_warnings(${layer})
endforeach()

# The umbrella: every layer, and fmt and OpenMP, which the program, tests and benchmarks use in their own code.
add_library(rockdem_core INTERFACE)
add_library(rockdem::core ALIAS rockdem_core)
target_link_libraries(rockdem_core INTERFACE rockdem_scenario fmt::fmt)
if(ROCKDEM_OPENMP)
  target_link_libraries(rockdem_core INTERFACE OpenMP::OpenMP_CXX)
endif()

# The engine links no file format and no plotting: checked here, at configure time, and by tests/layering for
# the includes.
get_target_property(engine_libraries rockdem_engine LINK_LIBRARIES)
foreach(library IN LISTS engine_libraries)
  if(library MATCHES "toml|json|CAIRO|cairo|rockdem_io|rockdem_scenario")
    message(FATAL_ERROR "rockdem_engine links ${library}: the engine layer must link no file format or plotting library")
  endif()
endforeach()
