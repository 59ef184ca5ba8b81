# slipnav::slip — the slip index of Garcia & Duarte (2025). Depends on Eigen and std only.
add_library(slipnav_slip
  src/delta_rules.cc
  src/four_wheel.cc
  src/mechanics.cc
  src/contact_margin.cc
  src/wheel_loads.cc
  src/tip_over.cc
  src/two_wheel.cc
  src/slip_evaluator.cc)
add_library(slipnav::slip ALIAS slipnav_slip)
set_target_properties(slipnav_slip PROPERTIES OUTPUT_NAME slipnav_slip EXPORT_NAME slip
                                              POSITION_INDEPENDENT_CODE ON)
target_compile_features(slipnav_slip PUBLIC cxx_std_20)
target_include_directories(slipnav_slip PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(slipnav_slip PUBLIC Eigen3::Eigen slipnav::common PRIVATE $<BUILD_INTERFACE:slipnav_warnings>)
install(TARGETS slipnav_slip EXPORT slipnavTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})

add_subdirectory(io)
