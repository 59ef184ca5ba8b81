# slipnav::planner — the OMPL adapters over a traversability::PoseModel (validity checker, motion
# validator, objective), Plan() and the OMPL benchmark. OMPL lives here only.
find_package(ompl REQUIRED)  # Debian's OMPL 1.5 config defines variables, not targets
add_library(slipnav_ompl INTERFACE)
target_include_directories(slipnav_ompl SYSTEM INTERFACE ${OMPL_INCLUDE_DIRS})
target_link_libraries(slipnav_ompl INTERFACE ${OMPL_LIBRARIES})

add_library(slipnav_planner src/ompl_adapters.cc src/planning.cc src/benchmarking.cc)
add_library(slipnav::planner ALIAS slipnav_planner)
set_target_properties(slipnav_planner PROPERTIES EXPORT_NAME planner POSITION_INDEPENDENT_CODE ON)
target_include_directories(slipnav_planner PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                                  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# OMPL's Debian config gives variables, not targets: in the build tree the interface target above,
# in an installed package slipnav::ompl, which slipnavConfig.cmake makes from find_package(ompl).
target_link_libraries(slipnav_planner PUBLIC slipnav::traversability $<BUILD_INTERFACE:slipnav_ompl>
                                             $<INSTALL_INTERFACE:slipnav::ompl>
                                      PRIVATE $<BUILD_INTERFACE:slipnav_warnings>)
install(TARGETS slipnav_planner EXPORT slipnavTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
