# The validation of the slip core against MuJoCo (libmujoco-dev 2.2) with Cairo plots.
find_package(mujoco REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)

add_library(slipnav_validation STATIC sim.cc compare.cc protocols.cc plots.cc)
target_include_directories(slipnav_validation PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(slipnav_validation PUBLIC slipnav::slip slipnav::traversability mujoco::mujoco
                                         PRIVATE PkgConfig::CAIRO $<BUILD_INTERFACE:slipnav_warnings>)

add_executable(slip_validation main.cc)
target_link_libraries(slip_validation PRIVATE slipnav_validation $<BUILD_INTERFACE:slipnav_warnings>)
set_target_properties(slip_validation PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}")
