find_package(CLI11 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(SLIPNAV_CAIRO REQUIRED IMPORTED_TARGET cairo)
# Pictures (Cairo), a library of their own so that a test can check them.
add_library(slipnav_render STATIC render_png.cc)
target_include_directories(slipnav_render PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(slipnav_render PUBLIC slipnav::maps slipnav::planner PRIVATE slipnav::slip PkgConfig::SLIPNAV_CAIRO
                                     $<BUILD_INTERFACE:slipnav_warnings>)
add_executable(slipnav main.cc demo_command.cc score_command.cc margin_command.cc scene.cc plan_command.cc
  benchmark_command.cc segment_command.cc generate_command.cc costmap_command.cc)
target_link_libraries(slipnav PRIVATE slipnav::slip slipnav::slip_io slipnav::maps_io slipnav::maps_sim slipnav::perception slipnav::traversability slipnav::planner slipnav_render CLI11::CLI11 $<BUILD_INTERFACE:slipnav_warnings>)
# The tool sits at the top of the build tree: build/<preset>/slipnav
set_target_properties(slipnav PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}")
install(TARGETS slipnav RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
target_compile_definitions(slipnav PRIVATE
  SLIPNAV_SCENE_DIR="${PROJECT_SOURCE_DIR}/maps/data/scenes"
  SLIPNAV_INSTALLED_SCENE_DIR="${CMAKE_INSTALL_FULL_DATADIR}/slipnav/scenes")
