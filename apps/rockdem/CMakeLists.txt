add_executable(rockdem main.cpp)
target_link_libraries(rockdem PRIVATE rockdem::core CLI11::CLI11)
rockdem_set_warnings(rockdem)
# The program lands at build/rockdem.
set_target_properties(rockdem PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
