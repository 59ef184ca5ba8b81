# slipnav::planner — OMPL adapters over the slip core and the terrain map. OMPL lives here only.
find_package(ompl REQUIRED)  # Debian's OMPL 1.5 config defines variables, not targets
add_library(slipnav_ompl INTERFACE)
target_include_directories(slipnav_ompl SYSTEM INTERFACE ${OMPL_INCLUDE_DIRS})
target_link_libraries(slipnav_ompl INTERFACE ${OMPL_LIBRARIES})

find_package(fcl 0.7 REQUIRED)
find_package(octomap 1.9 REQUIRED)
add_library(slipnav_planner src/pose_evaluator.cc src/body_collision.cc src/ompl_adapters.cc src/planning.cc
                            src/benchmarking.cc)
add_library(slipnav::planner ALIAS slipnav_planner)
target_include_directories(slipnav_planner PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(slipnav_planner PUBLIC slipnav::slip slipnav::maps slipnav_ompl
                                      PRIVATE fcl octomap $<BUILD_INTERFACE:slipnav_warnings>)
# Not installed yet: the exported package needs an OMPL target of its own first (next issue).
