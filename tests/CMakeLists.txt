find_package(GTest REQUIRED)
include(GoogleTest)
add_executable(rockdem_tests
  core/test_vec.cpp
)
target_link_libraries(rockdem_tests PRIVATE rockdem::core GTest::gtest_main)
target_include_directories(rockdem_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
rockdem_set_warnings(rockdem_tests)
gtest_discover_tests(rockdem_tests PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)
