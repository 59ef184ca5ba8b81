find_package(GTest REQUIRED)
include(GoogleTest)

add_executable(slip_tests
  slip/conventions_test.cc
  slip/single_plane_test.cc
  slip/two_surface_test.cc
  slip/two_wheel_test.cc
  slip/status_test.cc
  slip/score_json_test.cc
  slip/random_sweep_test.cc)
find_package(nlohmann_json 3.10 REQUIRED)
target_link_libraries(slip_tests PRIVATE slipnav::slip slipnav::slip_io nlohmann_json::nlohmann_json
                                         GTest::gtest_main $<BUILD_INTERFACE:slipnav_warnings>)
target_compile_definitions(slip_tests PRIVATE SLIPNAV_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")
gtest_discover_tests(slip_tests DISCOVERY_TIMEOUT 60)
