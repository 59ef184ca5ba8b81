# slipnav::traversability — what happens to a robot standing at (x, y, heading) on a terrain map:
# wheel contacts, settling, the slip core's case, tip-free support, body collision (FCL, private),
# costmaps and their files. Links slip and maps; no OMPL.
find_package(fcl 0.7 REQUIRED)
find_package(octomap 1.9 REQUIRED)
add_library(slipnav_traversability src/surface_attitude.cc src/pose_evaluator.cc src/body_collision.cc src/costmap.cc
                                   src/costmap_files.cc)
add_library(slipnav::traversability ALIAS slipnav_traversability)
set_target_properties(slipnav_traversability PROPERTIES EXPORT_NAME traversability POSITION_INDEPENDENT_CODE ON)
target_include_directories(slipnav_traversability PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                                         $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(slipnav_traversability PUBLIC slipnav::slip slipnav::maps
                                             PRIVATE fcl octomap $<BUILD_INTERFACE:slipnav_warnings>)
install(TARGETS slipnav_traversability EXPORT slipnavTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
