# slipnav::maps — the terrain map and the occupancy map (Eigen only); slipnav::maps_io, their file
# formats; slipnav::maps_sim, analytic scenes with exact ground truth and a LiDAR simulator (for
# tests, benchmarks and `slipnav generate`; it takes surface attitudes in the slip core's convention).
add_library(slipnav_maps src/terrain_map.cc)
add_library(slipnav::maps ALIAS slipnav_maps)
set_target_properties(slipnav_maps PROPERTIES EXPORT_NAME maps POSITION_INDEPENDENT_CODE ON)
target_include_directories(slipnav_maps PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(slipnav_maps PUBLIC cxx_std_20)
target_link_libraries(slipnav_maps PUBLIC Eigen3::Eigen PRIVATE slipnav::common $<BUILD_INTERFACE:slipnav_warnings>)

find_package(octomap 1.9 REQUIRED)
add_library(slipnav_maps_io io/src/terrain_json.cc io/src/occupancy.cc)
add_library(slipnav::maps_io ALIAS slipnav_maps_io)
set_target_properties(slipnav_maps_io PROPERTIES EXPORT_NAME maps_io POSITION_INDEPENDENT_CODE ON)
target_include_directories(slipnav_maps_io PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/io/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(slipnav_maps_io PUBLIC slipnav::maps slipnav::common
  PRIVATE nlohmann_json::nlohmann_json octomap $<BUILD_INTERFACE:slipnav_warnings>)

add_library(slipnav_maps_sim sim/src/scenes.cc sim/src/lidar_sim.cc)
add_library(slipnav::maps_sim ALIAS slipnav_maps_sim)
set_target_properties(slipnav_maps_sim PROPERTIES EXPORT_NAME maps_sim POSITION_INDEPENDENT_CODE ON)
target_include_directories(slipnav_maps_sim PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/sim/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(slipnav_maps_sim PUBLIC slipnav::maps slipnav::slip PRIVATE $<BUILD_INTERFACE:slipnav_warnings>)

install(TARGETS slipnav_maps slipnav_maps_io slipnav_maps_sim EXPORT slipnavTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/ io/include/ sim/include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
