find_package(CLI11 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(SLIPNAV_CAIRO REQUIRED IMPORTED_TARGET cairo)
# Pictures (Cairo), a library of their own so that a test can check them.
add_library(slipnav_render STATIC render_png.cc)
target_include_directories(slipnav_render PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(slipnav_render PUBLIC slipnav::maps slipnav::planner PRIVATE slipnav::slip PkgConfig::SLIPNAV_CAIRO
                                     $<BUILD_INTERFACE:slipnav_warnings>)
set_target_properties(slipnav_render PROPERTIES POSITION_INDEPENDENT_CODE ON)

# The light commands (the slip core and its formats only), in the tool and in the module.
add_library(slipnav_light_commands STATIC demo_command.cc score_command.cc margin_command.cc)
target_link_libraries(slipnav_light_commands PUBLIC slipnav::slip slipnav::slip_io CLI11::CLI11
                                             PRIVATE $<BUILD_INTERFACE:slipnav_warnings>)
target_compile_definitions(slipnav_light_commands PUBLIC SLIPNAV_VERSION="${PROJECT_VERSION}")
set_target_properties(slipnav_light_commands PROPERTIES POSITION_INDEPENDENT_CODE ON)

# `slipnav segment` (also `plan --cloud`'s segmentation), in both modules below.
add_library(slipnav_segment_command STATIC segment_command.cc)
target_link_libraries(slipnav_segment_command PUBLIC slipnav_light_commands slipnav::maps_io slipnav::perception
  slipnav::traversability slipnav_render PRIVATE $<BUILD_INTERFACE:slipnav_warnings>)
target_compile_definitions(slipnav_segment_command PRIVATE
  SLIPNAV_SCENE_DIR="${PROJECT_SOURCE_DIR}/maps/data/scenes"
  SLIPNAV_INSTALLED_SCENE_DIR="${CMAKE_INSTALL_FULL_DATADIR}/slipnav/scenes")
set_target_properties(slipnav_segment_command PROPERTIES POSITION_INDEPENDENT_CODE ON)

# The modules the tool loads for the commands that need more than the slip core: the commands
# module (every command) and the segment module (`segment` alone, without the planning libraries,
# which --as-needed leaves out of what it loads).
set(SLIPNAV_COMMANDS_MODULE_DIR "${CMAKE_INSTALL_LIBDIR}/slipnav")
add_library(slipnav_commands MODULE full_app.cc scene.cc plan_command.cc benchmark_command.cc
  generate_command.cc costmap_command.cc)
target_link_libraries(slipnav_commands PRIVATE slipnav_light_commands slipnav_segment_command slipnav::maps_io
  slipnav::maps_sim slipnav::perception slipnav::traversability slipnav::planner slipnav_render
  $<BUILD_INTERFACE:slipnav_warnings>)
add_library(slipnav_segment MODULE segment_app.cc)
target_link_libraries(slipnav_segment PRIVATE slipnav_segment_command $<BUILD_INTERFACE:slipnav_warnings>)
target_link_options(slipnav_segment PRIVATE LINKER:--as-needed)
foreach(_module slipnav_commands slipnav_segment)
  set_target_properties(${_module} PROPERTIES PREFIX "" OUTPUT_NAME ${_module}
    LIBRARY_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}"
    C_VISIBILITY_PRESET hidden CXX_VISIBILITY_PRESET hidden
    INSTALL_RPATH "$ORIGIN/..")  # lib/slipnav/ → lib/, where the slipnav libraries are installed
  install(TARGETS ${_module} LIBRARY DESTINATION ${SLIPNAV_COMMANDS_MODULE_DIR})
endforeach()

add_executable(slipnav main.cc commands_module.cc)
target_link_libraries(slipnav PRIVATE slipnav_light_commands ${CMAKE_DL_LIBS} $<BUILD_INTERFACE:slipnav_warnings>)
# The tool sits at the top of the build tree: build/<preset>/slipnav, the module beside it.
set_target_properties(slipnav PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}")
file(RELATIVE_PATH _slipnav_module_from_bindir "/${CMAKE_INSTALL_BINDIR}"
     "/${SLIPNAV_COMMANDS_MODULE_DIR}/slipnav_commands.so")
file(RELATIVE_PATH _slipnav_segment_module_from_bindir "/${CMAKE_INSTALL_BINDIR}"
     "/${SLIPNAV_COMMANDS_MODULE_DIR}/slipnav_segment.so")
target_compile_definitions(slipnav PRIVATE SLIPNAV_COMMANDS_MODULE_NAME="slipnav_commands.so"
                                           SLIPNAV_COMMANDS_MODULE_FROM_BINDIR="${_slipnav_module_from_bindir}"
                                           SLIPNAV_SEGMENT_MODULE_NAME="slipnav_segment.so"
                                           SLIPNAV_SEGMENT_MODULE_FROM_BINDIR="${_slipnav_segment_module_from_bindir}")

install(TARGETS slipnav RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
