find_package(GTest REQUIRED)
include(GoogleTest)

add_executable(slip_tests
  slip/conventions_test.cc
  slip/single_plane_test.cc
  slip/two_surface_test.cc
  slip/two_wheel_test.cc)
target_link_libraries(slip_tests PRIVATE slipnav::slip slipnav::slip_io GTest::gtest_main $<BUILD_INTERFACE:slipnav_warnings>)
gtest_discover_tests(slip_tests DISCOVERY_TIMEOUT 60)
